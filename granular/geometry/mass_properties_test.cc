#include "granular/geometry/mass_properties.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include "Eigen/Geometry"
#include "granular/common/constants.h"
#include "granular/geometry/level_set.h"
#include "granular/geometry/shape_sources.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

LevelSet SampleSource(const ShapeSource& source, double spacing) {
  const GridSpec grid =
      AlignedGridCovering(source.dimension, source.bounds_min, source.bounds_max, spacing, 2);
  auto ls = LevelSet::Sample(source.dimension, grid.origin, spacing, grid.counts,
                             source.signed_distance);
  EXPECT_TRUE(ls.ok()) << ls.status();
  return *std::move(ls);
}

struct Errors {
  double volume, area;
};

Errors SphereErrors(double radius, double spacing) {
  const ShapeSource sphere = *Sphere(radius);
  const MassProperties mp = ComputeMassProperties(SampleSource(sphere, spacing));
  return {std::abs(mp.volume / (4.0 / 3.0 * kPi * std::pow(radius, 3)) - 1.0),
          std::abs(mp.surface_area / (4.0 * kPi * radius * radius) - 1.0)};
}

// Sphere of radius R on grids h = R/4, R/8, R/16. The smoothed Heaviside's leading error is a
// bias: with g(s) = 1 − H_ε(s) − [s < 0] (odd), the volume error is ∫ g(s) A(s) ds and A(s) =
// 4π(R + s)², so δV/V = 6 (1/6 − 1/π²) (ε/R)² = 0.882 (h/R)² at ε = 1.5 h; the area error
// ∫ δ_ε(s) (A(s) − A) ds gives δA/A = (1/3 − 2/π²)(ε/R)² = 0.294 (h/R)², minus grid-quadrature
// (aliasing) errors of the delta sum, which here partly cancel it. Measured relative errors:
//   volume: 5.51e-2, 1.38e-2, 3.44e-3  -> observed order 2.00, 2.00 (matches the bias exactly)
//   area:   4.73e-3, 5.96e-4, 5.26e-4  -> observed order 3.0, then 0.2 (aliasing floor ~5e-4)
// The test demands volume order > 1.8 and error < 1.0 (h/R)², area error < 0.3 (h/R)².
TEST(MassPropertiesTest, SphereVolumeAndAreaConvergeAtSecondOrder) {
  const double radius = 1e-3;
  std::vector<Errors> errors;
  for (int refinement : {4, 8, 16}) {
    const double spacing = radius / refinement;
    errors.push_back(SphereErrors(radius, spacing));
    std::printf("h = R/%d: volume error %.3e, area error %.3e\n", refinement,
                errors.back().volume, errors.back().area);
  }
  for (size_t i = 1; i < errors.size(); ++i) {
    const double volume_order = std::log2(errors[i - 1].volume / errors[i].volume);
    std::printf("observed volume order %.2f\n", volume_order);
    EXPECT_GT(volume_order, 1.8);
  }
  for (size_t i = 0; i < errors.size(); ++i) {
    const double h_over_r = 1.0 / (4 << i);
    EXPECT_LT(errors[i].volume, 1.0 * h_over_r * h_over_r);
    EXPECT_LT(errors[i].area, 0.3 * h_over_r * h_over_r);
  }
}

// The sphere's centroid is at its centre by symmetry and its inertia is (2/5) V R² per unit
// density on every axis. The same bias argument as for the volume, with (R + s)⁴, gives
// δI/I = 30 (1/6 − 1/π²) (ε/R)² / 5 · 5 = 2.94 (h/R)²: 4.6 % at h = R/8.
TEST(MassPropertiesTest, SphereInertiaIsIsotropic) {
  const double radius = 1e-3, spacing = radius / 8;
  const MassProperties mp = ComputeMassProperties(SampleSource(*Sphere(radius), spacing));
  const double expected = 0.4 * (4.0 / 3.0 * kPi * std::pow(radius, 3)) * radius * radius;
  const double bias = 2.94 / 64.0;
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(mp.principal_moments_per_density[axis] / expected, 1.0 + bias, 0.1 * bias);
  }
  EXPECT_LT(mp.centroid.norm(), 1e-12 * radius);
  // Cubic symmetry of the grid: the moments tie, so the level-set axes are kept.
  EXPECT_TRUE(mp.principal_axes.isIdentity(1e-12));
}

