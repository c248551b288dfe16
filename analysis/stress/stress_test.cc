#include "analysis/stress/stress.h"

#include <cmath>

#include "Eigen/Geometry"
#include "granular/common/constants.h"
#include "gtest/gtest.h"

namespace granular::analysis {
namespace {

// Values are O(1e-3 .. 1e3) Pa built from a few exact products; relative round-off ~1e-15, so
// 1e-12 relative is a tolerance for arithmetic only.
constexpr double kRelativeRoundOff = 1e-12;

// Appends a repulsive contact between a particle at `first_W` and one at `second_W` carrying a
// normal force of magnitude `force` [N] on first (pointing away from second), with optional
// tangential force.
void AddContact(Snapshot& snapshot, const Eigen::Vector3d& first_W, const Eigen::Vector3d& second_W,
                double force, const Eigen::Vector3d& tangential = Eigen::Vector3d::Zero()) {
  ContactFrame& c = snapshot.contacts;
  const Eigen::Vector3d branch = second_W - first_W;
  const Eigen::Vector3d normal = -branch.normalized();  // from second towards first
  c.first_ids.push_back(static_cast<int64_t>(c.size()) * 2);
  c.second_ids.push_back(static_cast<int64_t>(c.size()) * 2 + 1);
  c.wall_indices.push_back(-1);
  c.points.push_back(0.5 * (first_W + second_W));
  c.normals.push_back(normal);
  c.normal_forces.push_back(force * normal);
  c.tangential_forces.push_back(tangential);
  c.branch_vectors.push_back(branch);
}

Region CubeRegion(double edge) {
  Region region;
  region.size_F = Eigen::Vector3d::Constant(edge);
  return region;
}

// One compressive contact along x: σ_xx = -F d / V < 0, so P = F d / (3 V) > 0.
TEST(StressTest, CompressiveContactGivesPositivePressure) {
  Snapshot snapshot;
  const double force = 2.0e-3, spacing = 1.0e-3, edge = 4.0e-3;  // [N], [m], [m]
  AddContact(snapshot, Eigen::Vector3d::Zero(), Eigen::Vector3d(spacing, 0, 0), force);
  const Eigen::Matrix3d sigma = HomogenisedStress(snapshot, CubeRegion(edge)).value();
  const double volume = edge * edge * edge;
  EXPECT_NEAR(sigma(0, 0), -force * spacing / volume, kRelativeRoundOff * force * spacing / volume);
  const StressInvariants inv = ComputeStressInvariants(sigma, 3).value();
  EXPECT_GT(inv.pressure, 0.0);
  EXPECT_NEAR(inv.pressure, force * spacing / (3.0 * volume), kRelativeRoundOff * inv.pressure);
}

// Six equal compressive contacts along ±x, ±y, ±z of a central particle: σ = -2 F l / V I,
// hydrostatic, so P = 2 F l / V exactly and τ = 0 (and μ = 0).
TEST(StressTest, HydrostaticContactSetHasZeroShear) {
  Snapshot snapshot;
  const double force = 5.0e-4, spacing = 1.125e-3, edge = 3.0e-3;
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {-1.0, 1.0}) {
      AddContact(snapshot, Eigen::Vector3d::Zero(),
                 rotation * (sign * spacing * Eigen::Vector3d::Unit(axis)), force);
    }
  }
  const Eigen::Matrix3d sigma = HomogenisedStress(snapshot, CubeRegion(edge)).value();
  const StressInvariants inv = ComputeStressInvariants(sigma, 3).value();
  const double expected_pressure = 2.0 * force * spacing / (edge * edge * edge);
  EXPECT_NEAR(inv.pressure, expected_pressure, kRelativeRoundOff * expected_pressure);
  EXPECT_NEAR(inv.shear_stress, 0.0, kRelativeRoundOff * expected_pressure);
  ASSERT_TRUE(inv.friction_ratio.has_value());
  EXPECT_NEAR(*inv.friction_ratio, 0.0, kRelativeRoundOff);
}

