// A run stopped after a checkpoint and restarted from it ends bit-identical to a run that was
// never interrupted (the stop happens between checkpoints, as a SIGKILL would); a finished run
// whose last stage is lengthened continues from its last checkpoint into the same bits as a
// fresh run of the longer config.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "granular/sim/study_config.h"
#include "granular/sim/study_runner.h"
#include "gtest/gtest.h"
#include "tests/restart_testing.h"

namespace granular {
namespace {

// The tiny column collapse with a frame every 0.002 s (31 frames, so the spool has some).
proto::Study FrequentFramesStudy() {
  absl::StatusOr<proto::Study> study = LoadStudy("tests/configs/tiny_collapse.pbtxt");
  if (!study.ok()) {
    ADD_FAILURE() << study.status();
    return proto::Study();
  }
  study->mutable_output()->set_frame_interval_s(0.002);
  return *study;
}

RunOptions QuietOptions() {
  RunOptions options;
  options.base_dir = "tests/configs";
  options.quiet = true;
  return options;
}

std::string TempPath(const std::string& name) {
  return std::string(std::getenv("TEST_TMPDIR")) + "/" + name;
}

TEST(CheckpointRestartTest, RestartedRunIsBitIdentical) {
  auto study = LoadStudy("tests/configs/tiny_collapse.pbtxt");
  ASSERT_TRUE(study.ok()) << study.status();
  const std::string checkpoint = TempPath("run.ckpt");

  RunOptions options = QuietOptions();
  auto uninterrupted = RunStudy(*study, options);
  ASSERT_TRUE(uninterrupted.ok()) << uninterrupted.status();

  options.checkpoint_path = checkpoint;
  // Checkpoints at the first rebuild after every 1000 steps; dying at 6500, between two, leaves
  // the last one taken before it.
  auto restarted = KillAndRestart(*study, options, 6500);
  ASSERT_TRUE(restarted.ok()) << restarted.status();
  ExpectSameRun(*restarted, *uninterrupted, "restarted vs uninterrupted");
  EXPECT_EQ(uninterrupted->stage_end_reasons, (std::vector<std::string>{"duration", "duration"}));
}

// Checkpoints wait for a step that rebuilt the neighbour lists anyway, so how often they are
// taken, and whether a file is written, leaves the trajectory alone.
TEST(CheckpointRestartTest, CheckpointIntervalDoesNotChangeTheRun) {
  auto study = LoadStudy("tests/configs/tiny_collapse.pbtxt");
  ASSERT_TRUE(study.ok()) << study.status();
  RunOptions options = QuietOptions();
  study->mutable_output()->set_checkpoint_interval_steps(0);
  auto without = RunStudy(*study, options);
  ASSERT_TRUE(without.ok()) << without.status();
  for (const int64_t interval : {700, 1000}) {
    SCOPED_TRACE(interval);
    study->mutable_output()->set_checkpoint_interval_steps(interval);
    options.checkpoint_path = TempPath("interval" + std::to_string(interval) + ".ckpt");
    auto with = RunStudy(*study, options);
    ASSERT_TRUE(with.ok()) << with.status();
    ExpectSameRun(*with, *without, "with vs without checkpoints");
  }
}

// An interval shorter than the gaps between rebuilds makes the runner force rebuilds; a restart
// from such a checkpoint still ends bit-identical to the uninterrupted run of that interval.
TEST(CheckpointRestartTest, ForcedRebuildCheckpointsRestartBitIdentical) {
  auto study = LoadStudy("tests/configs/tiny_collapse.pbtxt");
  ASSERT_TRUE(study.ok()) << study.status();
  study->mutable_output()->set_checkpoint_interval_steps(3);
  RunOptions options = QuietOptions();
  auto uninterrupted = RunStudy(*study, options);
  ASSERT_TRUE(uninterrupted.ok()) << uninterrupted.status();

  options.checkpoint_path = TempPath("forced.ckpt");
  auto restarted = KillAndRestart(*study, options, 6500);
  ASSERT_TRUE(restarted.ok()) << restarted.status();
  ExpectSameRun(*restarted, *uninterrupted, "restarted vs uninterrupted, interval 3");
}

// A SIGKILL can land while a frame is being appended to the spool: the restart cuts the spool
// back to where the checkpoint says it ended, and the half-written frame is written again.
TEST(CheckpointRestartTest, RestartDropsWhatTheKilledRunSpooledAfterItsCheckpoint) {
  const proto::Study study = FrequentFramesStudy();
  RunOptions options = QuietOptions();
  auto uninterrupted = RunStudy(study, options);
  ASSERT_TRUE(uninterrupted.ok()) << uninterrupted.status();

  options.checkpoint_path = TempPath("torn.ckpt");
  options.abort_after_step = 6500;
  auto killed = RunStudy(study, options);
  ASSERT_TRUE(killed.ok()) << killed.status();
  ASSERT_TRUE(killed->aborted);
  const std::string spool = FrameSpoolPath(options.checkpoint_path);
  {
    std::ofstream torn(spool, std::ios::binary | std::ios::app);
    torn << std::string(777, '\x5a');
  }
  options.abort_after_step = -1;
  options.restart = true;
  auto restarted = RunStudy(study, options);
  ASSERT_TRUE(restarted.ok()) << restarted.status();
  EXPECT_EQ(restarted->frames.where(), spool);
  ExpectSameRun(*restarted, *uninterrupted, "restarted over a torn spool vs uninterrupted");
}

// The frames live in the spool, not in the checkpoint: the checkpoint (engine state with its
// contact histories, time series, config; here ~4 frames' worth) does not grow with the frames
// made (it held all of them before: 4.1 GB for a lite drum, rewritten at every checkpoint).
TEST(CheckpointRestartTest, CheckpointHoldsNoFrames) {
  const proto::Study study = FrequentFramesStudy();
  RunOptions options = QuietOptions();
  options.checkpoint_path = TempPath("small.ckpt");
  auto run = RunStudy(study, options);
  ASSERT_TRUE(run.ok()) << run.status();
  ASSERT_GE(run->frames.size(), 20);
  const auto spool_bytes = std::filesystem::file_size(FrameSpoolPath(options.checkpoint_path));
  const auto checkpoint_bytes = std::filesystem::file_size(options.checkpoint_path);
  EXPECT_LT(checkpoint_bytes, spool_bytes / 4)
      << checkpoint_bytes << " bytes of checkpoint; " << run->frames.size() << " frames in "
      << spool_bytes << " bytes of spool";
}

// Spooling is where the frames are kept, nothing else: the record is the in-memory run's, and
// a spool given without checkpoints leaves no file behind.
TEST(CheckpointRestartTest, SpooledFramesAreTheInMemoryFrames) {
  const proto::Study study = FrequentFramesStudy();
  RunOptions options = QuietOptions();
  auto in_memory = RunStudy(study, options);
  ASSERT_TRUE(in_memory.ok()) << in_memory.status();
  EXPECT_EQ(in_memory->frames.where(), "memory");

  options.frame_spool_path = TempPath("anonymous.frames");
  auto spooled = RunStudy(study, options);
  ASSERT_TRUE(spooled.ok()) << spooled.status();
  EXPECT_EQ(spooled->frames.where(), options.frame_spool_path);
  EXPECT_FALSE(std::filesystem::exists(options.frame_spool_path));
  ExpectSameRun(*spooled, *in_memory, "spooled vs in memory");
}

TEST(CheckpointRestartTest, RefusesCheckpointOfAnotherConfig) {
  auto study = LoadStudy("tests/configs/tiny_collapse.pbtxt");
  ASSERT_TRUE(study.ok());
  const std::string checkpoint = TempPath("other.ckpt");
  RunOptions options = QuietOptions();
  options.checkpoint_path = checkpoint;
  // Past the first interval and the rebuild that takes its checkpoint.
  options.abort_after_step = 1500;
  ASSERT_TRUE(RunStudy(*study, options).ok());
  study->set_seed(study->seed() + 1);
  options.restart = true;
  options.abort_after_step = -1;
  const auto restarted = RunStudy(*study, options);
  ASSERT_FALSE(restarted.ok());
  EXPECT_NE(restarted.status().message().find("different config"), std::string::npos)
      << restarted.status().message();
}

TEST(CheckpointRestartTest, LengthenedLastStageContinuesLikeAFreshRun) {
  auto short_run = LoadStudy("tests/configs/tiny_collapse.pbtxt");
  ASSERT_TRUE(short_run.ok()) << short_run.status();
  proto::Study long_run = *short_run;
  const int last = long_run.stages_size() - 1;
  long_run.mutable_stages(last)->set_duration_s(1.5 * short_run->stages(last).duration_s());

  RunOptions options = QuietOptions();
  auto fresh = RunStudy(long_run, options);
  ASSERT_TRUE(fresh.ok()) << fresh.status();

  // The short run ends between checkpoints, so the restart repeats the steps after its last one.
  options.checkpoint_path = TempPath("lengthen.ckpt");
  auto finished = RunStudy(*short_run, options);
  ASSERT_TRUE(finished.ok()) << finished.status();
  ASSERT_NE(finished->steps % short_run->output().checkpoint_interval_steps(), 0);
  ASSERT_LT(finished->steps, fresh->steps);

  options.restart = true;
  auto lengthened = RunStudy(long_run, options);
  ASSERT_TRUE(lengthened.ok()) << lengthened.status();
  ASSERT_EQ(lengthened->steps, fresh->steps);
  ExpectSameRun(*lengthened, *fresh, "lengthened vs fresh");

  // Shortened to end before the checkpoint it restarts from: refused, naming the stage.
  proto::Study too_short = *short_run;
  too_short.mutable_stages(last)->set_duration_s(1e-4);
  const auto refused = RunStudy(too_short, options);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("stages[collapse].duration_s"), std::string::npos)
      << refused.status().message();
}

}  // namespace
}  // namespace granular
