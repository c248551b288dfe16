#include "analysis/repose/dynamic_angle.h"

#include <cmath>

#include "granular/common/constants.h"
#include "gtest/gtest.h"

namespace granular::analysis {
namespace {

constexpr double kRadius = 0.5625e-3;  // d̄/2 [m]

// A granular bed with a flat surface through the image centre tilted by `angle` in the x-z
// image plane: a dense row of disks (spacing r/4) whose upper envelope is exactly the line
// z = x tan(angle) (scallops of depth (r/4)²/(8r) = r/128 ≈ 0.03 px), over a triangular lattice
// filling the bed below it. Particles lie at y in {0, 5 mm}; the latter are hidden by max_depth.
struct Bed {
  std::vector<Eigen::Vector3d> positions;
  std::vector<double> radii;
};

Bed MakeTiltedBed(double angle) {
  Bed bed;
  const double slope = std::tan(angle);
  const double normal_offset = kRadius * std::sqrt(1.0 + slope * slope);  // vertical offset
  const double half_span = 30e-3;  // beyond the 20 mm half-width of the image
  const Eigen::Vector3d along(std::cos(angle), 0.0, std::sin(angle));
  for (double t = -half_span / std::cos(angle); t <= half_span / std::cos(angle); t += 0.25 * kRadius) {
    bed.positions.push_back(t * along - Eigen::Vector3d(0, 0, normal_offset));
    bed.radii.push_back(kRadius);
  }
  const double spacing = 2.0 * kRadius;
  for (int row = 0; row < 80; ++row) {
    const double z = 25e-3 - row * spacing * std::sqrt(3.0) / 2.0;
    for (int col = -40; col <= 40; ++col) {
      const double x = (col + 0.5 * (row % 2)) * spacing;
      // Keep the disk wholly below the surface line (its distance to the line >= r).
      if ((slope * x - z) / std::sqrt(1.0 + slope * slope) < kRadius) continue;
      bed.positions.emplace_back(x, 0.0, z);
      bed.radii.push_back(kRadius);
    }
  }
  // Out-of-view particles well above the surface, 5 mm behind the image plane.
  for (int k = 0; k < 10; ++k) {
    bed.positions.emplace_back(-15e-3 + 3e-3 * k, 5e-3, 15e-3);
    bed.radii.push_back(kRadius);
  }
  return bed;
}

ImageSpec DrumCamera() {
  ImageSpec spec;  // 288 × 288 px at 0.1389 mm/px, looking along y
  spec.column_axis_W = Eigen::Vector3d::UnitX();
  spec.up_axis_W = Eigen::Vector3d::UnitZ();
  spec.max_depth = 2.0 * kRadius;
  return spec;
}

// The surface is a straight line to 0.03 px; the top-pixel staircase adds ±½ px of
// quantisation over ~288 columns, which moves the slope by ~1e-3 rad at most. 0.2° is the
// brief's requirement and well above that.
constexpr double kAngleToleranceDeg = 0.2;

TEST(DynamicAngleTest, RenderedTiltedFlatSurfaceReturnsItsAngle) {
  for (const double angle_deg : {30.0, 40.0, -20.0, 0.0}) {
    const Bed bed = MakeTiltedBed(angle_deg * kDegreesToRadians);
    const BinaryImage image = RenderParticleImage(bed.positions, bed.radii, DrumCamera()).value();
    ASSERT_EQ(image.width, 288);
    const SurfaceAngle surface = FitSurfaceAngle(image).value();
    EXPECT_NEAR(surface.angle / kDegreesToRadians, angle_deg, kAngleToleranceDeg);
    EXPECT_GT(surface.columns_used, 250);
  }
}

TEST(DynamicAngleTest, HiddenParticlesAreNotDrawnAndBinariseThresholds) {
  const Bed bed = MakeTiltedBed(0.0);
  ImageSpec see_all = DrumCamera();
  see_all.max_depth.reset();
  const SurfaceAngle surface =
      FitSurfaceAngle(RenderParticleImage(bed.positions, bed.radii, see_all).value()).value();
  // Ten blobs far above the surface now count as "surface": the fit is no longer flat-exact.
  EXPECT_GT(std::abs(surface.angle / kDegreesToRadians), kAngleToleranceDeg / 100.0);
  const BinaryImage binary = Binarise({0.1, 0.6, 0.5, 0.4}, 2, 2, 0.5).value();
  EXPECT_EQ(binary.pixels, (std::vector<uint8_t>{0, 1, 1, 0}));
  EXPECT_FALSE(Binarise({0.1}, 2, 2, 0.5).ok());
  EXPECT_FALSE(FitSurfaceAngle(Binarise({0, 0, 0, 0}, 2, 2, 0.5).value()).ok());
}

}  // namespace
}  // namespace granular::analysis