// 2D biaxial set: pairs along x carry F1, along y carry F2. Per pair-set σ_aa = -2 F_a l / A,
// so P = (F1 + F2) l / A, τ = |F1 - F2| l / A and μ = |F1 - F2| / (F1 + F2); a rotation of the
// set leaves all three unchanged.
TEST(StressTest, TwoDimensionalBiaxialInvariants) {
  const double f1 = 3.0e-3, f2 = 1.0e-3, spacing = 1.0e-3, edge = 5.0e-3;
  for (const double angle : {0.0, 0.4, 1.1}) {
    Snapshot snapshot;
    snapshot.dimension = 2;
    const Eigen::Matrix3d rotation =
        Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (const double sign : {-1.0, 1.0}) {
      AddContact(snapshot, Eigen::Vector3d::Zero(), rotation * Eigen::Vector3d(sign * spacing, 0, 0),
                 f1);
      AddContact(snapshot, Eigen::Vector3d::Zero(), rotation * Eigen::Vector3d(0, sign * spacing, 0),
                 f2);
    }
    const Eigen::Matrix3d sigma = HomogenisedStress(snapshot, CubeRegion(edge)).value();
    const StressInvariants inv = ComputeStressInvariants(sigma, 2).value();
    const double area = edge * edge;
    EXPECT_NEAR(inv.pressure, (f1 + f2) * spacing / area, kRelativeRoundOff * inv.pressure);
    EXPECT_NEAR(inv.shear_stress, (f1 - f2) * spacing / area, kRelativeRoundOff * inv.pressure);
    EXPECT_NEAR(*inv.friction_ratio, (f1 - f2) / (f1 + f2), kRelativeRoundOff);
    EXPECT_EQ(inv.deviator(2, 2), 0.0);
  }
}

// A tangential force makes the moment f ⊗ b asymmetric; eq. 2.7 keeps the symmetric part.
TEST(StressTest, TangentialForceEntersSymmetrically) {
  Snapshot snapshot;
  const double spacing = 1.0e-3, edge = 2.0e-3, tangential = 1.0e-3;
  AddContact(snapshot, Eigen::Vector3d::Zero(), Eigen::Vector3d(spacing, 0, 0), 0.0,
             Eigen::Vector3d(0, tangential, 0));
  const Eigen::Matrix3d sigma = HomogenisedStress(snapshot, CubeRegion(edge)).value();
  const double expected = 0.5 * tangential * spacing / (edge * edge * edge);
  EXPECT_NEAR(sigma(0, 1), expected, kRelativeRoundOff * expected);
  EXPECT_NEAR(sigma(1, 0), expected, kRelativeRoundOff * expected);
}

TEST(StressTest, EmptyRegionAndTensionAreReportedNotNaN) {
  Snapshot snapshot;
  AddContact(snapshot, Eigen::Vector3d::Zero(), Eigen::Vector3d(1e-3, 0, 0), 1e-3);
  Region far = CubeRegion(1e-3);
  far.center_F = Eigen::Vector3d(1.0, 0, 0);
  EXPECT_EQ(HomogenisedStress(snapshot, far).status().code(),
            absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(HomogenisedStress({}, {}, 1.0).status().code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(HomogenisedStress({Eigen::Vector3d::UnitX()}, {Eigen::Vector3d::UnitX()}, 0.0)
                .status()
                .code(),
            absl::StatusCode::kInvalidArgument);
  // An attractive (tensile) contact gives P < 0: μ is undefined, not a number.
  const Eigen::Matrix3d tension = Eigen::Vector3d(1.0, 0, 0).asDiagonal();
  const StressInvariants inv = ComputeStressInvariants(tension, 3).value();
  EXPECT_LT(inv.pressure, 0.0);
  EXPECT_FALSE(inv.friction_ratio.has_value());
  EXPECT_FALSE(ComputeStressInvariants(tension, 4).ok());
}

}  // namespace
}  // namespace granular::analysis
