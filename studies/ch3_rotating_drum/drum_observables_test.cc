// Input checks of the drum analysis: a missing or out-of-range analysis parameter is an
// InvalidArgument naming it, before any frame is looked at. And the whole-surface summary of
// step 2 on a lattice bed with a known profile.
#include "studies/ch3_rotating_drum/drum_observables.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/status/status.h"
#include "analysis/coarse_grain/coarse_grain.h"
#include "analysis/voronoi/voronoi.h"
#include "granular/common/constants.h"
#include "granular/sim/study_config.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

constexpr char kCiConfig[] = "studies/ch3_rotating_drum/configs/drum_periodic_w33.69_ci.pbtxt";
constexpr char kNarrowCiConfig[] =
    "studies/ch3_rotating_drum/configs/drum_w10_mu0.4_w33.69_ci.pbtxt";

TEST(DrumObservablesTest, VoronoiContainerEndsAtTheRearPlaneAndTheFrontGlass) {
  absl::StatusOr<proto::Study> narrow = LoadStudy(kNarrowCiConfig);
  ASSERT_TRUE(narrow.ok()) << narrow.status();
  const analysis::VoronoiContainer walled = VoronoiContainerInWalls(*narrow);
  // Rear plane x = 0 (normal +x) and front glass x = W0 = 12 mm (normal −x), both turning
  // with the drum about x; the domain box reaches 2.5 mm beyond either.
  EXPECT_EQ(walled.min.x(), 0.0);
  EXPECT_EQ(walled.max.x(), 0.012);
  EXPECT_EQ(walled.min.y(), narrow->domain().min_m().y());
  EXPECT_EQ(walled.max.z(), narrow->domain().max_m().z());

  absl::StatusOr<proto::Study> periodic = LoadStudy(kCiConfig);
  ASSERT_TRUE(periodic.ok()) << periodic.status();
  const analysis::VoronoiContainer slice = VoronoiContainerInWalls(*periodic);
  EXPECT_TRUE(slice.periodic[0]);
  EXPECT_EQ(slice.min.x(), periodic->domain().min_m().x());
  EXPECT_EQ(slice.max.x(), periodic->domain().max_m().x());

  // Which planes count as staying put is granular/sim:stationary_walls_test's; how the faces
  // move and what that does to the cells, analysis/voronoi:voronoi_test's.
}

TEST(DrumObservablesTest, BoxLengthOutsideItsRangeIsRejectedByName) {
  absl::StatusOr<proto::Study> study = LoadStudy(kCiConfig);
  ASSERT_TRUE(study.ok()) << study.status();
  for (const double bad : {0.0, 0.4, 5.5, -2.0}) {
    (*study->mutable_analysis_parameters())["box_length_xz_diameters"] = bad;
    const absl::StatusOr<DrumAnalysis> analysis = AnalyseDrumRun(*study, RunRecord{});
    ASSERT_FALSE(analysis.ok()) << bad;
    EXPECT_EQ(analysis.status().code(), absl::StatusCode::kInvalidArgument);
    const std::string message(analysis.status().message());
    EXPECT_NE(message.find("box_length_xz_diameters"), std::string::npos) << message;
    EXPECT_NE(message.find("[0.5, 5]"), std::string::npos) << message;
  }
}

TEST(DrumObservablesTest, PaperSpeedMustBePositive) {
  absl::StatusOr<proto::Study> study = LoadStudy(kCiConfig);
  ASSERT_TRUE(study.ok()) << study.status();
  for (const double bad : {0.0, -33.69}) {
    (*study->mutable_analysis_parameters())["paper_speed_deg_per_s"] = bad;
    const absl::StatusOr<DrumAnalysis> analysis = AnalyseDrumRun(*study, RunRecord{});
    ASSERT_FALSE(analysis.ok()) << bad;
    const std::string message(analysis.status().message());
    EXPECT_NE(message.find("paper_speed_deg_per_s\"] = "), std::string::npos) << message;
    EXPECT_NE(message.find("must be a positive speed"), std::string::npos) << message;
  }
}

