#include "tests/restart_testing.h"

#include <filesystem>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"
#include "tests/dem/dem_test_util.h"

namespace granular {

using dem_test::SameBits;

void ExpectSameRun(const RunRecord& a, const RunRecord& b, const std::string& what) {
  ASSERT_EQ(a.frames.size(), b.frames.size()) << what;
  for (int64_t f = 0; f < a.frames.size(); ++f) {
    const absl::StatusOr<Snapshot> read_x = a.frames.Read(f);
    const absl::StatusOr<Snapshot> read_y = b.frames.Read(f);
    ASSERT_TRUE(read_x.ok()) << what << ": " << read_x.status();
    ASSERT_TRUE(read_y.ok()) << what << ": " << read_y.status();
    const Snapshot& x = *read_x;
    const Snapshot& y = *read_y;
    EXPECT_EQ(x.step, y.step) << what << ", frame " << f;
    EXPECT_EQ(a.frames.stamps()[f].step, x.step) << what << ", frame " << f;
    EXPECT_TRUE(SameBits(std::vector<double>{a.frames.stamps()[f].time, x.time},
                         std::vector<double>{b.frames.stamps()[f].time, y.time}))
        << what << ", frame " << f;
    EXPECT_TRUE(SameBits(x.particles.positions, y.particles.positions)) << what << ", frame " << f;
    EXPECT_TRUE(SameBits(x.particles.velocities, y.particles.velocities))
        << what << ", frame " << f;
    EXPECT_TRUE(SameBits(x.particles.angular_velocities, y.particles.angular_velocities))
        << what << ", frame " << f;
    EXPECT_TRUE(SameBits(x.contacts.normal_forces, y.contacts.normal_forces))
        << what << ", frame " << f;
    EXPECT_TRUE(SameBits(x.contacts.tangential_forces, y.contacts.tangential_forces))
        << what << ", frame " << f;
  }
  EXPECT_TRUE(SameBits(a.time_series.times, b.time_series.times)) << what;
  EXPECT_TRUE(SameBits(a.stage_start_times_s, b.stage_start_times_s)) << what;
  EXPECT_EQ(a.stage_end_reasons, b.stage_end_reasons) << what;
  ASSERT_EQ(a.time_series.samples.size(), b.time_series.samples.size()) << what;
  for (size_t k = 0; k < a.time_series.samples.size(); ++k) {
    EXPECT_TRUE(SameBits(a.time_series.samples[k], b.time_series.samples[k]))
        << what << ", sample " << k;
  }
}

absl::StatusOr<RunRecord> KillAndRestart(const proto::Study& study, RunOptions options,
                                         int64_t abort_after_step) {
  options.restart = false;
  options.abort_after_step = abort_after_step;
  absl::StatusOr<RunRecord> killed = RunStudy(study, options);
  if (!killed.ok()) return killed.status();
  if (!killed->aborted) {
    return absl::FailedPreconditionError(
        absl::StrCat("the run finished before step ", abort_after_step));
  }
  if (!std::filesystem::exists(options.checkpoint_path)) {
    return absl::FailedPreconditionError(
        absl::StrCat("no checkpoint written before step ", abort_after_step));
  }
  options.abort_after_step = -1;
  options.restart = true;
  return RunStudy(study, options);
}

}  // namespace granular
