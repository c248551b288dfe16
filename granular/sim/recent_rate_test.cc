#include "granular/sim/recent_rate.h"

#include "gtest/gtest.h"

namespace granular {
namespace {

TEST(RecentRate, ZeroUntilTwoSamples) {
  RecentRate rate(300.0);
  EXPECT_EQ(rate.Add(0.0, 0), 0.0);
  EXPECT_DOUBLE_EQ(rate.Add(60.0, 3000), 50.0);
}

TEST(RecentRate, SteadyRateIsExact) {
  RecentRate rate(300.0);
  double last = 0.0;
  for (int k = 0; k <= 20; ++k) last = rate.Add(60.0 * k, 3480 * k);  // 58 steps/s
  EXPECT_DOUBLE_EQ(last, 58.0);
}

TEST(RecentRate, PauseIsForgottenOnceOutsideTheWindow) {
  // 58 steps/s for 30 min, held 30 min (no steps), then 58 steps/s again: the rate since the
  // start reads 29 an hour in; the recent rate reads 0 during the hold and 58 once the hold
  // has left the 5-min window.
  RecentRate rate(300.0);
  int64_t step = 0;
  double t = 0.0;
  for (; t < 1800.0; t += 60.0, step += 3480) rate.Add(t, step);
  double during_hold = -1.0;
  for (; t < 3600.0; t += 60.0) during_hold = rate.Add(t, step);
  EXPECT_EQ(during_hold, 0.0);
  double after = -1.0;
  for (int k = 0; k < 6; ++k, t += 60.0, step += 3480) after = rate.Add(t, step);
  EXPECT_DOUBLE_EQ(after, 58.0);
  EXPECT_LT(static_cast<double>(step) / t, 35.0);  // what the since-start rate would print
}

TEST(RecentRate, SparseSamplesKeepASpan) {
  // Reports further apart than the window (a terminal redraw after a long stop) still rate the
  // last interval rather than dividing by zero.
  RecentRate rate(10.0);
  rate.Add(0.0, 0);
  EXPECT_DOUBLE_EQ(rate.Add(100.0, 5000), 50.0);
  EXPECT_DOUBLE_EQ(rate.Add(300.0, 25000), 100.0);
}

}  // namespace
}  // namespace granular
