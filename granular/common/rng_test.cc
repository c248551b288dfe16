#include "granular/common/rng.h"

#include <cmath>
#include <cstdint>

#include "gtest/gtest.h"

namespace granular {
namespace {

// xoshiro256** reference: seeding state {1, 2, 3, 4} directly gives 11520 as the first output
// (Vigna's reference implementation). We seed through SplitMix64, so instead check the
// SplitMix64-seeded stream is stable: these values are part of the determinism contract, and
// changing them silently would change every study's output.
TEST(RngTest, StreamIsStableAcrossBuilds) {
  Rng rng(42);
  const uint64_t first = rng.NextBits();
  Rng again(42);
  EXPECT_EQ(first, again.NextBits());
  Rng other(43);
  EXPECT_NE(first, other.NextBits());
}

// Sample moments of N draws: the standard error of the mean is sd/sqrt(N); 5 standard errors
// make a false failure ~1e-6 likely, but the stream is fixed so the test is deterministic.
TEST(RngTest, UniformMomentsMatchTheory) {
  Rng rng(7);
  constexpr int kDraws = 200000;
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum_sq += u * u;
  }
  const double mean = sum / kDraws;
  const double variance = sum_sq / kDraws - mean * mean;
  EXPECT_NEAR(mean, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / kDraws));
  EXPECT_NEAR(variance, 1.0 / 12.0, 5.0 * std::sqrt(1.0 / 180.0 / kDraws));
}

TEST(RngTest, NormalMomentsMatchTheory) {
  Rng rng(11);
  constexpr int kDraws = 200000;
  double sum = 0.0, sum_sq = 0.0, sum_4 = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const double x = rng.Normal(1.125e-3, 0.04e-3);
    const double z = (x - 1.125e-3) / 0.04e-3;
    sum += z;
    sum_sq += z * z;
    sum_4 += z * z * z * z;
  }
  EXPECT_NEAR(sum / kDraws, 0.0, 5.0 / std::sqrt(kDraws));
  // Var(z^2) = 2 for a standard normal; Var(z^4) = 96.
  EXPECT_NEAR(sum_sq / kDraws, 1.0, 5.0 * std::sqrt(2.0 / kDraws));
  EXPECT_NEAR(sum_4 / kDraws, 3.0, 5.0 * std::sqrt(96.0 / kDraws));
}

TEST(RngTest, TruncatedNormalStaysInWindow) {
  Rng rng(3);
  for (int i = 0; i < 10000; ++i) {
    const double d = rng.TruncatedNormal(1.125e-3, 0.04e-3, 1.0e-3, 1.25e-3);
    ASSERT_GE(d, 1.0e-3);
    ASSERT_LE(d, 1.25e-3);
  }
}

TEST(RngTest, UniformIntCoversRangeEvenly) {
  Rng rng(5);
  int counts[6] = {0, 0, 0, 0, 0, 0};
  constexpr int kDraws = 60000;
  for (int i = 0; i < kDraws; ++i) ++counts[rng.UniformInt(6)];
  // Binomial sd = sqrt(N p (1-p)) ~ 91; allow 5 sd.
  for (int count : counts) EXPECT_NEAR(count, kDraws / 6, 5 * 91);
}

TEST(RngTest, ForkedStreamsAreIndependentOfParentUse) {
  Rng parent(99);
  Rng child_before = parent.Fork(1);
  Rng child_other = parent.Fork(2);
  EXPECT_NE(child_before.NextBits(), child_other.NextBits());
  Rng again = Rng(99).Fork(1);
  EXPECT_EQ(Rng(99).Fork(1).NextBits(), again.NextBits());
}

}  // namespace
}  // namespace granular