// Box (a, b, c) = (1.0, 0.6, 0.4) mm: V = 8abc, I_xx = V (b² + c²)/3 per unit density, etc.
// The faces are integrated without bias (the smoothed Heaviside is odd about φ = 0); the edges
// are not, because the offset surfaces grow as (π/2) s per unit edge length outside but shrink as
// 2 s inside, so δV = (1/6 − 1/π²)(π/2 + 2) ε² ΣL/2 = 0.117 ε² ΣL: second order, 2.2 % at
// h = c/4 and 0.55 % at h = c/8. The inertia carries the same edge bias weighted by r², larger.
// Checked: second order between h = c/4 and c/8 (error ratio > 3) and the c/8 errors below 1 %
// (volume) and 3 % (moments).
TEST(MassPropertiesTest, BoxVolumeAndInertiaMatchAnalytic) {
  const Eigen::Vector3d half(1.0e-3, 0.6e-3, 0.4e-3);
  const double volume = 8.0 * half.prod();
  const double a2 = half.x() * half.x(), b2 = half.y() * half.y(), c2 = half.z() * half.z();
  const Eigen::Vector3d expected(volume * (b2 + c2) / 3, volume * (a2 + c2) / 3,
                                 volume * (a2 + b2) / 3);
  double previous_volume_error = 0.0;
  Eigen::Vector3d previous_moment_error = Eigen::Vector3d::Zero();
  for (double spacing : {0.1e-3, 0.05e-3}) {
    const MassProperties mp = ComputeMassProperties(SampleSource(*Box(half), spacing));
    const double volume_error = std::abs(mp.volume / volume - 1.0);
    const Eigen::Vector3d moment_error =
        (mp.principal_moments_per_density.cwiseQuotient(expected) - Eigen::Vector3d::Ones())
            .cwiseAbs();
    std::printf("box h = %.2e: volume error %.3e, moment errors %.3e %.3e %.3e\n", spacing,
                volume_error, moment_error.x(), moment_error.y(), moment_error.z());
    // Ascending moments along the level-set axes (the long x axis has the smallest moment).
    EXPECT_TRUE(mp.principal_axes.isIdentity(1e-9));
    EXPECT_LT(std::abs(mp.inertia_per_density(0, 1)), 1e-12 * expected[0]);
    if (previous_volume_error > 0.0) {
      EXPECT_LT(volume_error, previous_volume_error / 3.0);
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_LT(moment_error[axis], previous_moment_error[axis] / 3.0) << axis;
      }
      EXPECT_LT(volume_error, 0.01);
      EXPECT_LT(moment_error.maxCoeff(), 0.03);
      // The area is only first order for a box: at the edges A(s) has different slopes inside
      // and outside, which the symmetric delta turns into an O(ε) bias, and central differences
      // across the interior kink of φ underestimate |∇φ|. Measured −3.0 % at h = c/8.
      const double area = 8.0 * (half.x() * half.y() + half.y() * half.z() + half.x() * half.z());
      EXPECT_NEAR(mp.surface_area / area, 1.0, 0.04);
    }
    previous_volume_error = volume_error;
    previous_moment_error = moment_error;
  }
}

