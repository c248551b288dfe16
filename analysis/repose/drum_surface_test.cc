#include "analysis/repose/drum_surface.h"

#include <algorithm>
#include <cmath>

#include "gtest/gtest.h"
#include "granular/common/constants.h"

namespace granular::analysis {
namespace {

constexpr double kDiameter = 1e-3;  // [m]

// A drum (axis x) filled on a cubic lattice of spacing d below a plane through the axis that
// rises at `angle` towards +y, plus `flyers` grains well above the surface.
Snapshot TiltedBed(double angle, double radius, double width, int flyers) {
  Snapshot snapshot;
  ParticleFrame& p = snapshot.particles;
  auto add = [&](const Eigen::Vector3d& x) {
    p.ids.push_back(static_cast<int64_t>(p.ids.size()));
    p.positions.push_back(x);
    p.radii.push_back(0.5 * kDiameter);
    p.is_fixed.push_back(0);
  };
  const int n = static_cast<int>(radius / kDiameter);
  for (int i = 0; i < static_cast<int>(width / kDiameter); ++i)
    for (int j = -n; j <= n; ++j)
      for (int k = -n; k <= n; ++k) {
        // Sites at column centres (y = (j + ½) d), so none sits on a column edge.
        const Eigen::Vector3d x((i + 0.5) * kDiameter, (j + 0.5) * kDiameter, k * kDiameter);
        if (std::hypot(x.y(), x.z()) > radius) continue;
        if (x.z() > std::tan(angle) * x.y()) continue;
        add(x);
      }
  for (int f = 0; f < flyers; ++f) add(Eigen::Vector3d(0.5 * kDiameter, (f - 2) * kDiameter, 0.02));
  return snapshot;
}

DrumSurfaceOptions Options(double width) {
  DrumSurfaceOptions options;
  options.mean_diameter = kDiameter;
  options.column_width = kDiameter;
  options.half_span = 10 * kDiameter;
  options.drum_width = width;
  return options;
}

TEST(DrumSurfaceTest, RecoversTiltOfLatticeBed) {
  const double angle = 30.0 * kDegreesToRadians;
  const double width = 4 * kDiameter;
  absl::StatusOr<DrumSurface> surface =
      DrumSurfaceLine(TiltedBed(angle, 0.03, width, /*flyers=*/0), Options(width));
  ASSERT_TRUE(surface.ok()) << surface.status();
  // The lattice surface is a staircase of step d under a line of slope tan 30°: the fitted
  // slope over 20 columns is within a few tenths of a degree of the plane's.
  EXPECT_NEAR(surface->angle, angle, 1.0 * kDegreesToRadians);
  // k = 2 (half of 4 grains per column): the surface sits about one lattice row below the top.
  EXPECT_NEAR(surface->height_at_axis, -kDiameter, 1.0 * kDiameter);
  EXPECT_EQ(surface->columns_used, 20);
  EXPECT_TRUE(surface->horizontal_W.isApprox(Eigen::Vector3d::UnitY()));
}

// An S-shaped surface: slope tan 30° for |y| <= 10 d, tan 12° beyond (continuous), as a bed on
// the same lattice. The columns follow it, and a line fitted to each segment finds its slope.
TEST(DrumSurfaceTest, SegmentFitsReadAnSShapedSurface) {
  const double width = 4 * kDiameter, radius = 0.04;
  const double centre = std::tan(30.0 * kDegreesToRadians), ends = std::tan(12.0 * kDegreesToRadians);
  const double knee = 10 * kDiameter;
  auto surface_height = [&](double y) {
    const double inner = std::clamp(y, -knee, knee);
    return centre * inner + ends * (y - inner);
  };
  Snapshot snapshot;
  ParticleFrame& p = snapshot.particles;
  const int n = static_cast<int>(radius / kDiameter);
  for (int i = 0; i < 4; ++i)
    for (int j = -n; j <= n; ++j)
      for (int k = -n; k <= n; ++k) {
        const Eigen::Vector3d x((i + 0.5) * kDiameter, (j + 0.5) * kDiameter, k * kDiameter);
        if (std::hypot(x.y(), x.z()) > radius || x.z() > surface_height(x.y())) continue;
        p.ids.push_back(static_cast<int64_t>(p.ids.size()));
        p.positions.push_back(x);
        p.radii.push_back(0.5 * kDiameter);
        p.is_fixed.push_back(0);
      }
  DrumSurfaceOptions options = Options(width);
  options.half_span = 30 * kDiameter;
  absl::StatusOr<DrumSurfaceColumns> columns = SurfaceColumns(snapshot, options);
  ASSERT_TRUE(columns.ok()) << columns.status();
  EXPECT_EQ(columns->column_count, 60);
  EXPECT_EQ(columns->rank, 2);
  ASSERT_EQ(columns->horizontal_position.size(), 60u);
  // Each segment: a staircase of step d under its line, as in RecoversTiltOfLatticeBed.
  const absl::StatusOr<DrumSurface> middle = FitSurfaceLine(*columns, -knee, knee);
  const absl::StatusOr<DrumSurface> upper = FitSurfaceLine(*columns, knee + kDiameter, 30 * kDiameter);
  const absl::StatusOr<DrumSurface> lower =
      FitSurfaceLine(*columns, -30 * kDiameter, -knee - kDiameter);
  ASSERT_TRUE(middle.ok() && upper.ok() && lower.ok());
  EXPECT_NEAR(middle->angle, 30.0 * kDegreesToRadians, 1.0 * kDegreesToRadians);
  EXPECT_NEAR(upper->angle, 12.0 * kDegreesToRadians, 1.0 * kDegreesToRadians);
  EXPECT_NEAR(lower->angle, 12.0 * kDegreesToRadians, 1.0 * kDegreesToRadians);
  // The whole-span line of DrumSurfaceLine averages the segments.
  const absl::StatusOr<DrumSurface> whole = DrumSurfaceLine(snapshot, options);
  ASSERT_TRUE(whole.ok());
  EXPECT_LT(whole->angle, 25.0 * kDegreesToRadians);
  EXPECT_FALSE(FitSurfaceLine(*columns, 0.0, 1.5 * kDiameter).ok());  // two columns only
}

TEST(DrumSurfaceTest, IgnoresIsolatedSaltatingGrains) {
  const double angle = 25.0 * kDegreesToRadians;
  const double width = 4 * kDiameter;
  // One flyer per column is below the rank k = 2, so it never sets a column's height.
  absl::StatusOr<DrumSurface> clean =
      DrumSurfaceLine(TiltedBed(angle, 0.03, width, 0), Options(width));
  absl::StatusOr<DrumSurface> noisy =
      DrumSurfaceLine(TiltedBed(angle, 0.03, width, 5), Options(width));
  ASSERT_TRUE(clean.ok() && noisy.ok());
  EXPECT_DOUBLE_EQ(clean->angle, noisy->angle);
}

TEST(DrumSurfaceTest, CentreFrameRunsDownTheSurfaceIntoTheBed) {
  DrumSurface surface;  // horizontal +y, up +z
  const double angle = 30.0 * kDegreesToRadians;
  const Eigen::Vector3d omega(0.5, 0.0, 0.0);  // [rad/s] about +x
  absl::StatusOr<Frame> frame = DrumCentreFrame(surface, angle, Eigen::Vector3d::Zero(), omega);
  ASSERT_TRUE(frame.ok()) << frame.status();
  const Eigen::Vector3d y = frame->rotation_WF.col(1), z = frame->rotation_WF.col(2);
  // Downstream: towards −y and down the 30° slope; z into the bed (downwards).
  EXPECT_TRUE(y.isApprox(Eigen::Vector3d(0.0, -std::cos(angle), -std::sin(angle))));
  EXPECT_TRUE(z.isApprox(Eigen::Vector3d(0.0, std::sin(angle), -std::cos(angle))));
  EXPECT_TRUE(frame->rotation_WF.col(0).isApprox(Eigen::Vector3d::UnitX()));
  // A bead turning rigidly with the drum has no velocity in the frame.
  const Eigen::Vector3d x_W(0.0, 0.01, -0.02);
  EXPECT_LT(frame->VelocityInFrame(x_W, omega.cross(x_W)).norm(), 1e-15);
}

TEST(DrumSurfaceTest, RejectsBadOptionsAndEmptyBeds) {
  DrumSurfaceOptions options = Options(4 * kDiameter);
  options.mean_diameter = 0.0;
  EXPECT_EQ(DrumSurfaceLine(Snapshot(), options).status().code(),
            absl::StatusCode::kInvalidArgument);
  options = Options(4 * kDiameter);
  options.up_W = Eigen::Vector3d::UnitX();  // parallel to the axis
  EXPECT_EQ(DrumSurfaceLine(Snapshot(), options).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(DrumSurfaceLine(Snapshot(), Options(4 * kDiameter)).status().code(),
            absl::StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace granular::analysis
