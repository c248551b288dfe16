// A wall motion that starts with a stage (PrescribedRotation.start_stage) on the sim-to-real
// quasi-2D drum: it is the run whose motions start at the time the stage started, bit for bit;
// a longer fill moves the start with it where an absolute start time would turn the drum during
// the fill; a restart from a checkpoint taken after the start continues it bit for bit; and a
// start stage that names no stage, or one given beside a start time, is refused.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_format.h"
#include "granular/sim/study_config.h"
#include "granular/sim/study_runner.h"
#include "gtest/gtest.h"
#include "tests/dem/dem_test_util.h"
#include "tests/restart_testing.h"

namespace granular {
namespace {

constexpr char kDrum[] = "studies/sim2real/configs/drum_fast.pbtxt";

// The drum with a short spin-up and sampling, its three turning walls starting with "spin_up"
// (the stock config starts them at the fill's 0.2 s).
proto::Study DrumStartingWithSpinUp(double fill_s) {
  absl::StatusOr<proto::Study> study = LoadStudy(kDrum);
  if (!study.ok()) {
    ADD_FAILURE() << study.status();
    return proto::Study();
  }
  study->mutable_stages(0)->set_duration_s(fill_s);
  study->mutable_stages(1)->set_duration_s(0.06);
  study->mutable_stages(2)->set_duration_s(0.02);
  study->mutable_output()->set_frame_interval_s(0.01);
  study->mutable_output()->set_frames_start_time_s(0.0);
  for (proto::Wall& wall : *study->mutable_walls()) {
    wall.mutable_rotation()->set_start_time_s(0.0);
    wall.mutable_rotation()->set_start_stage("spin_up");
  }
  return *study;
}

proto::Study WithAbsoluteStart(proto::Study study, double start_time_s) {
  for (proto::Wall& wall : *study.mutable_walls()) {
    wall.mutable_rotation()->clear_start_stage();
    wall.mutable_rotation()->set_start_time_s(start_time_s);
  }
  return study;
}

RunOptions QuietOptions() {
  RunOptions options;
  options.base_dir = "studies/sim2real/configs";
  options.quiet = true;
  return options;
}

RunRecord RunDrum(const proto::Study& study, RunOptions options = QuietOptions()) {
  const absl::Status valid = ValidateStudy(study);
  EXPECT_TRUE(valid.ok()) << valid;
  absl::StatusOr<RunRecord> record = RunStudy(study, options);
  EXPECT_TRUE(record.ok()) << record.status();
  return record.ok() ? *std::move(record) : RunRecord();
}

std::vector<Eigen::Vector3d> LastPositions(const RunRecord& record) {
  const absl::StatusOr<Snapshot> last = record.frames.Read(record.frames.size() - 1);
  EXPECT_TRUE(last.ok()) << last.status();
  return last.ok() ? last->particles.positions : std::vector<Eigen::Vector3d>();
}

TEST(StageMotionTest, StartsAtTheStagesStartAndFollowsALongerFill) {
  for (const double fill_s : {0.2, 0.25}) {
    const proto::Study staged = DrumStartingWithSpinUp(fill_s);
    const RunRecord by_stage = RunDrum(staged);
    ASSERT_EQ(by_stage.stage_start_times_s.size(), 3u);
    const double spin_up_start = by_stage.stage_start_times_s[1];
    EXPECT_NEAR(spin_up_start, fill_s, by_stage.info.time_step);
    ExpectSameRun(by_stage, RunDrum(WithAbsoluteStart(staged, spin_up_start)),
                  absl::StrFormat("start_stage vs start_time_s = %.17g s", spin_up_start));
  }
  // The longer fill with the stock config's absolute 0.2 s turns the drum for its last 0.05 s
  // and ends elsewhere: the comparison above can tell the two apart.
  const proto::Study longer = DrumStartingWithSpinUp(0.25);
  EXPECT_FALSE(dem_test::SameBits(LastPositions(RunDrum(longer)),
                                  LastPositions(RunDrum(WithAbsoluteStart(longer, 0.2)))));
}

TEST(StageMotionTest, RestartAfterTheStartIsBitIdentical) {
  const proto::Study study = DrumStartingWithSpinUp(0.2);
  const RunRecord uninterrupted = RunDrum(study);
  RunOptions options = QuietOptions();
  options.checkpoint_path = std::string(std::getenv("TEST_TMPDIR")) + "/drum.ckpt";
  proto::Study checkpointed = study;
  const int64_t steps = static_cast<int64_t>(uninterrupted.steps);
  checkpointed.mutable_output()->set_checkpoint_interval_steps(steps / 10);
  // Killed in the sampling stage, well after the spin-up started the walls.
  absl::StatusOr<RunRecord> restarted = KillAndRestart(checkpointed, options, steps - steps / 20);
  ASSERT_TRUE(restarted.ok()) << restarted.status();
  ExpectSameRun(*restarted, uninterrupted, "restarted vs uninterrupted");
}

TEST(StageMotionTest, BadStartStagesAreRefused) {
  proto::Study study = DrumStartingWithSpinUp(0.2);
  study.mutable_walls(0)->mutable_rotation()->set_start_stage("spinup");
  absl::Status status = ValidateStudy(study);
  ASSERT_FALSE(status.ok());
  for (const char* named : {"walls[0].rotation.start_stage", "'spinup'", "'fill'", "'spin_up'",
                            "'sample'"}) {
    EXPECT_NE(status.message().find(named), std::string::npos) << status;
  }
  study = DrumStartingWithSpinUp(0.2);
  study.mutable_walls(1)->mutable_rotation()->set_start_time_s(0.2);
  status = ValidateStudy(study);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("walls[1].rotation.start_time_s = 0.2"), std::string::npos)
      << status;
  EXPECT_NE(status.message().find("give one"), std::string::npos) << status;
  study = WithAbsoluteStart(DrumStartingWithSpinUp(0.2), -0.1);
  status = ValidateStudy(study);
  ASSERT_FALSE(status.ok());
  EXPECT_NE(status.message().find("walls[0].rotation.start_time_s"), std::string::npos) << status;
}

}  // namespace
}  // namespace granular
