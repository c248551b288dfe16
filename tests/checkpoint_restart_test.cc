// A run stopped after a checkpoint and restarted from it ends bit-identical to a run that was
// never interrupted (the stop happens between checkpoints, as a SIGKILL would); a finished run
// whose last stage is lengthened continues from its last checkpoint into the same bits as a
// fresh run of the longer config.
#include <cstdlib>
#include <string>

#include "granular/sim/study_config.h"
#include "granular/sim/study_runner.h"
#include "gtest/gtest.h"
#include "tests/restart_testing.h"

namespace granular {
namespace {

TEST(CheckpointRestartTest, RestartedRunIsBitIdentical) {
  auto study = LoadStudy("tests/configs/tiny_collapse.pbtxt");
  ASSERT_TRUE(study.ok()) << study.status();
  const std::string checkpoint = std::string(std::getenv("TEST_TMPDIR")) + "/run.ckpt";

  RunOptions options;
  options.base_dir = "tests/configs";
  options.quiet = true;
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
  RunOptions options;
  options.base_dir = "tests/configs";
  options.quiet = true;
  study->mutable_output()->set_checkpoint_interval_steps(0);
  auto without = RunStudy(*study, options);
  ASSERT_TRUE(without.ok()) << without.status();
  for (const int64_t interval : {700, 1000}) {
    SCOPED_TRACE(interval);
    study->mutable_output()->set_checkpoint_interval_steps(interval);
    options.checkpoint_path =
        std::string(std::getenv("TEST_TMPDIR")) + "/interval" + std::to_string(interval) + ".ckpt";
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
  RunOptions options;
  options.base_dir = "tests/configs";
  options.quiet = true;
  auto uninterrupted = RunStudy(*study, options);
  ASSERT_TRUE(uninterrupted.ok()) << uninterrupted.status();

  options.checkpoint_path = std::string(std::getenv("TEST_TMPDIR")) + "/forced.ckpt";
  auto restarted = KillAndRestart(*study, options, 6500);
  ASSERT_TRUE(restarted.ok()) << restarted.status();
  ExpectSameRun(*restarted, *uninterrupted, "restarted vs uninterrupted, interval 3");
}

TEST(CheckpointRestartTest, RefusesCheckpointOfAnotherConfig) {
  auto study = LoadStudy("tests/configs/tiny_collapse.pbtxt");
  ASSERT_TRUE(study.ok());
  const std::string checkpoint = std::string(std::getenv("TEST_TMPDIR")) + "/other.ckpt";
  RunOptions options;
  options.base_dir = "tests/configs";
  options.quiet = true;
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

  RunOptions options;
  options.base_dir = "tests/configs";
  options.quiet = true;
  auto fresh = RunStudy(long_run, options);
  ASSERT_TRUE(fresh.ok()) << fresh.status();

  // The short run ends between checkpoints, so the restart repeats the steps after its last one.
  options.checkpoint_path = std::string(std::getenv("TEST_TMPDIR")) + "/lengthen.ckpt";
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
