// Level-set bodies inside a pressurised box membrane: the membrane spheres press on them through
// the ordinary LS-sphere contact path (level_set_contacts.h), and they come to rest.
//
// 1. An LS cube (half side a = 3 mm, free) in the membrane of wall_box_test.cc (centres on the cube
//    of side L = 2a + d, 728 spheres): as with rigid walls, the membrane spheres on the +x side
//    push the body with −P L_y L_z along x at equilibrium (the membrane's part on one side carries
//    the pressure's load on it; bonds across the cut carry only the edge slump, see below), and the
//    body stays at rest in the middle. The contacts have Coulomb friction (μ = 0.3): a sphere on a
//    sharp, frictionless LS edge balances on a knife edge, rolls off to either side and the
//    membrane never settles (measured: speeds of 0.2-0.4 m/s after 8000 steps, face loads 11 %
//    low at k_b = 1 N/m). Deviations: the spheres along an edge do not touch the sharp edge at
//    first (centre r√2 from it) and sink by (1 − 1/√2) r = 0.073 mm along each face normal; bond
//    rows ending there and crossing the mid-plane (48 per axis) carry up to k_b × 0.073 mm =
//    7.3e-4 N each at k_b = 10 N/m, and friction on the side faces can hold part of that
//    in-plane; the trilinear interpolation of the box's φ is exact on the faces. Measured −0.6 %;
//    tolerance 2 %, as for the rigid walls.
// 2. The Chapter 4 octahedral frame (shape_library.h, edge 10 mm) in a cubic membrane whose
//    spheres start just touching its six tips: the pressure wraps the membrane inward (volume
//    falls), each tip is pushed inward by the membrane, opposite tip loads balance within 2 %
//    (measured 0.4-0.8 %), and the frame is (nearly) at rest near the centre (bounds below). No closed-form load: the
//    membrane spans between the tips in tension and wraps into the frame's windows.
#include <cmath>
#include <cstdio>

#include "granular/boundary/membrane.h"
#include "granular/geometry/shape_library.h"
#include "granular/geometry/shape_sources.h"
#include "granular/sim/dem_system.h"
#include "gtest/gtest.h"
#include "tests/dem/dem_test_util.h"
#include "tests/lsdem/lsdem_test_util.h"
#include "tests/membrane/membrane_test_util.h"

