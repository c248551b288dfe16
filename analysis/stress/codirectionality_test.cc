#include "analysis/stress/codirectionality.h"

#include <cmath>
#include <utility>

#include "Eigen/Geometry"
#include "granular/common/constants.h"
#include "gtest/gtest.h"

namespace granular::analysis {
namespace {

// Eigen-solver round-off on O(1) entries; angles near 0 lose half the digits through acos.
constexpr double kAngleTolerance = 1e-7;

// Simple shear v_y = γ̇ z in the y-z plane: γ̇^d = γ̇/2 (e_y e_z + e_z e_y).
Eigen::Matrix3d SimpleShearRateDeviator(double shear_rate) {
  Eigen::Matrix3d rate = Eigen::Matrix3d::Zero();
  rate(1, 2) = rate(2, 1) = 0.5 * shear_rate;
  return rate;
}

TEST(CodirectionalityTest, ViscousStressIsCodirectional) {
  const Eigen::Matrix3d rate = SimpleShearRateDeviator(20.0);
  const double viscosity = 0.3;  // [Pa s]
  const std::optional<double> alpha = CodirectionalityMisalignment(2.0 * viscosity * rate, rate);
  ASSERT_TRUE(alpha.has_value());
  EXPECT_NEAR(*alpha, 0.0, kAngleTolerance);
  // The major axis of simple shear lies 45° between the flow (y) and the gradient (z).
  const std::optional<Eigen::Vector3d> axis = MajorAxisOfDeviator(rate);
  ASSERT_TRUE(axis.has_value());
  EXPECT_NEAR(std::abs(axis->dot(Eigen::Vector3d(0, 1, 1).normalized())), 1.0, 1e-12);
}

// A pressure and a normal-stress difference along the vorticity (x) axis change neither axis;
// turning s about x by 20° in the shear plane turns its major axis by 20°.
TEST(CodirectionalityTest, StressTurnedInTheShearPlaneGivesTheTurn) {
  const Eigen::Matrix3d rate = SimpleShearRateDeviator(-5.0);
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(20.0 * kDegreesToRadians, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Eigen::Matrix3d stress = rotation * (2.0 * rate) * rotation.transpose();
  stress += Eigen::Vector3d(0.4, 0.0, 0.0).asDiagonal();  // N_2-like x-x part, smaller than |s|
  stress -= 150.0 * Eigen::Matrix3d::Identity();          // −P I: removed as a trace
  const std::optional<double> alpha = CodirectionalityMisalignment(stress, rate);
  ASSERT_TRUE(alpha.has_value());
  EXPECT_NEAR(*alpha, 20.0 * kDegreesToRadians, kAngleTolerance);
  // Axes, not vectors: a turn by 200° is the same axis as one by 20°, and 70° stays 70°. A sign
  // slip (compression-positive s against tension-positive γ̇^d) would read 90° − turn.
  for (const auto& [turn_deg, expected_deg] : {std::pair{200.0, 20.0}, std::pair{70.0, 70.0}}) {
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(turn_deg * kDegreesToRadians, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const std::optional<double> turned =
        CodirectionalityMisalignment(turn * rate * turn.transpose(), rate);
    ASSERT_TRUE(turned.has_value());
    EXPECT_NEAR(*turned, expected_deg * kDegreesToRadians, kAngleTolerance) << turn_deg;
  }
}

TEST(CodirectionalityTest, DegenerateOrZeroDeviatorHasNoMajorAxis) {
  const Eigen::Matrix3d rate = SimpleShearRateDeviator(1.0);
  // Two equal largest eigenvalues (axisymmetric compression along y): no major axis.
  const Eigen::Matrix3d flat = Eigen::Vector3d(1.0, -2.0, 1.0).asDiagonal();
  EXPECT_FALSE(MajorAxisOfDeviator(flat).has_value());
  EXPECT_FALSE(CodirectionalityMisalignment(flat, rate).has_value());
  EXPECT_FALSE(CodirectionalityMisalignment(Eigen::Matrix3d::Zero(), rate).has_value());
  // Pure pressure has a zero deviator once its trace is removed.
  EXPECT_FALSE(CodirectionalityMisalignment(-100.0 * Eigen::Matrix3d::Identity(), rate).has_value());
  // The axisymmetric extension along y has one.
  const std::optional<Eigen::Vector3d> axis =
      MajorAxisOfDeviator(Eigen::Vector3d(-1.0, 2.0, -1.0).asDiagonal());
  ASSERT_TRUE(axis.has_value());
  EXPECT_NEAR(std::abs(axis->y()), 1.0, 1e-12);
}

}  // namespace
}  // namespace granular::analysis