TEST(DrumObservablesTest, MissingRequiredParameterIsNamed) {
  absl::StatusOr<proto::Study> study = LoadStudy(kCiConfig);
  ASSERT_TRUE(study.ok()) << study.status();
  study->mutable_analysis_parameters()->erase("box_length_y_diameters");
  const absl::StatusOr<DrumAnalysis> analysis = AnalyseDrumRun(*study, RunRecord{});
  ASSERT_FALSE(analysis.ok());
  EXPECT_EQ(analysis.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(analysis.status().message()).find("box_length_y_diameters"),
            std::string::npos);
}

// The configs leave the sampling start to the run: where its stage "sample" began.
TEST(DrumObservablesTest, SamplingStartsWhereTheRunsSampleStageBegan) {
  absl::StatusOr<proto::Study> study = LoadStudy(kCiConfig);
  ASSERT_TRUE(study.ok()) << study.status();
  ASSERT_EQ(study->analysis_parameters().count("sample_start_time_s"), 0u);
  absl::StatusOr<DrumAnalysis> analysis = AnalyseDrumRun(*study, RunRecord{});
  ASSERT_FALSE(analysis.ok());
  EXPECT_NE(std::string(analysis.status().message()).find("sample_start_time_s"),
            std::string::npos)
      << analysis.status();
  RunRecord record;
  record.stage_start_times_s = {0.0, 0.3, 1.625};
  analysis = AnalyseDrumRun(*study, record);
  ASSERT_FALSE(analysis.ok());
  EXPECT_NE(std::string(analysis.status().message()).find("0 frames at t >= 1.625"),
            std::string::npos)
      << analysis.status();
  (*study->mutable_analysis_parameters())["sample_start_time_s"] = 2.5;  // an override wins
  analysis = AnalyseDrumRun(*study, record);
  EXPECT_NE(std::string(analysis.status().message()).find("0 frames at t >= 2.5"),
            std::string::npos)
      << analysis.status();
}

// An allowed value passes the parameter checks; with no frames the analysis then stops on the
// sampling window, not on the box.
TEST(DrumObservablesTest, AllowedBoxLengthPassesTheParameterCheck) {
  absl::StatusOr<proto::Study> study = LoadStudy(kCiConfig);
  ASSERT_TRUE(study.ok()) << study.status();
  (*study->mutable_analysis_parameters())["box_length_xz_diameters"] = 1.0;
  const absl::StatusOr<DrumAnalysis> analysis = AnalyseDrumRun(*study, RunRecord{});
  ASSERT_FALSE(analysis.ok());
  EXPECT_EQ(std::string(analysis.status().message()).find("box_length_xz_diameters"),
            std::string::npos)
      << analysis.status();
}

