#include "granular/common/rng.h"

#include <cmath>

#include "granular/common/check.h"

namespace granular {
namespace {

uint64_t SplitMix64(uint64_t& x) {
  uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

uint64_t RotateLeft(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

constexpr double kTwoPi = 6.283185307179586476925286766559;

}  // namespace

Rng::Rng(uint64_t seed) {
  uint64_t x = seed;
  for (uint64_t& word : state_) word = SplitMix64(x);
}

uint64_t Rng::NextBits() {
  const uint64_t result = RotateLeft(state_[1] * 5, 7) * 9;
  const uint64_t t = state_[1] << 17;
  state_[2] ^= state_[0];
  state_[3] ^= state_[1];
  state_[1] ^= state_[2];
  state_[0] ^= state_[3];
  state_[2] ^= t;
  state_[3] = RotateLeft(state_[3], 45);
  return result;
}

double Rng::Uniform() { return static_cast<double>(NextBits() >> 11) * 0x1.0p-53; }

double Rng::Uniform(double low, double high) { return low + (high - low) * Uniform(); }

double Rng::Normal() {
  if (has_spare_normal_) {
    has_spare_normal_ = false;
    return spare_normal_;
  }
  // 1 - Uniform() lies in (0, 1], so the logarithm is finite.
  const double radius = std::sqrt(-2.0 * std::log(1.0 - Uniform()));
  const double angle = kTwoPi * Uniform();
  spare_normal_ = radius * std::sin(angle);
  has_spare_normal_ = true;
  return radius * std::cos(angle);
}

double Rng::Normal(double mean, double standard_deviation) {
  return mean + standard_deviation * Normal();
}

double Rng::TruncatedNormal(double mean, double standard_deviation, double low, double high) {
  GRANULAR_CHECK(low <= high);
  // Rejection is what the thesis describes ("rejecting over and under-sized spheres"); guard
  // against a window so far in the tail that it would never terminate.
  constexpr int kMaxDraws = 1000000;
  for (int draw = 0; draw < kMaxDraws; ++draw) {
    const double value = Normal(mean, standard_deviation);
    if (value >= low && value <= high) return value;
  }
  GRANULAR_CHECK(false, "TruncatedNormal: window has negligible probability");
  return mean;
}

uint64_t Rng::UniformInt(uint64_t n) {
  GRANULAR_CHECK(n > 0);
  const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  uint64_t bits;
  do {
    bits = NextBits();
  } while (bits >= limit);
  return bits % n;
}

Rng Rng::Fork(uint64_t stream_id) const {
  uint64_t x = state_[0] ^ RotateLeft(state_[2], 23) ^ (stream_id * 0xd1342543de82ef95ULL);
  return Rng(SplitMix64(x));
}

}  // namespace granular
