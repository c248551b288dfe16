// A spin-up stage with a steady stop, run on the sim-to-real quasi-2D drum (1,391 beads turning
// at 90 deg/s, where the surface reaches its dynamic angle within ~70 deg of rotation): the stage
// ends at the first time-series sample where the steady rule holds, the bed's centre of mass
// then sits at a dynamic angle of repose, and the sampling frames start where the spin-up ended.
#include <cmath>
#include <string>
#include <vector>

#include "granular/sim/steady_window.h"
#include "granular/sim/study_config.h"
#include "granular/sim/study_runner.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

constexpr char kDrum[] = "studies/sim2real/configs/drum_fast.pbtxt";
constexpr double kWindow = 0.2;  // s: 18 deg of rotation, 10 samples

proto::Study SteadySpinUp(double max_tilt_change_deg) {
  auto study = LoadStudy(kDrum);
  EXPECT_TRUE(study.ok()) << study.status();
  proto::Stage* spin_up = study->mutable_stages(1);
  spin_up->set_duration_s(1.0);          // at most 90 deg
  spin_up->set_minimum_duration_s(0.3);  // past the ~30 deg that tilt the bed
  proto::SteadyStop* steady = spin_up->mutable_until_steady();
  steady->set_window_s(kWindow);
  steady->set_max_tilt_change_deg(max_tilt_change_deg);
  steady->set_max_kinetic_energy_relative_change(0.2);
  steady->mutable_axis()->set_x(1.0);
  study->mutable_stages(2)->set_duration_s(0.1);
  study->mutable_output()->set_frames_start_time_s(0.0);
  study->mutable_output()->set_frames_start_stage("sample");
  return *study;
}

std::optional<WindowChange> ChangeUpTo(const proto::Study& study, const TimeSeries& series,
                                       double last_time) {
  std::vector<double> times, tilt, energy;
  for (size_t k = 0; k < series.times.size() && series.times[k] <= last_time + 1e-12; ++k) {
    const std::vector<double>& s = series.samples[k];
    times.push_back(series.times[k]);
    tilt.push_back(TiltAboutAxisDeg(Eigen::Vector3d(s[3], s[4], s[5]), Eigen::Vector3d::Zero(),
                                    Eigen::Vector3d::UnitX(),
                                    Eigen::Vector3d(0.0, 0.0, study.gravity_m_per_s2().z())));
    energy.push_back(s[0]);
  }
  return TrailingWindowChange(times, tilt, energy, kWindow);
}

TEST(SteadyStopTest, SpinUpEndsAtTheFirstSteadySampleAndFramesStartThere) {
  const proto::Study study = SteadySpinUp(1.0);
  ASSERT_TRUE(ValidateStudy(study).ok()) << ValidateStudy(study);
  RunOptions options;
  options.base_dir = "studies/sim2real/configs";
  options.quiet = true;
  const auto record = RunStudy(study, options);
  ASSERT_TRUE(record.ok()) << record.status();
  const double dt = record->info.time_step;

  ASSERT_EQ(record->stage_start_times_s.size(), 3u);
  EXPECT_EQ(record->stage_end_reasons,
            (std::vector<std::string>{"duration", "steady", "duration"}));
  const double spin_up_start = record->stage_start_times_s[1];
  const double sample_start = record->stage_start_times_s[2];
  EXPECT_NEAR(spin_up_start, 0.2, dt);
  EXPECT_GE(sample_start - spin_up_start, 0.3 - dt);
  EXPECT_LT(sample_start - spin_up_start, 1.0 - dt);
  EXPECT_EQ(StageStartTime(study, *record, "sample"), sample_start);
  EXPECT_FALSE(StageStartTime(study, *record, "cooldown").has_value());

  // Steady where it stopped, not yet at the sample before (unless that was before the minimum).
  const auto at_stop = ChangeUpTo(study, record->time_series, sample_start);
  ASSERT_TRUE(at_stop.has_value());
  EXPECT_LE(std::abs(at_stop->tilt_change_deg), 1.0);
  EXPECT_LE(std::abs(at_stop->kinetic_energy_relative_change), 0.2);
  const double before = sample_start - study.output().time_series_interval_s();
  if (before - spin_up_start >= 0.3) {
    const auto at_before = ChangeUpTo(study, record->time_series, before);
    ASSERT_TRUE(at_before.has_value());
    EXPECT_FALSE(IsSteady(*at_before, 1.0, 0.2))
        << at_before->tilt_change_deg << " deg, " << at_before->kinetic_energy_relative_change;
  }

  // The flowing bed's centre of mass is tilted by a dynamic angle of repose (the drum's surface
  // reads theta_d ~ 30 deg; studies/sim2real/README.md), not by the fill's 0 or the wall's turn.
  size_t k = 0;
  while (record->time_series.times[k] < sample_start - 1e-12) ++k;
  const std::vector<double>& s = record->time_series.samples[k];
  const double tilt = std::abs(TiltAboutAxisDeg(Eigen::Vector3d(s[3], s[4], s[5]),
                                                Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(),
                                                Eigen::Vector3d(0.0, 0.0, -9.81)));
  EXPECT_GT(tilt, 20.0);
  EXPECT_LT(tilt, 40.0);

  // The run file's metadata carries the stage records bit for bit (drum_reanalyse reads them).
  RunMetadata metadata;
  PutStageRecords(study, *record, metadata);
  EXPECT_EQ(metadata.extra.at("stage.spin_up.ended_by"), "steady");
  RunRecord read_back;
  GetStageRecords(study, metadata, read_back);
  EXPECT_EQ(read_back.stage_start_times_s, record->stage_start_times_s);
  EXPECT_EQ(read_back.stage_end_reasons, record->stage_end_reasons);
  GetStageRecords(study, RunMetadata{}, read_back);  // a file from before stage records
  EXPECT_TRUE(read_back.stage_start_times_s.empty());

  // Frames: none before the sampling stage began, the first within one frame interval of it.
  ASSERT_GE(record->frames.size(), 2);
  EXPECT_GE(record->frames.stamps().front().time, sample_start - 0.5 * dt);
  EXPECT_LT(record->frames.stamps().front().time,
            sample_start + study.output().frame_interval_s());
}

TEST(SteadyStopTest, UnreachableToleranceRunsTheStageToItsFullDuration) {
  const proto::Study study = SteadySpinUp(1e-9);
  RunOptions options;
  options.base_dir = "studies/sim2real/configs";
  options.quiet = true;
  const auto record = RunStudy(study, options);
  ASSERT_TRUE(record.ok()) << record.status();
  EXPECT_EQ(record->stage_end_reasons,
            (std::vector<std::string>{"duration", "duration", "duration"}));
  EXPECT_NEAR(record->stage_start_times_s[2] - record->stage_start_times_s[1], 1.0,
              record->info.time_step);
}

}  // namespace
}  // namespace granular