// A bed (drum axis x, 4 d wide) whose surface rises at 30° for |h| <= 10 d and bends to 12° on
// the upper (+h) side and to 20° on the lower side beyond it. Each d-wide column holds a row of
// four beads exactly on the surface over a lattice bed below it, so the column heights (the
// rank-2 bead) are the surface itself and every straight piece is fitted exactly. With R = 40 d
// the end segments are 20-32 d from the axis, past the knee.
TEST(DrumObservablesTest, WholeSurfaceReadsEndAnglesAndTheSShape) {
  const double d = 1e-3, radius = 40 * d, knee = 10 * d;
  const double centre = std::tan(30.0 * kDegreesToRadians);
  const double upper = std::tan(12.0 * kDegreesToRadians), lower = std::tan(20.0 * kDegreesToRadians);
  auto surface_height = [&](double h) {
    const double inner = std::clamp(h, -knee, knee);
    return centre * inner + (h > knee ? upper : lower) * (h - inner);
  };
  Snapshot bed;
  auto add = [&bed, d](const Eigen::Vector3d& x) {
    bed.particles.ids.push_back(static_cast<int64_t>(bed.particles.ids.size()));
    bed.particles.positions.push_back(x);
    bed.particles.radii.push_back(0.5 * d);
    bed.particles.is_fixed.push_back(0);
  };
  const int n = static_cast<int>(radius / d);
  for (int j = -n; j < n; ++j) {
    const double h = (j + 0.5) * d;
    const double top = surface_height(h);
    for (int i = 0; i < 4; ++i) {
      add(Eigen::Vector3d((i + 0.5) * d, h, top));
      for (double z = top - d; z > -radius; z -= d) add(Eigen::Vector3d((i + 0.5) * d, h, z));
    }
  }
  analysis::DrumSurfaceOptions options;
  options.mean_diameter = d;
  options.column_width = d;
  options.half_span = knee;
  options.drum_width = 4 * d;
  DrumAnalysis out;
  FrameStore frames;
  ASSERT_TRUE(frames.Append(bed).ok());
  ASSERT_TRUE(frames.Append(bed).ok());
  ASSERT_TRUE(AddWholeSurface(frames, 0, options, radius, 30.0, 0.0, d, &out).ok());
  // Exact up to round-off (1e-9°).
  EXPECT_NEAR(out.scalars.at("surface_angle_upper_end_deg"), 12.0, 1e-9);
  EXPECT_NEAR(out.scalars.at("surface_angle_lower_end_deg"), 20.0, 1e-9);
  EXPECT_NEAR(out.scalars.at("surface_s_shape_deg"), 30.0 - 16.0, 1e-9);
  // 64 columns over ±32 d; the departure of the outermost upper column from the central line
  // is the bend's, (tan 12° − tan 30°)(31.5 d − 10 d).
  const std::string& table = out.tables.at("surface_profile.csv");
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 65);
  const std::string last_row = table.substr(table.rfind('\n', table.size() - 2) + 1);
  const double departure = std::stod(last_row.substr(last_row.find(',', last_row.find(',') + 1) + 1));
  EXPECT_NEAR(departure, (upper - centre) * 21.5, 1e-9);
  // The lower end becomes the upper one when the central line falls towards +h.
  Snapshot mirrored = bed;
  for (Eigen::Vector3d& x : mirrored.particles.positions) x.y() = -x.y();
  DrumAnalysis mirrored_out;
  FrameStore mirrored_frames;
  ASSERT_TRUE(mirrored_frames.Append(mirrored).ok());
  ASSERT_TRUE(
      AddWholeSurface(mirrored_frames, 0, options, radius, -30.0, 0.0, d, &mirrored_out).ok());
  EXPECT_NEAR(mirrored_out.scalars.at("surface_angle_upper_end_deg"), -12.0, 1e-9);
  EXPECT_NEAR(mirrored_out.scalars.at("surface_angle_lower_end_deg"), -20.0, 1e-9);
  EXPECT_NEAR(mirrored_out.scalars.at("surface_s_shape_deg"), 14.0, 1e-9);
}

// The creep-layer means take the rows strictly below z_th down to z_th + 10 d̄ inclusive, and skip
// rows without a value: on the §3.3 grid (step d̄) with z_th on row 12, rows 13 to 22. With
// d̄ = 1.125 mm the depths k·d̄ and z_th + 10 d̄ carry rounding (the runs write 28.000000000000004
// for row 28), which must not move a row in or out; with a power of two they are exact.
TEST(DrumObservablesTest, CreepLayerMeansSpanTenDiametersBelowZth) {
  for (const double d : {1.125e-3, 0x1p-10}) {
    SCOPED_TRACE(d);
    std::vector<analysis::WidthAverage> friction, fraction;
    for (int k = 0; k <= 40; ++k) {
      analysis::WidthAverage mu, phi;
      mu.z = phi.z = k * d;
      mu.mean = 0.01 * k;  // linear: the mean is the value at the range's middle
      if (k != 15) phi.mean = 0.5 + 0.001 * k;
      friction.push_back(mu);
      fraction.push_back(phi);
    }
    for (const double z_th_rows : {12.0, 18.0}) {
      SCOPED_TRACE(z_th_rows);
      std::map<std::string, double> scalars;
      AddCreepLayerMeans(friction, fraction, z_th_rows * d, d, &scalars);
      // Rows z_th + 1 .. z_th + 10: mean z_th + 5.5; φ without row 15 when it is in range.
      EXPECT_NEAR(scalars.at("creep_friction_ratio"), 0.01 * (z_th_rows + 5.5), 1e-12);
      const double rows_sum = 10.0 * (z_th_rows + 5.5);
      const bool skips_15 = z_th_rows < 15.0;
      EXPECT_NEAR(scalars.at("creep_volume_fraction"),
                  skips_15 ? 0.5 + 0.001 * (rows_sum - 15.0) / 9.0 : 0.5 + 0.001 * rows_sum / 10.0,
                  1e-12);
    }
    std::map<std::string, double> beyond;
    AddCreepLayerMeans(friction, fraction, 45.0 * d, d, &beyond);
    EXPECT_EQ(beyond.count("creep_friction_ratio"), 0u);
    EXPECT_EQ(beyond.count("creep_volume_fraction"), 0u);
  }
}

