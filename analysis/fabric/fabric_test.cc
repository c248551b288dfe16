#include "analysis/fabric/fabric.h"

#include <cmath>
#include <vector>

#include "Eigen/Geometry"
#include "granular/common/constants.h"
#include "gtest/gtest.h"

namespace granular::analysis {
namespace {

// Averages of a few dozen exact unit vectors: round-off ~1e-15.
constexpr double kRoundOff = 1e-12;

Eigen::Vector3d InPlaneAxis(double angle) {  // in the x-z plane, from x towards z
  return Eigen::Vector3d(std::cos(angle), 0.0, std::sin(angle));
}

// The 6 octahedral and 12 icosahedral directions both have ⟨n⊗n⟩ = I/3 exactly (any set with
// the symmetry of a regular polyhedron does), in any orientation.
TEST(FabricTest, IsotropicSetsGiveIdentityOverThreeAndNoDirection) {
  const double golden = 0.5 * (1.0 + std::sqrt(5.0));
  std::vector<Eigen::Vector3d> icosahedron;
  for (const double a : {-1.0, 1.0}) {
    for (const double b : {-golden, golden}) {
      icosahedron.emplace_back(0.0, a, b);
      icosahedron.emplace_back(a, b, 0.0);
      icosahedron.emplace_back(b, 0.0, a);
    }
  }
  std::vector<Eigen::Vector3d> octahedron;
  for (int axis = 0; axis < 3; ++axis) {
    octahedron.push_back(Eigen::Vector3d::Unit(axis));
    octahedron.push_back(-Eigen::Vector3d::Unit(axis));
  }
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  for (std::vector<Eigen::Vector3d> normals : {octahedron, icosahedron}) {
    for (Eigen::Vector3d& n : normals) n = rotation * n;
    const std::vector<double> forces(normals.size(), 1e-3);
    const FabricTensors fabric = ComputeFabric(normals, forces).value();
    EXPECT_LT((fabric.chi_c - Eigen::Matrix3d::Identity() / 3.0).norm(), kRoundOff);
    EXPECT_LT((fabric.chi_f - Eigen::Matrix3d::Identity() / 3.0).norm(), kRoundOff);
    EXPECT_FALSE(ComputePrincipalAxes(fabric.chi_c).major_direction.has_value());
    EXPECT_FALSE(MajorAngleInPlane(fabric.chi_c, Eigen::Vector3d::UnitX(),
                                   Eigen::Vector3d::UnitZ())
                     .has_value());
    EXPECT_NEAR(DeviatoricAnisotropy(fabric.chi_c, 3).value(), 0.0, kRoundOff);
  }
}

// Normals ±e1 (3 copies), ±e2 (2), ±e3 (1) give χ^c = diag(1/2, 1/3, 1/6) in the basis
// (e1, e2, e3); rotating the set by R must give back R e1 as the major axis, and λ's unchanged.
TEST(FabricTest, RotatedAnisotropicSetGivesBackItsRotation) {
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(1.2, Eigen::Vector3d(0.3, 1.0, -0.4).normalized()).toRotationMatrix();
  std::vector<Eigen::Vector3d> normals;
  const int copies[3] = {3, 2, 1};
  for (int axis = 0; axis < 3; ++axis) {
    for (int copy = 0; copy < copies[axis]; ++copy) {
      normals.push_back(rotation * Eigen::Vector3d::Unit(axis));
      normals.push_back(-rotation * Eigen::Vector3d::Unit(axis));
    }
  }
  const FabricTensors fabric = ComputeFabric(normals, std::vector<double>(normals.size(), 1.0)).value();
  const PrincipalAxes axes = ComputePrincipalAxes(fabric.chi_c);
  EXPECT_NEAR(axes.eigenvalues[0], 1.0 / 6.0, kRoundOff);
  EXPECT_NEAR(axes.eigenvalues[1], 1.0 / 3.0, kRoundOff);
  EXPECT_NEAR(axes.eigenvalues[2], 1.0 / 2.0, kRoundOff);
  ASSERT_TRUE(axes.major_direction.has_value());
  EXPECT_LT(AxisMisalignment(*axes.major_direction, rotation.col(0)), 1e-7);
  EXPECT_NEAR(EigenvalueAnisotropy(fabric.chi_c).value(), 0.5, kRoundOff);
}

// In the x-z plane: N equally spaced normals over [0, π) are isotropic in the plane; giving
// them |f| = 1 + b cos 2(φ − θ_f) puts the major axis of χ^f exactly at θ_f. Adding M contacts
// along e(θ_c) carrying zero force puts the major axis of χ^c exactly at θ_c without changing
// χ^f's direction. So θ_c, θ_f and δθ are known exactly.
struct InPlaneFixture {
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> forces;
};

InPlaneFixture MakeInPlaneSet(double theta_c, double theta_f) {
  constexpr int kUniformCount = 12;
  constexpr int kAlignedCount = 4;
  constexpr double kForceAnisotropy = 0.5;  // b
  InPlaneFixture fixture;
  for (int k = 0; k < kUniformCount; ++k) {
    const double phi = kPi * k / kUniformCount;
    fixture.normals.push_back(InPlaneAxis(phi));
    fixture.forces.push_back(1e-3 * (1.0 + kForceAnisotropy * std::cos(2.0 * (phi - theta_f))));
  }
  for (int k = 0; k < kAlignedCount; ++k) {
    fixture.normals.push_back((k % 2 ? 1.0 : -1.0) * InPlaneAxis(theta_c));
    fixture.forces.push_back(0.0);
  }
  return fixture;
}

TEST(FabricTest, InPlaneAnglesAndFoldedMisalignment) {
  struct Case {
    double theta_c_deg, theta_f_deg, expected_delta_deg;
  };
  for (const Case& c : {Case{30.0, 40.0, 10.0}, Case{170.0, 10.0, 20.0}, Case{5.0, 95.0, 90.0},
                        Case{100.0, 60.0, 40.0}}) {
    const InPlaneFixture fixture =
        MakeInPlaneSet(c.theta_c_deg * kDegreesToRadians, c.theta_f_deg * kDegreesToRadians);
    const FabricTensors fabric = ComputeFabric(fixture.normals, fixture.forces).value();
    const std::optional<double> theta_c =
        MajorAngleInPlane(fabric.chi_c, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());
    const std::optional<double> theta_f =
        MajorAngleInPlane(fabric.chi_f, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());
    ASSERT_TRUE(theta_c.has_value() && theta_f.has_value());
    EXPECT_NEAR(*theta_c / kDegreesToRadians, c.theta_c_deg, 1e-9);
    EXPECT_NEAR(*theta_f / kDegreesToRadians, c.theta_f_deg, 1e-9);
    EXPECT_NEAR(FoldedMisalignment(*theta_c, *theta_f) / kDegreesToRadians, c.expected_delta_deg,
                1e-9);
  }
}

// The x-z set with θ_c = 0°, θ_f = 20°: both major axes lie in the x-z plane, 20° apart. Seen in
// the x-y plane both restrictions have their major axis along x (δθ = 0 there), while the 3D
// axes stay 20° apart; an isotropic χ^c has no axis and so no 3D misalignment.
TEST(FabricTest, MajorAxisMisalignmentSeesTiltsOutOfTheFlowPlane) {
  const InPlaneFixture fixture = MakeInPlaneSet(0.0, 20.0 * kDegreesToRadians);
  const FabricTensors fabric = ComputeFabric(fixture.normals, fixture.forces).value();
  const std::optional<double> spatial = MajorAxisMisalignment(fabric);
  ASSERT_TRUE(spatial.has_value());
  EXPECT_NEAR(*spatial / kDegreesToRadians, 20.0, 1e-9);
  const std::optional<double> theta_c =
      MajorAngleInPlane(fabric.chi_c, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY());
  const std::optional<double> theta_f =
      MajorAngleInPlane(fabric.chi_f, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY());
  ASSERT_TRUE(theta_c.has_value() && theta_f.has_value());
  EXPECT_NEAR(FoldedMisalignment(*theta_c, *theta_f), 0.0, kRoundOff);

  FabricTensors isotropic_contacts = fabric;
  isotropic_contacts.chi_c = Eigen::Matrix3d::Identity() / 3.0;
  EXPECT_FALSE(MajorAxisMisalignment(isotropic_contacts).has_value());
}

TEST(FabricTest, FoldedMisalignmentIsSymmetricAndBounded) {
  EXPECT_NEAR(FoldedMisalignment(0.1, 0.1 + kPi), 0.0, kRoundOff);
  EXPECT_NEAR(FoldedMisalignment(0.0, 0.75 * kPi), 0.25 * kPi, kRoundOff);
  EXPECT_NEAR(FoldedMisalignment(0.75 * kPi, 0.0), 0.25 * kPi, kRoundOff);
  EXPECT_NEAR(FoldedMisalignment(-0.2, 2.0 * kPi + 0.2), 0.4, kRoundOff);
  EXPECT_NEAR(AxisMisalignment(Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX()), 0.0, 1e-7);
}

// 2D distribution with weights 1 + a cos 2φ on uniform φ: χ^f = I/2 + (a/4) diag(1, −1), so the
// 2D deviatoric anisotropy is exactly a.
TEST(FabricTest, TwoDimensionalAnisotropyRecoversFourierCoefficient) {
  constexpr double kAnisotropy = 0.3;
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> forces;
  for (int k = 0; k < 24; ++k) {
    const double phi = 2.0 * kPi * k / 24;
    normals.emplace_back(std::cos(phi), std::sin(phi), 0.0);
    forces.push_back(1.0 + kAnisotropy * std::cos(2.0 * phi));
  }
  const FabricTensors fabric = ComputeFabric(normals, forces).value();
  EXPECT_NEAR(DeviatoricAnisotropy(fabric.chi_f, 2).value(), kAnisotropy, kRoundOff);
  EXPECT_NEAR(DeviatoricAnisotropy(fabric.chi_c, 2).value(), 0.0, kRoundOff);
}

TEST(FabricTest, SnapshotForceMagnitudeIncludesTangentialPart) {
  Snapshot snapshot;
  ContactFrame& c = snapshot.contacts;
  c.first_ids = {0};
  c.second_ids = {1};
  c.wall_indices = {-1};
  c.points = {Eigen::Vector3d::Zero()};
  c.normals = {Eigen::Vector3d::UnitZ()};
  c.normal_forces = {Eigen::Vector3d(0, 0, 3e-3)};
  c.tangential_forces = {Eigen::Vector3d(4e-3, 0, 0)};
  c.branch_vectors = {Eigen::Vector3d(0, 0, -1e-3)};
  Region region;
  region.size_F = Eigen::Vector3d::Constant(1.0);
  const FabricTensors fabric = ComputeFabric(snapshot, region).value();
  EXPECT_NEAR(fabric.mean_force_magnitude, 5e-3, 1e-15);
  region.center_F.x() = 10.0;
  EXPECT_EQ(ComputeFabric(snapshot, region).status().code(),
            absl::StatusCode::kFailedPrecondition);
  EXPECT_FALSE(ComputeFabric({Eigen::Vector3d::UnitX()}, {0.0}).ok());  // χ^f undefined
}

}  // namespace
}  // namespace granular::analysis
