// A run stopped after a checkpoint and restarted from it ends bit-identical to a run that was
// never interrupted (the stop happens between checkpoints, as a SIGKILL would).
#include <cstdio>
#include <cstring>
#include <string>

#include "granular/sim/study_config.h"
#include "granular/sim/study_runner.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

template <typename T>
bool SameBytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(T) * a.size()) == 0;
}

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
  // Checkpoints every 1000 steps; dying at 6500 leaves the one of step 6000 (which is inside the
  // second stage, after the tube walls were removed).
  options.abort_after_step = 6500;
  auto killed = RunStudy(*study, options);
  ASSERT_TRUE(killed.ok()) << killed.status();
  ASSERT_TRUE(killed->aborted);

  options.abort_after_step = -1;
  options.restart = true;
  auto restarted = RunStudy(*study, options);
  ASSERT_TRUE(restarted.ok()) << restarted.status();

  ASSERT_EQ(restarted->frames.size(), uninterrupted->frames.size());
  for (size_t f = 0; f < restarted->frames.size(); ++f) {
    const Snapshot& a = restarted->frames[f];
    const Snapshot& b = uninterrupted->frames[f];
    EXPECT_EQ(a.step, b.step);
    EXPECT_TRUE(SameBytes(a.particles.positions, b.particles.positions)) << "frame " << f;
    EXPECT_TRUE(SameBytes(a.particles.velocities, b.particles.velocities)) << "frame " << f;
    EXPECT_TRUE(SameBytes(a.particles.angular_velocities, b.particles.angular_velocities));
    EXPECT_TRUE(SameBytes(a.contacts.normal_forces, b.contacts.normal_forces)) << "frame " << f;
    EXPECT_TRUE(SameBytes(a.contacts.tangential_forces, b.contacts.tangential_forces));
  }
  EXPECT_TRUE(SameBytes(restarted->time_series.times, uninterrupted->time_series.times));
  EXPECT_TRUE(SameBytes(restarted->stage_start_times_s, uninterrupted->stage_start_times_s));
  EXPECT_EQ(restarted->stage_end_reasons, uninterrupted->stage_end_reasons);
  EXPECT_EQ(uninterrupted->stage_end_reasons, (std::vector<std::string>{"duration", "duration"}));
  ASSERT_EQ(restarted->time_series.samples.size(), uninterrupted->time_series.samples.size());
  for (size_t k = 0; k < restarted->time_series.samples.size(); ++k) {
    EXPECT_TRUE(SameBytes(restarted->time_series.samples[k], uninterrupted->time_series.samples[k]));
  }
}

TEST(CheckpointRestartTest, RefusesCheckpointOfAnotherConfig) {
  auto study = LoadStudy("tests/configs/tiny_collapse.pbtxt");
  ASSERT_TRUE(study.ok());
  const std::string checkpoint = std::string(std::getenv("TEST_TMPDIR")) + "/other.ckpt";
  RunOptions options;
  options.base_dir = "tests/configs";
  options.quiet = true;
  options.checkpoint_path = checkpoint;
  options.abort_after_step = 1000;
  ASSERT_TRUE(RunStudy(*study, options).ok());
  study->set_seed(study->seed() + 1);
  options.restart = true;
  options.abort_after_step = -1;
  const auto restarted = RunStudy(*study, options);
  ASSERT_FALSE(restarted.ok());
  EXPECT_NE(restarted.status().message().find("different config"), std::string::npos);
}

}  // namespace
}  // namespace granular