// The steady-creep layer on a width-averaged |γ̇^d|/2Ω = 20 exp(−z/(2.5 d̄)): it falls through 1
// at 2.5 ln 20 = 7.49 d̄, so from z_th = 5 d̄ the layer is 2.49 d̄ thick and |γ̇^d|/2Ω(z_th) =
// 20 e^−2 (from z_2 = 3 d̄, 4.49 d̄); from z_th = 9 d̄ it is already below 1 (thickness 0);
// rows without a value and non-positive ones are skipped; a profile above 1 to its end gives
// no thickness.
TEST(DrumObservablesTest, SteadyCreepLayerEndsWhereTheLocalDeformationFallsThroughOne) {
  const double d = 1.125e-3;
  std::vector<analysis::WidthAverage> deformation;
  for (int k = 0; k <= 30; ++k) {
    analysis::WidthAverage row;
    row.z = k * d;
    if (k == 6) row.mean = 0.0;  // a box with no shear read: left out, as ln needs > 0
    else if (k != 7) row.mean = 20.0 * std::exp(-k / 2.5);
    deformation.push_back(row);
  }
  std::map<std::string, double> scalars;
  AddSteadyCreepLayer(deformation, /*z_th=*/5.0 * d, /*z_2=*/3.0 * d, d,
                      /*drum_to_paper_speed=*/1.5, &scalars);
  EXPECT_NEAR(scalars.at("local_deformation_at_zth"), 20.0 * std::exp(-2.0), 1e-12);
  EXPECT_NEAR(scalars.at("steady_creep_thickness_diameters"), 2.5 * std::log(20.0) - 5.0, 1e-9);
  // On the thesis's clock (a drum 1.5 times faster): 1.5 × 20 exp(−z/2.5) falls through 1 at
  // 2.5 ln 30, 2.5 ln 1.5 = 1.01 d̄ deeper.
  EXPECT_NEAR(scalars.at("steady_creep_thickness_paper_clock_diameters"),
              2.5 * std::log(30.0) - 5.0, 1e-9);
  // From z_2 = 3 d̄, 2 d̄ above z_th: the same crossings, 2 d̄ further below the start.
  EXPECT_NEAR(scalars.at("local_deformation_at_z2"), 20.0 * std::exp(-1.2), 1e-12);
  EXPECT_NEAR(scalars.at("steady_creep_thickness_from_z2_diameters"), 2.5 * std::log(20.0) - 3.0,
              1e-9);
  EXPECT_NEAR(scalars.at("steady_creep_thickness_from_z2_paper_clock_diameters"),
              2.5 * std::log(30.0) - 3.0, 1e-9);
  std::map<std::string, double> below;
  AddSteadyCreepLayer(deformation, 9.0 * d, 9.0 * d, d, 1.5, &below);
  EXPECT_LT(below.at("local_deformation_at_zth"), 1.0);
  EXPECT_EQ(below.at("steady_creep_thickness_diameters"), 0.0);
  // 20 e^−3.6 × 1.5 = 0.82: below 1 on the thesis's clock too.
  EXPECT_EQ(below.at("steady_creep_thickness_paper_clock_diameters"), 0.0);
  EXPECT_EQ(below.at("steady_creep_thickness_from_z2_diameters"), 0.0);
  // At paper scale (ratio 1) the two readings are one.
  std::map<std::string, double> paper;
  AddSteadyCreepLayer(deformation, 5.0 * d, 3.0 * d, d, 1.0, &paper);
  EXPECT_EQ(paper.at("steady_creep_thickness_paper_clock_diameters"),
            paper.at("steady_creep_thickness_diameters"));
  for (analysis::WidthAverage& row : deformation) {
    if (row.mean.has_value()) row.mean = *row.mean + 10.0;
  }
  std::map<std::string, double> never;
  AddSteadyCreepLayer(deformation, 5.0 * d, 3.0 * d, d, 1.5, &never);
  EXPECT_EQ(never.count("steady_creep_thickness_diameters"), 0u);
  EXPECT_EQ(never.count("steady_creep_thickness_from_z2_diameters"), 0u);
  EXPECT_EQ(never.count("local_deformation_at_zth"), 1u);
}

}  // namespace
}  // namespace granular