namespace granular {
namespace {

constexpr double kDensity = 1000.0;       // membrane spheres and bodies [kg/m³]
constexpr double kContactStiffness = 1.0e3;  // k [N/m]
constexpr int64_t kBodyId = 1;

// Membrane `spec` around LS body `table[0]` (id kBodyId, at the origin), centred-damped, P ramped
// over `ramp_steps`.
std::unique_ptr<DemSystem> MakeSystem(const ShapeTable& table, BoxMembraneSpec spec,
                                      double pressure, int ramp_steps, double global_damping,
                                      double* dt_out) {
  Particles particles;
  lsdem_test::AddBody(*table, 0, kBodyId, Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(),
                      kDensity, &particles);
  const double sphere_mass = dem_test::SphereMass(0.5 * spec.sphere_diameter, kDensity);
  const double collision_time = dem_test::kPiValue * std::sqrt(sphere_mass / kContactStiffness);
  const double dt = collision_time / 30.0;
  *dt_out = dt;
  spec.pressure = {0.0, pressure, 0.0, ramp_steps * dt};
  std::vector<Membrane> membranes = {
      membrane_test::AddBoxMembrane(spec, 100, kDensity, 0, &particles)};
  SystemSettings settings;
  settings.dimension = 3;
  settings.box = dem_test::OpenBox(2.0 * spec.inner_size.maxCoeff());
  settings.time_step = dt;
  settings.neighbor_skin = 0.2 * spec.sphere_diameter;
  settings.scheme = IntegratorScheme::kCenteredDamped;
  settings.global_damping = global_damping;
  settings.threads = 1;
  settings.level_set_contact.options.rule = LevelSetContactRule::kMaxPenetration;
  PairParameters params = dem_test::RestitutionContact(kContactStiffness, 0.5);
  params.tangential_stiffness = 0.5 * kContactStiffness;
  params.sliding_friction = 0.3;
  auto system = std::make_unique<DemSystem>(settings, particles, std::vector<WallEntry>{},
                                            dem_test::UniformPairTable(1, params), table);
  system->SetMembranes(membranes);
  system->Initialize();
  return system;
}

// Force on the body from membrane spheres, summed separately over spheres on the + and − side of
// the body's centre along each axis: side[axis][0] from x_axis > 0, side[axis][1] from < 0.
struct SideForces {
  Eigen::Vector3d side[3][2];
  Eigen::Vector3d net = Eigen::Vector3d::Zero();
  int contacts = 0;
};

SideForces ForcesOnBody(const DemSystem& system) {
  SideForces result;
  for (auto& axis : result.side) axis[0] = axis[1] = Eigen::Vector3d::Zero();
  const Snapshot snapshot = system.MakeSnapshot(true);
  const ContactFrame& c = snapshot.contacts;
  const Particles& p = system.particles();
  const Eigen::Vector3d body = p.position[dem_test::IndexOfId(p, kBodyId)];
  for (size_t k = 0; k < c.first_ids.size(); ++k) {
    if (c.first_ids[k] != kBodyId && c.second_ids[k] != kBodyId) continue;
    const bool body_first = c.first_ids[k] == kBodyId;
    const int64_t other = body_first ? c.second_ids[k] : c.first_ids[k];
    const Eigen::Vector3d force_on_first = c.normal_forces[k] + c.tangential_forces[k];
    const Eigen::Vector3d force = body_first ? force_on_first : Eigen::Vector3d(-force_on_first);
    const Eigen::Vector3d offset = p.position[dem_test::IndexOfId(p, other)] - body;
    for (int axis = 0; axis < 3; ++axis) result.side[axis][offset[axis] > 0.0 ? 0 : 1] += force;
    result.net += force;
    ++result.contacts;
  }
  return result;
}

TEST(MembraneLevelSetContentTest, CubeFacesCarryPressureTimesArea) {
  constexpr double kHalf = 3e-3;        // a [m]
  constexpr double kDiameter = 0.5e-3;  // d [m]
  constexpr double kPressure = 1.0e4;   // [Pa]
  const ShapeTable table = lsdem_test::MakeTable(
      {lsdem_test::MakeShape(Box(Eigen::Vector3d::Constant(kHalf)), 0.25e-3, 200)});
  BoxMembraneSpec spec;
  spec.inner_size = Eigen::Vector3d::Constant(2.0 * kHalf);
  spec.sphere_diameter = kDiameter;
  spec.max_spacing = 1.2 * kDiameter;
  spec.normal_stiffness = 10.0;  // k_b = k / 100, as in wall_box_test
  spec.shear_stiffness = 5.0;
  double dt = 0.0;
  const int ramp_steps = 2000, hold_steps = 6000;
  // ζ ≈ 0.2 for a sphere on the body, as in wall_box_test.
  auto system = MakeSystem(table, spec, kPressure, ramp_steps, 5.0e4, &dt);
  dem_test::RunSteps(*system, ramp_steps + hold_steps);
  // At rest: without friction the spheres on the sharp edges roll off either side and the
  // membrane keeps crawling at 0.2-0.4 m/s (measured); with it, the speed decays e-fold per
  // ~1000 steps to 1e-4 m/s here.
  EXPECT_LT(system->MaxSpeed(), 1e-3);

  const SideForces forces = ForcesOnBody(*system);
  EXPECT_GT(forces.contacts, 6 * 100);  // most face spheres touch
  double total_magnitude = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    const double area = membrane_test::MemberExtent(*system, 0, (axis + 1) % 3) *
                        membrane_test::MemberExtent(*system, 0, (axis + 2) % 3);
    const double expected = kPressure * area;
    for (int side = 0; side < 2; ++side) {
      // The + side pushes towards −axis.
      const double pushed = (side == 0 ? -1.0 : 1.0) * forces.side[axis][side][axis];
      total_magnitude += pushed;
      std::printf("axis %d side %d: F = %.6f N, P A = %.6f N, relative error %.2e\n", axis, side,
                  pushed, expected, pushed / expected - 1.0);
      EXPECT_NEAR(pushed, expected, 0.02 * expected) << "axis " << axis << " side " << side;
    }
  }
  // The body is balanced and at rest in the middle: net force below 1e-3 of the face loads
  // (static balance; the residual is the damped motion), centre moved by < 1 µm.
  EXPECT_LT(forces.net.norm(), 1e-3 * total_magnitude / 6.0);
  const Particles& p = system->particles();
  const int32_t body = dem_test::IndexOfId(p, kBodyId);
  EXPECT_LT(p.position[body].norm(), 1e-6);
  std::printf("net force on body %.3e N, body displacement %.3e m, contacts %d\n",
              forces.net.norm(), p.position[body].norm(), forces.contacts);
}

TEST(MembraneLevelSetContentTest, OctahedralFrameIsSqueezedAndComesToRest) {
  FrameParameters frame;  // edge 10 mm, bar radius 0.5 mm (shape_library defaults)
  const ShapeTable table =
      lsdem_test::MakeTable({lsdem_test::MakeShape(OctahedralFrame(frame), 0.25e-3, 200)});
  const double tip = frame.edge_length / std::sqrt(2.0) + frame.bar_radius;  // centre to tip [m]
  constexpr double kDiameter = 1.0e-3;
  constexpr double kPressure = 500.0;  // [Pa]
  BoxMembraneSpec spec;
  spec.inner_size = Eigen::Vector3d::Constant(2.0 * tip);  // the face centres touch the tips
  spec.sphere_diameter = kDiameter;
  spec.max_spacing = 1.2 * kDiameter;
  spec.normal_stiffness = 1.0e3;  // taut enough to span between the tips
  spec.shear_stiffness = 500.0;
  double dt = 0.0;
  const int ramp_steps = 2000, hold_steps = 24000;
  // Lighter damping than above: the membrane travels millimetres here, and at ξ = 5e4 1/s its
  // drag-limited speed P s² / (ξ m) would need ~1e5 steps.
  auto system = MakeSystem(table, spec, kPressure, ramp_steps, 1.0e4, &dt);
  const double initial_volume = system->MembraneVolume(0);
  dem_test::RunSteps(*system, ramp_steps + hold_steps);

  const SideForces forces = ForcesOnBody(*system);
  const double final_volume = system->MembraneVolume(0);
  std::printf("volume %.4e -> %.4e m^3, contacts %d, net force %.3e N\n", initial_volume,
              final_volume, forces.contacts, forces.net.norm());
  EXPECT_LT(final_volume, 0.9 * initial_volume);  // the membrane is pressed in
  EXPECT_GE(forces.contacts, 6);
  double tip_load = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    // Each side pushes inward, and the two sides balance.
    const double plus = -forces.side[axis][0][axis];
    const double minus = forces.side[axis][1][axis];
    std::printf("axis %d: inward %.4e N from +, %.4e N from -\n", axis, plus, minus);
    EXPECT_GT(plus, 0.0);
    EXPECT_GT(minus, 0.0);
    EXPECT_NEAR(plus, minus, 0.02 * (plus + minus));
    tip_load += plus + minus;
  }
  // Balanced at rest: net force below 2 % of a mean tip load (measured 1.2 %).
  EXPECT_LT(forces.net.norm(), 2e-2 * tip_load / 6.0);
  const Particles& p = system->particles();
  const int32_t body = dem_test::IndexOfId(p, kBodyId);
  // Near rest: the frame still creeps (measured 8e-4 m/s, 0.4 mm off centre after 26000 steps)
  // under the ~1 % imbalance, which the global damping's drag ξ m v balances. Bounds: speed below
  // 1 % of the membrane's drag-limited collapse speed P s² / (ξ m) = 0.14 m/s, offset below 10 %
  // of the centre-to-tip distance.
  const double sphere_mass = dem_test::SphereMass(0.5 * kDiameter, kDensity);
  const double collapse_speed = kPressure * std::pow(1.2 * kDiameter, 2) / (1.0e4 * sphere_mass);
  EXPECT_LT(p.velocity[body].norm(), 1e-2 * collapse_speed);
  EXPECT_LT(p.position[body].norm(), 0.1 * tip);
  std::printf("frame speed %.3e m/s, offset %.3e m\n", p.velocity[body].norm(),
              p.position[body].norm());
}

}  // namespace
}  // namespace granular
