// recent_rate.h -- steps per second over the last few minutes of a run, for its progress line.
// A rate averaged since the start reads a SIGSTOP pause (a run held for a CI job) or a slow
// fill as if the whole run were that slow, and its ETA stays wrong for hours after: a lite drum
// paused for 30 min in its first hour read 15 steps/s while stepping at 58.
#ifndef GRANULAR_SIM_RECENT_RATE_H_
#define GRANULAR_SIM_RECENT_RATE_H_

#include <cstdint>
#include <deque>
#include <utility>

namespace granular {

class RecentRate {
 public:
  // `window_s` > 0: how far back the rate reaches.
  explicit RecentRate(double window_s) : window_s_(window_s) {}

  // Adds the step count reached at `time_s` (non-decreasing) and returns the steps per second
  // since the newest earlier sample at or before the window's start (time_s - window_s), so
  // over at least the window; since the oldest sample while none is that old. 0 until two
  // samples exist.
  double Add(double time_s, int64_t step) {
    samples_.emplace_back(time_s, step);
    while (samples_.size() > 2 && samples_[1].first <= time_s - window_s_) samples_.pop_front();
    const auto& [first_time_s, first_step] = samples_.front();
    const double span_s = time_s - first_time_s;
    return span_s > 0.0 ? (step - first_step) / span_s : 0.0;
  }

 private:
  double window_s_;
  std::deque<std::pair<double, int64_t>> samples_;
};

}  // namespace granular

#endif  // GRANULAR_SIM_RECENT_RATE_H_
