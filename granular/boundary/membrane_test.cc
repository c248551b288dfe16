// Bonds, pressure load and box builder of membrane.h against closed-form results.
//
// Tolerances: the bond and pressure formulas are evaluated once in double precision on O(1)
// values scaled to mm and N, so round-off sits near 1e-15 relative; 1e-9 leaves room for the
// few dozen operations and still catches any factor or sign error (which would be O(1)).
#include "granular/boundary/membrane.h"

#include <cmath>
#include <map>
#include <utility>

#include "Eigen/Geometry"
#include "gtest/gtest.h"

namespace granular {
namespace {

constexpr double kRelativeTolerance = 1e-9;
constexpr double kLength = 1.2e-3;           // rest length [m]
constexpr double kNormalStiffness = 2.0e3;   // [N/m]
constexpr double kShearStiffness = 7.0e2;    // [N/m]
constexpr double kTimeStep = 1e-6;           // [s]

Membrane TwoMemberBond(double normal_damping = 0.0, double shear_damping = 0.0) {
  Membrane membrane;
  membrane.member_ids = {1, 2};
  MembraneBond bond;
  bond.first = 0;
  bond.second = 1;
  bond.rest_length = kLength;
  bond.normal_stiffness = kNormalStiffness;
  bond.shear_stiffness = kShearStiffness;
  bond.normal_damping = normal_damping;
  bond.shear_damping = shear_damping;
  membrane.bonds = {bond};
  return membrane;
}

MembraneKinematics AtRest(const std::vector<Eigen::Vector3d>& positions) {
  MembraneKinematics kinematics;
  kinematics.position = positions;
  kinematics.velocity.assign(positions.size(), Eigen::Vector3d::Zero());
  kinematics.angular_velocity.assign(positions.size(), Eigen::Vector3d::Zero());
  return kinematics;
}

void ExpectNear(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected, double scale,
                const char* what) {
  EXPECT_LE((actual - expected).norm(), kRelativeTolerance * scale)
      << what << ": got " << actual.transpose() << ", expected " << expected.transpose();
}

// F = k_n ΔL along the bond, on the first member towards the second; the second gets −F.
TEST(MembraneBondTest, AxialStretchGivesNormalStiffnessTimesElongation) {
  const Eigen::Vector3d direction = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
  const double elongation = 3.0e-6;  // [m]
  Membrane membrane = TwoMemberBond();
  const Eigen::Vector3d origin(0.01, -0.02, 0.005);
  const MembraneKinematics kinematics =
      AtRest({origin, origin + (kLength + elongation) * direction});
  MembraneLoads loads;
  ComputeMembraneLoads(kinematics, 0.0, kTimeStep, &membrane, &loads);
  const Eigen::Vector3d expected = kNormalStiffness * elongation * direction;
  ExpectNear(loads.force[0], expected, expected.norm(), "force on first");
  ExpectNear(loads.force[1], -expected, expected.norm(), "force on second");
  EXPECT_LE(loads.torque[0].norm(), 1e-15);
  // Compression pushes apart.
  Membrane compressed = TwoMemberBond();
  ComputeMembraneLoads(AtRest({origin, origin + (kLength - elongation) * direction}), 0.0,
                       kTimeStep, &compressed, &loads);
  ExpectNear(loads.force[0], -expected, expected.norm(), "compressed, first");
}

// A transverse displacement Δ of the second member within one step (velocity Δ/Δt) loads the
// shear spring with the part of Δ in the deformed bond's tangent plane, Δs = Δ − (Δ·n) n
// (Δs = Δ to first order in Δ/ℓ), F_s = k_s Δs on the first member; the normal spring sees the
// bond's elongation; both members get the torque (ℓ/2) n × F_s.
TEST(MembraneBondTest, TransverseDisplacementGivesShearStiffnessTimesDisplacement) {
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d displacement(0.0, 2.0e-6, -1.0e-6);  // Δ [m]
  Membrane membrane = TwoMemberBond();
  MembraneKinematics kinematics = AtRest({Eigen::Vector3d::Zero(), kLength * axis + displacement});
  kinematics.velocity[1] = displacement / kTimeStep;
  MembraneLoads loads;
  ComputeMembraneLoads(kinematics, 0.0, kTimeStep, &membrane, &loads);
  const Eigen::Vector3d separation = kLength * axis + displacement;
  const double length = separation.norm();
  const Eigen::Vector3d normal = separation / length;
  const Eigen::Vector3d shear = displacement - displacement.dot(normal) * normal;
  const Eigen::Vector3d expected_shear_force = kShearStiffness * shear;
  const Eigen::Vector3d expected_force =
      kNormalStiffness * (length - kLength) * normal + expected_shear_force;
  ExpectNear(membrane.shear_displacements[0], shear, shear.norm(), "shear spring");
  ExpectNear(loads.force[0], expected_force, expected_force.norm(), "force on first");
  ExpectNear(loads.force[1], -expected_force, expected_force.norm(), "force on second");
  const Eigen::Vector3d expected_torque = (0.5 * length * normal).cross(expected_shear_force);
  ExpectNear(loads.torque[0], expected_torque, expected_torque.norm(), "torque on first");
  ExpectNear(loads.torque[1], expected_torque, expected_torque.norm(), "torque on second");
  // Shear force relative to k_s |Δ|: equal to first order (cos of the bond's turn, 1 − 2e-6).
  EXPECT_NEAR(loads.force[0].dot(displacement.normalized()),
              kShearStiffness * displacement.norm(), 3e-6 * kShearStiffness * displacement.norm());
}

// Damping: γ_n v_n along the bond, γ_s v_t across it, with no spring load at rest length.
TEST(MembraneBondTest, DampingOpposesRelativeVelocity) {
  const double normal_damping = 0.3, shear_damping = 0.2;  // [kg/s]
  Membrane membrane = TwoMemberBond(normal_damping, shear_damping);
  MembraneKinematics kinematics =
      AtRest({Eigen::Vector3d::Zero(), kLength * Eigen::Vector3d::UnitX()});
  kinematics.velocity[1] = Eigen::Vector3d(0.01, 0.02, 0.0);  // [m/s]
  MembraneLoads loads;
  ComputeMembraneLoads(kinematics, 0.0, /*dt=*/0.0, &membrane, &loads);
  const Eigen::Vector3d expected(normal_damping * 0.01, shear_damping * 0.02, 0.0);
  ExpectNear(loads.force[0], expected, expected.norm(), "damping force");
}

// Objectivity: the pair turning rigidly (centres on a circle, both spheres spinning at the same
// rate) loads neither spring. Over 2000 steps of 1e-3 rad the chord drift of the integrated
// positions is zero by construction (positions are set exactly), so any shear would come from
// the formula alone; bound: 1e-9 of the arc travelled.
TEST(MembraneBondTest, RigidRotationLoadsNoSpring) {
  Membrane membrane = TwoMemberBond();
  const Eigen::Vector3d spin(0.0, 0.0, 50.0);  // [rad/s]
  const double step_angle = 1e-3;
  const double dt = step_angle / spin.norm();
  MembraneLoads loads;
  for (int step = 1; step <= 2000; ++step) {
    const Eigen::Vector3d normal(std::cos(step * step_angle), std::sin(step * step_angle), 0.0);
    MembraneKinematics kinematics = AtRest({-0.5 * kLength * normal, 0.5 * kLength * normal});
    kinematics.velocity[0] = spin.cross(kinematics.position[0]);
    kinematics.velocity[1] = spin.cross(kinematics.position[1]);
    kinematics.angular_velocity = {spin, spin};
    ComputeMembraneLoads(kinematics, 0.0, dt, &membrane, &loads);
  }
  EXPECT_LE(membrane.shear_displacements[0].norm(), 1e-9 * 2.0 * kLength);
  EXPECT_LE(loads.force[0].norm(), 1e-9 * kShearStiffness * kLength);
}

// A loaded shear spring keeps its magnitude while the bond turns (projection, magnitude kept)
// and stays in the plane normal to the bond.
TEST(MembraneBondTest, ShearSpringTurnsWithTheBond) {
  Membrane membrane = TwoMemberBond();
  membrane.shear_displacements = {Eigen::Vector3d(0.0, 1e-6, 0.0)};
  MembraneLoads loads;
  const Eigen::Vector3d spin(0.0, 0.0, 10.0);
  const double step_angle = 1e-3;
  Eigen::Vector3d normal;
  for (int step = 1; step <= 500; ++step) {
    normal = Eigen::Vector3d(std::cos(step * step_angle), std::sin(step * step_angle), 0.0);
    MembraneKinematics kinematics = AtRest({-0.5 * kLength * normal, 0.5 * kLength * normal});
    kinematics.velocity[0] = spin.cross(kinematics.position[0]);
    kinematics.velocity[1] = spin.cross(kinematics.position[1]);
    kinematics.angular_velocity = {spin, spin};
    ComputeMembraneLoads(kinematics, 0.0, step_angle / spin.norm(), &membrane, &loads);
  }
  EXPECT_NEAR(membrane.shear_displacements[0].norm(), 1e-6, 1e-15);
  EXPECT_LE(std::abs(membrane.shear_displacements[0].dot(normal)), 1e-15);
}

BoxMembraneSpec SmallBox() {
  BoxMembraneSpec spec;
  spec.center = Eigen::Vector3d(1e-3, -2e-3, 0.5e-3);
  spec.inner_size = Eigen::Vector3d(6e-3, 4e-3, 3e-3);
  spec.sphere_diameter = 0.5e-3;
  spec.max_spacing = 0.6e-3;
  spec.normal_stiffness = kNormalStiffness;
  spec.shear_stiffness = kShearStiffness;
  return spec;
}

// Counts, spacing, ids and a closed, consistently outward triangulation: every edge appears in
// exactly two triangles, once in each direction, and the enclosed volume is the centre box's.
TEST(BoxMembraneTest, BuildsClosedOutwardLattice) {
  const BoxMembraneSpec spec = SmallBox();
  const absl::StatusOr<BoxMembrane> built = BuildBoxMembrane(spec, 100);
  ASSERT_TRUE(built.ok()) << built.status();
  const Eigen::Vector3d centre_box = spec.inner_size + Eigen::Vector3d::Constant(0.5e-3);
  int cells[3];
  for (int axis = 0; axis < 3; ++axis) {
    cells[axis] = static_cast<int>(std::ceil(centre_box[axis] / spec.max_spacing));
    EXPECT_GE(built->spacing[axis], spec.sphere_diameter);
    EXPECT_LE(built->spacing[axis], spec.max_spacing);
  }
  const int nx = cells[0] + 1, ny = cells[1] + 1, nz = cells[2] + 1;
  const size_t surface_points = nx * ny * nz - (nx - 2) * (ny - 2) * (nz - 2);
  const Membrane& membrane = built->membrane;
  ASSERT_EQ(built->positions.size(), surface_points);
  ASSERT_EQ(membrane.member_ids.size(), surface_points);
  EXPECT_EQ(membrane.member_ids.front(), 100);
  EXPECT_EQ(membrane.member_ids.back(), 100 + static_cast<int64_t>(surface_points) - 1);
  EXPECT_EQ(membrane.triangles.size(),
            4u * (cells[0] * cells[1] + cells[1] * cells[2] + cells[2] * cells[0]));
  // Euler: V − E + F = 2 for the sphere-like surface, and each face cell is a quad: E = 2F_quads + ...
  // the bond graph is the quad mesh's edge set, so E = V + F_quads − 2.
  const size_t quads = membrane.triangles.size() / 2;
  EXPECT_EQ(membrane.bonds.size(), surface_points + quads - 2);
  for (const MembraneBond& bond : membrane.bonds) {
    const double length = (built->positions[bond.second] - built->positions[bond.first]).norm();
    EXPECT_DOUBLE_EQ(bond.rest_length, length);
    EXPECT_GE(length, spec.sphere_diameter);  // bonded neighbours do not touch at rest
  }
  std::map<std::pair<int32_t, int32_t>, int> directed_edges;
  for (const MembraneTriangle& t : membrane.triangles) {
    for (int e = 0; e < 3; ++e) ++directed_edges[{t[e], t[(e + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed_edges) {
    EXPECT_EQ(count, 1) << edge.first << "->" << edge.second;
    EXPECT_EQ(directed_edges.count({edge.second, edge.first}), 1u)
        << "edge " << edge.first << "-" << edge.second << " is a boundary or mis-oriented";
  }
  const double volume = centre_box.prod();
  EXPECT_NEAR(EnclosedVolume(membrane.triangles, built->positions), volume, 1e-12 * volume);
}

TEST(BoxMembraneTest, RefusesOverlappingOrTooFewSpheres) {
  BoxMembraneSpec spec = SmallBox();
  spec.max_spacing = 0.4e-3;  // below d = 0.5 mm
  absl::StatusOr<BoxMembrane> built = BuildBoxMembrane(spec, 1);
  ASSERT_FALSE(built.ok());
  EXPECT_NE(built.status().message().find("sphere diameter"), std::string::npos);
  spec = SmallBox();
  spec.inner_size.z() = 0.1e-3;  // 0.6 mm of centre box: one cell
  built = BuildBoxMembrane(spec, 1);
  ASSERT_FALSE(built.ok());
  EXPECT_NE(built.status().message().find("axis 2"), std::string::npos) << built.status();
}

// The follower load on a closed triangulation has zero net force and zero net torque about any
// point (Σ A = 0, Σ centroid × A = 0) also after an arbitrary deformation; the load on one flat
// face is P × its area, inward.
TEST(MembranePressureTest, ClosedMembraneHasNoNetForceOrTorque) {
  const absl::StatusOr<BoxMembrane> built = BuildBoxMembrane(SmallBox(), 1);
  ASSERT_TRUE(built.ok());
  const double pressure = 93.3e3;  // [Pa], the thesis' highest confinement
  std::vector<Eigen::Vector3d> positions = built->positions;
  // Deterministic, non-symmetric deformation of ~10 % of the spacing.
  for (size_t k = 0; k < positions.size(); ++k) {
    positions[k] += 0.06e-3 * Eigen::Vector3d(std::sin(1.3 * k), std::cos(0.7 * k + 1.0),
                                              std::sin(2.1 * k + 0.3));
  }
  for (const std::vector<Eigen::Vector3d>* x :
       std::vector<const std::vector<Eigen::Vector3d>*>{&built->positions, &positions}) {
    MembraneLoads loads;
    loads.force.assign(x->size(), Eigen::Vector3d::Zero());
    AddPressureLoads(built->membrane.triangles, *x, pressure, &loads);
    Eigen::Vector3d net_force = Eigen::Vector3d::Zero();
    Eigen::Vector3d net_torque = Eigen::Vector3d::Zero();
    double force_scale = 0.0;
    for (size_t k = 0; k < x->size(); ++k) {
      net_force += loads.force[k];
      net_torque += ((*x)[k] - Eigen::Vector3d(0.3, -0.2, 0.1)).cross(loads.force[k]);
      force_scale += loads.force[k].norm();
    }
    // Round-off: ~1e-16 of the summed magnitudes, times the number of terms' square root.
    EXPECT_LE(net_force.norm(), 1e-13 * force_scale);
    EXPECT_LE(net_torque.norm(), 1e-13 * force_scale * 0.4);  // lever ~0.4 m to the pivot
  }
  // The +x face of the undeformed box: Σ F_x over its triangles' load = −P L_y L_z.
  const Eigen::Vector3d centre_box = SmallBox().inner_size + Eigen::Vector3d::Constant(0.5e-3);
  const double face_x = SmallBox().center.x() + 0.5 * centre_box.x();
  MembraneLoads loads;
  loads.force.assign(positions.size(), Eigen::Vector3d::Zero());
  std::vector<MembraneTriangle> face;
  for (const MembraneTriangle& t : built->membrane.triangles) {
    bool on_face = true;
    for (int32_t v : t) on_face = on_face && std::abs(built->positions[v].x() - face_x) < 1e-12;
    if (on_face) face.push_back(t);
  }
  AddPressureLoads(face, built->positions, pressure, &loads);
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& f : loads.force) total += f;
  const double expected = pressure * centre_box.y() * centre_box.z();
  EXPECT_NEAR(total.x(), -expected, kRelativeTolerance * expected);
  EXPECT_NEAR(total.y(), 0.0, kRelativeTolerance * expected);
}

// The same on a closed surface that is not a box: an irregular octahedron (8 outward triangles),
// whose enclosed volume also comes out as the sum of its two pyramids.
TEST(MembranePressureTest, IrregularOctahedronIsBalanced) {
  const std::vector<Eigen::Vector3d> x = {{1.1e-3, 0.1e-3, 0.0},  {-0.9e-3, 0.0, 0.2e-3},
                                          {0.0, 1.3e-3, -0.1e-3}, {0.1e-3, -0.8e-3, 0.0},
                                          {0.0, 0.2e-3, 1.2e-3},  {-0.1e-3, 0.0, -0.7e-3}};
  // Vertices 0/1 on ±x, 2/3 on ±y, 4/5 on ±z; (x, y, z) counter-clockwise from outside.
  const std::vector<MembraneTriangle> triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                                   {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  MembraneLoads loads;
  loads.force.assign(x.size(), Eigen::Vector3d::Zero());
  const double pressure = 5.0e4;
  AddPressureLoads(triangles, x, pressure, &loads);
  Eigen::Vector3d net_force = Eigen::Vector3d::Zero(), net_torque = Eigen::Vector3d::Zero();
  double force_scale = 0.0;
  for (size_t k = 0; k < x.size(); ++k) {
    net_force += loads.force[k];
    net_torque += x[k].cross(loads.force[k]);
    force_scale += loads.force[k].norm();
  }
  EXPECT_LE(net_force.norm(), 1e-14 * force_scale);
  EXPECT_LE(net_torque.norm(), 1e-14 * force_scale * 1e-3);
  EXPECT_GT(EnclosedVolume(triangles, x), 0.0);  // outward orientation
  // Every vertex is pushed towards the inside: its load points against its position.
  for (size_t k = 0; k < x.size(); ++k) EXPECT_LT(loads.force[k].dot(x[k]), 0.0) << k;
}

TEST(PressureScheduleTest, RampsLinearly) {
  PressureSchedule schedule{1.0e3, 5.0e3, 0.1, 0.4};
  EXPECT_EQ(schedule.PressureAt(0.0), 1.0e3);
  EXPECT_EQ(schedule.PressureAt(0.1), 1.0e3);
  EXPECT_NEAR(schedule.PressureAt(0.3), 3.0e3, 1e-9);
  EXPECT_EQ(schedule.PressureAt(0.5), 5.0e3);
  EXPECT_EQ(schedule.PressureAt(9.0), 5.0e3);
  const PressureSchedule step{0.0, 2.0e3, 0.2, 0.0};
  EXPECT_EQ(step.PressureAt(0.19), 0.0);
  EXPECT_EQ(step.PressureAt(0.2), 2.0e3);
}

}  // namespace
}  // namespace granular
