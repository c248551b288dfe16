#include "granular/geometry/level_set.h"

#include <cmath>
#include <vector>

#include "granular/geometry/shape_sources.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

constexpr double kRadius = 1.0e-3;  // [m]

LevelSet SphereLevelSet(double spacing) {
  const GridSpec grid =
      AlignedGridCovering(3, Eigen::Vector3d::Constant(-kRadius), Eigen::Vector3d::Constant(kRadius),
                          spacing, 2);
  auto ls = LevelSet::Sample(3, grid.origin, spacing, grid.counts,
                             [](const Eigen::Vector3d& p) { return p.norm() - kRadius; });
  EXPECT_TRUE(ls.ok()) << ls.status();
  return *std::move(ls);
}

TEST(LevelSetTest, CreateRejectsBadInput) {
  const Eigen::Vector3i counts(3, 3, 3);
  std::vector<double> ones(27, 1.0);
  EXPECT_TRUE(LevelSet::Create(3, Eigen::Vector3d::Zero(), 1.0, counts, ones).ok());
  EXPECT_FALSE(LevelSet::Create(4, Eigen::Vector3d::Zero(), 1.0, counts, ones).ok());
  EXPECT_FALSE(LevelSet::Create(3, Eigen::Vector3d::Zero(), -1.0, counts, ones).ok());
  EXPECT_FALSE(LevelSet::Create(3, Eigen::Vector3d::Zero(), 1.0, counts, std::vector<double>(26, 1.0)).ok());
  std::vector<double> touching = ones;
  touching[0] = -0.5;  // a boundary node inside the solid
  const auto status = LevelSet::Create(3, Eigen::Vector3d::Zero(), 1.0, counts, touching).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_FALSE(LevelSet::Create(2, Eigen::Vector3d::Zero(), 1.0, counts, ones).ok());  // z != 1
}

// Trilinear (bilinear) interpolation reproduces any function linear in each coordinate exactly,
// so values and gradients match to rounding.
TEST(LevelSetTest, InterpolationIsExactForLinearFunctions) {
  const Eigen::Vector3d slope(0.3, -0.7, 0.2);
  auto linear = [&](const Eigen::Vector3d& p) { return 3.0 + slope.dot(p); };
  const Eigen::Vector3i counts(4, 5, 6);
  auto ls = LevelSet::Sample(3, Eigen::Vector3d(-1, -1, -1), 0.5, counts, linear);
  ASSERT_TRUE(ls.ok()) << ls.status();
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(-0.9, 0.99, 1.4),
                                   Eigen::Vector3d(0.5, 0.5, 0.5)}) {
    Eigen::Vector3d gradient;
    EXPECT_NEAR(ls->ValueAndGradient(p, &gradient), linear(p), 1e-14);
    EXPECT_LT((gradient - slope).norm(), 1e-14);
  }
  auto planar = LevelSet::Sample(2, Eigen::Vector3d(-1, -1, 0), 0.5, Eigen::Vector3i(4, 5, 1),
                                 [&](const Eigen::Vector3d& p) { return 3.0 + slope.head<2>().dot(p.head<2>()); });
  ASSERT_TRUE(planar.ok()) << planar.status();
  Eigen::Vector3d gradient;
  // z is ignored in 2D.
  EXPECT_NEAR(planar->ValueAndGradient(Eigen::Vector3d(0.2, 0.3, 7.0), &gradient),
              3.0 + 0.3 * 0.2 - 0.7 * 0.3, 1e-14);
  EXPECT_LT((gradient - Eigen::Vector3d(0.3, -0.7, 0.0)).norm(), 1e-14);
}

// For φ = |x| − R the interpolation error is bounded by (h²/8) Σ_axes |∂²φ/∂x_i²| <= 3h²/(8R)
// (second derivatives of |x| are at most 1/R); the gradient of the interpolant has an O(h/R)
// error in direction and length. Both shrink as h is refined.
TEST(LevelSetTest, SphereValueAndGradientErrorsShrinkWithSpacing) {
  double previous_value_error = 0.0;
  for (double spacing : {kRadius / 4.0, kRadius / 8.0, kRadius / 16.0}) {
    const LevelSet ls = SphereLevelSet(spacing);
    double value_error = 0.0, normal_error = 0.0, length_error = 0.0;
    // Points near the surface, where contact needs them.
    for (int i = 0; i < 200; ++i) {
      const double z = 1.0 - (2.0 * i + 1.0) / 200.0;
      const double azimuth = i * 2.399963229728653;
      const Eigen::Vector3d u(std::sqrt(1 - z * z) * std::cos(azimuth),
                              std::sqrt(1 - z * z) * std::sin(azimuth), z);
      for (double r : {0.9 * kRadius, kRadius, 1.1 * kRadius}) {
        Eigen::Vector3d gradient;
        const double phi = ls.ValueAndGradient(r * u, &gradient);
        value_error = std::max(value_error, std::abs(phi - (r - kRadius)));
        normal_error = std::max(normal_error, (gradient.normalized() - u).norm());
        length_error = std::max(length_error, std::abs(gradient.norm() - 1.0));
      }
    }
    EXPECT_LT(value_error, 3.0 * spacing * spacing / (8.0 * kRadius)) << spacing;
    // First-order gradient error: at most one cell's change of the normal, h/R.
    EXPECT_LT(normal_error, spacing / kRadius) << spacing;
    EXPECT_LT(length_error, spacing / kRadius) << spacing;
    if (previous_value_error > 0.0) {
      // Second order: halving h divides the error by ~4; demand at least 3.
      EXPECT_LT(value_error, previous_value_error / 3.0) << spacing;
    }
    previous_value_error = value_error;
  }
}

TEST(LevelSetTest, OutsideTheGridIsAPositiveUpperBound) {
  const LevelSet ls = SphereLevelSet(kRadius / 4.0);
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(5e-3, 0, 0), Eigen::Vector3d(-3e-3, 4e-3, 1e-3)}) {
    EXPECT_FALSE(ls.InGrid(p));
    Eigen::Vector3d gradient;
    const double phi = ls.ValueAndGradient(p, &gradient);
    EXPECT_GT(phi, 0.0);
    EXPECT_GE(phi, p.norm() - kRadius - 1e-12);  // triangle inequality
    EXPECT_GT(gradient.dot(p), 0.0);             // points away from the shape
  }
}

// The YADE anchor grid: half-extents 0.70/0.55/0.45 mm at 0.05 mm with one padding cell gives
// 31 × 25 × 21 nodes despite 0.70e-3 / 0.05e-3 not being exactly 14 in floating point.
TEST(LevelSetTest, AlignedGridMatchesYadeCounts) {
  const Eigen::Vector3d half(0.70e-3, 0.55e-3, 0.45e-3);
  const GridSpec grid = AlignedGridCovering(3, -half, half, 0.05e-3, 1);
  EXPECT_EQ(grid.counts, Eigen::Vector3i(31, 25, 21));
  EXPECT_NEAR(grid.origin.x(), -0.75e-3, 1e-18);
  const GridSpec planar = AlignedGridCovering(2, -half, half, 0.05e-3, 1);
  EXPECT_EQ(planar.counts, Eigen::Vector3i(31, 25, 1));
}

}  // namespace
}  // namespace granular