// YADE's superellipsoid (0.70, 0.55, 0.45) mm, ε = 0.5, on its 0.05 mm grid, against the beta
// function volume. The curvature bias (as for the sphere, weighted by the mean curvature of the
// rounded edges, radius ~0.2 mm ≈ 4 cells) gives +0.57 % measured; tolerance 1 %.
TEST(MassPropertiesTest, SuperellipsoidVolumeMatchesBetaFunctionFormula) {
  const Eigen::Vector3d half(0.70e-3, 0.55e-3, 0.45e-3);
  const MassProperties mp =
      ComputeMassProperties(SampleSource(*Superellipsoid(half, 0.5, 0.5), 0.05e-3));
  const double expected = SuperellipsoidVolume(half, 0.5, 0.5);
  std::printf("superellipsoid volume %.6e vs %.6e (rel %.2e)\n", mp.volume, expected,
              mp.volume / expected - 1.0);
  EXPECT_NEAR(mp.volume / expected, 1.0, 0.01);
}

// 2D: disk area πR², perimeter 2πR and polar moment πR⁴/2 (unit thickness) at h = R/16. The
// same bias argument as in 3D with A(s) = 2π(R + s) gives δA/A = 2 (1/6 − 1/π²)(ε/R)² =
// 0.294 (h/R)² = 1.1e-3 and δJ/J = 12 (1/6 − 1/π²)(ε/R)² = 1.76 (h/R)² = 6.9e-3; the perimeter
// has no such bias in 2D (the symmetric delta integrates the linear 2π(R + s) exactly), only the
// grid-quadrature error. Tolerances: the predicted bias within 20 %, or 2e-3 for the perimeter.
TEST(MassPropertiesTest, DiskAreaPerimeterAndPolarMoment) {
  const double radius = 1e-3, spacing = radius / 16;
  const MassProperties mp = ComputeMassProperties(SampleSource(*Disk(radius), spacing));
  const double h2 = 1.0 / 256.0;
  EXPECT_NEAR(mp.volume / (kPi * radius * radius), 1.0 + 0.294 * h2, 0.2 * 0.294 * h2);
  EXPECT_NEAR(mp.surface_area / (2 * kPi * radius), 1.0, 2e-3);
  const double polar = kPi * std::pow(radius, 4) / 2;
  EXPECT_NEAR(mp.inertia_per_density(2, 2) / polar, 1.0 + 1.76 * h2, 0.2 * 1.76 * h2);
  EXPECT_NEAR(mp.principal_moments_per_density[2], mp.inertia_per_density(2, 2), 1e-12 * polar);
  // In-plane moments are half the polar one for a disk.
  EXPECT_NEAR(mp.principal_moments_per_density[0] / mp.inertia_per_density(2, 2), 0.5, 1e-9);
}

// A rotated inertia tensor: PrincipalFrame returns ascending moments and a proper rotation with
// R diag(m) Rᵀ = I.
TEST(MassPropertiesTest, PrincipalFrameDiagonalises) {
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Eigen::Matrix3d inertia = rotation * Eigen::Vector3d(3, 1, 2).asDiagonal() * rotation.transpose();
  Eigen::Vector3d moments;
  Eigen::Matrix3d axes;
  PrincipalFrame(inertia, 3, &moments, &axes);
  EXPECT_LT((moments - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
  EXPECT_NEAR(axes.determinant(), 1.0, 1e-12);
  EXPECT_LT((axes * moments.asDiagonal() * axes.transpose() - inertia).norm(), 1e-12);
  // Axially symmetric: the distinct axis is found, the degenerate pair stays near source axes.
  const Eigen::Matrix3d axial = Eigen::Vector3d(2, 2, 1).asDiagonal();
  PrincipalFrame(axial, 3, &moments, &axes);
  EXPECT_LT((moments - Eigen::Vector3d(1, 2, 2)).norm(), 1e-12);
  EXPECT_NEAR(std::abs(axes(2, 0)), 1.0, 1e-12);  // the z axis has the smallest moment
  EXPECT_NEAR(axes.determinant(), 1.0, 1e-12);
}

}  // namespace
}  // namespace granular
