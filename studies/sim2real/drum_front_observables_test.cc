#include "studies/sim2real/drum_front_observables.h"

#include <cmath>

#include "google/protobuf/text_format.h"
#include "granular/common/constants.h"
#include "gtest/gtest.h"

namespace granular::sim2real {
namespace {

constexpr double kD = 1.125e-3;           // d̄ [m]
constexpr double kRadius = 0.018;         // drum radius [m]
constexpr double kFront = 3.5 * kD;       // front glass at x = W0
constexpr double kOmegaDegPerS = 90.0;
constexpr double kAngleDeg = 30.0;        // the surface rises towards +y, the lifted side
constexpr double kSurfaceSpeed = 0.08;    // u at the surface [m/s]
constexpr double kLayerDepth = 8.0 * kD;  // u falls linearly to 0 here

proto::Study Drum() {
  proto::Study study;
  const bool ok = google::protobuf::TextFormat::ParseFromString(R"pb(
    gravity_m_per_s2 { z: -9.81 }
    walls { name: "mantle" cylinder { axis { x: 1 } radius_m: 0.018 }
            rotation { axis { x: 1 } angular_speed_deg_per_s: 90 } }
    walls { name: "front" plane { point_m { x: 0.0039375 } normal { x: -1 } } }
    analysis_parameters { key: "sample_start_time_s" value: 1.0 }
    analysis_parameters { key: "analysis_origin_x_m" value: 0.00196875 }
    analysis_parameters { key: "surface_half_span_diameters" value: 8 }
  )pb", &study);
  EXPECT_TRUE(ok);
  return study;
}

// Known relative flow (what the camera should recover): u(depth) = U (1 − depth/L) down the
// slope, depth measured perpendicular to a plane surface through the axis at kAngleDeg; the lab
// velocity adds the drum's rigid rotation ω x̂ × r, which the frame turning with the drum removes.
double RelativeSpeed(double depth) {
  return depth < 0.0 ? 0.0 : kSurfaceSpeed * std::max(0.0, 1.0 - depth / kLayerDepth);
}

RunRecord FlowingBed() {
  const double theta = kAngleDeg * kDegreesToRadians;
  const double omega = kOmegaDegPerS * kDegreesToRadians;
  const Eigen::Vector3d down_slope(0.0, -std::cos(theta), -std::sin(theta));
  Snapshot frame;
  ParticleFrame& p = frame.particles;
  const double h = 0.5 * kD;  // dense grid: the rendered bed has no holes
  for (double x : {kFront - 0.6 * kD, kFront - 1.2 * kD})
    for (double y = -kRadius; y <= kRadius; y += h)
      for (double z = -kRadius; z <= kRadius; z += h) {
        if (std::hypot(y, z) > kRadius - kD) continue;
        const double depth = std::sin(theta) * y - std::cos(theta) * z;
        if (depth < 0.0) continue;  // centres below the surface plane
        const Eigen::Vector3d r(x, y, z);
        p.ids.push_back(p.ids.size());
        p.positions.push_back(r);
        p.velocities.push_back(omega * Eigen::Vector3d::UnitX().cross(r) +
                               RelativeSpeed(depth) * down_slope);
        p.radii.push_back(0.5 * kD);
        p.is_fixed.push_back(0);
      }
  RunRecord record;
  record.info.mean_diameter = kD;
  record.info.time_step = 1e-5;
  for (double t : {1.0, 1.02, 1.04}) {
    frame.time = t;
    EXPECT_TRUE(record.frames.Append(frame).ok());
  }
  return record;
}

TEST(DrumFront, RecoversSurfaceAngleAndVelocityProfile) {
  auto drum = AnalyseDrumFront(Drum(), FlowingBed());
  ASSERT_TRUE(drum.ok()) << drum.status();
  // Image pixels are 0.139 mm: over a 18 mm image the line fit is good to a few tenths of a
  // degree.
  EXPECT_NEAR(drum->scalars.at("theta_d_deg"), kAngleDeg, 0.5);
  // A band 2 d̄ deep pools a linear profile symmetrically about its centre: its mean is u at
  // the centre, to the grid's discreteness.
  for (double z_over_d : {2.0, 4.0, 6.0}) {
    auto v = FrontVelocityAt(drum->bands, z_over_d * kD);
    ASSERT_TRUE(v.ok()) << v.status();
    EXPECT_NEAR(*v, RelativeSpeed(z_over_d * kD), 0.03 * kSurfaceSpeed) << z_over_d;
  }
  // Between centres: linear in the bands.
  auto v3 = FrontVelocityAt(drum->bands, 3.0 * kD), v2 = FrontVelocityAt(drum->bands, 2.0 * kD),
       v4 = FrontVelocityAt(drum->bands, 4.0 * kD), v25 = FrontVelocityAt(drum->bands, 2.5 * kD);
  ASSERT_TRUE(v3.ok() && v2.ok() && v4.ok() && v25.ok());
  EXPECT_NEAR(*v25, 0.5 * (*v2 + *v3), 1e-12);
  // Below the layer the bed turns rigidly with the drum: no relative velocity.
  auto v12 = FrontVelocityAt(drum->bands, 12.0 * kD);
  ASSERT_TRUE(v12.ok()) << v12.status();
  EXPECT_NEAR(*v12, 0.0, 1e-3 * kSurfaceSpeed);
}

TEST(DrumFront, EmptyOrOutsideBandsAreErrors) {
  std::vector<FrontVelocityBand> bands = {{0.0, std::nullopt}, {kD, 0.05}, {2 * kD, 0.03}};
  EXPECT_FALSE(FrontVelocityAt(bands, 0.5 * kD).ok());  // next to the empty band
  EXPECT_FALSE(FrontVelocityAt(bands, 0.0).ok());
  EXPECT_FALSE(FrontVelocityAt(bands, 3.0 * kD).ok());  // beyond the last band
  auto v = FrontVelocityAt(bands, 1.5 * kD);
  ASSERT_TRUE(v.ok());
  EXPECT_NEAR(*v, 0.04, 1e-12);
  auto on_centre = FrontVelocityAt(bands, kD);
  ASSERT_TRUE(on_centre.ok());
  EXPECT_DOUBLE_EQ(*on_centre, 0.05);
}

TEST(DrumFront, ParsesTheCalibrationTable) {
  auto bands = ParseFrontVelocityCsv("z_over_d,v_yw_m_per_s,sd,samples\n0,0.07,0.01,12\n1,,,0\n", kD);
  ASSERT_TRUE(bands.ok()) << bands.status();
  ASSERT_EQ(bands->size(), 2u);
  EXPECT_DOUBLE_EQ((*bands)[0].v_yw.value(), 0.07);
  EXPECT_FALSE((*bands)[1].v_yw.has_value());
  EXPECT_DOUBLE_EQ((*bands)[1].z, kD);
  EXPECT_FALSE(ParseFrontVelocityCsv("time_s,theta\n", kD).ok());
}

}  // namespace
}  // namespace granular::sim2real
