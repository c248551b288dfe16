// The rule for continuing a run from a checkpoint written under another config: only durations
// of unfinished stages may change, the current stage may not end before the checkpoint, and the
// time series needs a set interval.
#include "granular/sim/restart_config.h"

#include "granular/sim/study_config.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

constexpr double kTimeStep = 1e-3;

proto::Study ThreeStages() {
  auto study = ParseStudy(R"pb(
    name: "restart_rule"
    stages { name: "fill" duration_s: 0.1 }
    stages { name: "spin_up" duration_s: 0.2 }
    stages { name: "sample" duration_s: 0.5 }
    output { time_series_interval_s: 0.01 }
  )pb", "restart_rule");
  EXPECT_TRUE(study.ok()) << study.status();
  return *study;
}

TEST(RestartConfigTest, SameConfigHasNoChanges) {
  const proto::Study study = ThreeStages();
  const auto changes = CheckRestartConfig(study, study, {2, 100, kTimeStep});
  ASSERT_TRUE(changes.ok()) << changes.status();
  EXPECT_TRUE(changes->empty());
}

TEST(RestartConfigTest, LengthenedCurrentAndLaterStagesAreListed) {
  const proto::Study written = ThreeStages();
  proto::Study current = written;
  current.mutable_stages(1)->set_duration_s(0.4);
  current.mutable_stages(2)->set_duration_s(1.5);
  const auto changes = CheckRestartConfig(written, current, {1, 150, kTimeStep});
  ASSERT_TRUE(changes.ok()) << changes.status();
  ASSERT_EQ(changes->size(), 2u);
  EXPECT_EQ((*changes)[0], "stage 'spin_up': duration_s 0.2 -> 0.4 s");
  EXPECT_EQ((*changes)[1], "stage 'sample': duration_s 0.5 -> 1.5 s");
}

TEST(RestartConfigTest, ShorteningAheadOfTheCheckpointIsAllowed) {
  const proto::Study written = ThreeStages();
  proto::Study current = written;
  current.mutable_stages(2)->set_duration_s(0.3);
  EXPECT_TRUE(CheckRestartConfig(written, current, {2, 250, kTimeStep}).ok());
}

TEST(RestartConfigTest, RefusesAStageEndingAtOrBeforeTheCheckpoint) {
  const proto::Study written = ThreeStages();
  proto::Study current = written;
  current.mutable_stages(2)->set_duration_s(0.3);
  for (const int64_t steps : {300, 301}) {
    const auto changes = CheckRestartConfig(written, current, {2, steps, kTimeStep});
    ASSERT_FALSE(changes.ok()) << steps;
    EXPECT_NE(changes.status().message().find("stages[sample].duration_s = 0.3 s"),
              std::string::npos)
        << changes.status().message();
  }
}

TEST(RestartConfigTest, RefusesAFinishedStagesDuration) {
  const proto::Study written = ThreeStages();
  proto::Study current = written;
  current.mutable_stages(1)->set_duration_s(0.25);
  const auto changes = CheckRestartConfig(written, current, {2, 10, kTimeStep});
  ASSERT_FALSE(changes.ok());
  EXPECT_NE(changes.status().message().find("different config"), std::string::npos);
  EXPECT_NE(changes.status().message().find("duration_s"), std::string::npos)
      << changes.status().message();
}

TEST(RestartConfigTest, TheOutputFileMayBeRenamed) {
  const proto::Study written = ThreeStages();
  proto::Study current = written;
  current.mutable_output()->set_path("longer.h5");
  current.mutable_stages(2)->set_duration_s(1.0);
  const auto changes = CheckRestartConfig(written, current, {2, 10, kTimeStep});
  ASSERT_TRUE(changes.ok()) << changes.status();
  EXPECT_EQ(changes->size(), 1u);
}

TEST(RestartConfigTest, RefusesAnyOtherField) {
  const proto::Study written = ThreeStages();
  proto::Study current = written;
  current.set_seed(written.seed() + 1);
  current.mutable_stages(2)->set_duration_s(1.0);
  const auto changes = CheckRestartConfig(written, current, {2, 10, kTimeStep});
  ASSERT_FALSE(changes.ok());
  EXPECT_NE(changes.status().message().find("seed"), std::string::npos)
      << changes.status().message();
}

TEST(RestartConfigTest, RefusesALengthChangeWithoutASetTimeSeriesInterval) {
  proto::Study written = ThreeStages();
  written.mutable_output()->clear_time_series_interval_s();
  proto::Study current = written;
  current.mutable_stages(2)->set_duration_s(1.0);
  const auto changes = CheckRestartConfig(written, current, {2, 10, kTimeStep});
  ASSERT_FALSE(changes.ok());
  EXPECT_NE(changes.status().message().find("output.time_series_interval_s"), std::string::npos);
  // Unchanged durations need no interval.
  EXPECT_TRUE(CheckRestartConfig(written, written, {2, 10, kTimeStep}).ok());
}

}  // namespace
}  // namespace granular
