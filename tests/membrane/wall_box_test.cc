// A box membrane pressurised around a rigid content (six plane walls bounding a cube) presses
// on each face with P × (face area of the membrane's loaded midsurface).
//
// Setup: walls bound the cube |x_a| <= a, a = 3 mm, each facing outward; the membrane (d = 0.5 mm
// spheres, 11 cells of 0.59 mm per edge, 728 members) is built around that inner box, so its
// sphere centres lie on the cube of side L = 2a + d and its spheres just touch the walls. The
// pressure ramps to P = 10 kPa and is then held; the centred-damped integrator's global damping
// removes the motion. Expected, from the equilibrium of the membrane's part on one face: the wall
// carries the pressure's load on that face, P L_b L_c (L_b, L_c the current centre extents along
// the face, measured), since the spheres on an edge touch both walls and carry each face's share
// to its own wall. What deviates: the bonds between an edge sphere and its neighbours on the
// adjacent face are shortened when the edge sphere is pressed into both walls by δ = F/k_w, which
// moves about 0.4 k_b/k_w of the face load to the other wall (k_b/k_w = 1e-2 here: ~0.4 %), and
// residual motion (checked separately below). Tolerance: 2 % of P L², as the brief asks.
#include <cmath>
#include <cstdio>

#include "granular/boundary/membrane.h"
#include "granular/sim/dem_system.h"
#include "gtest/gtest.h"
#include "tests/dem/dem_test_util.h"
#include "tests/membrane/membrane_test_util.h"

namespace granular {
namespace {

constexpr double kHalfInner = 3e-3;           // a [m]
constexpr double kDiameter = 0.5e-3;          // d [m]
constexpr double kDensity = 1000.0;           // [kg/m³]
constexpr double kWallStiffness = 1.0e3;      // k_w [N/m]
constexpr double kBondStiffness = 10.0;       // k_b [N/m] = k_w / 100
constexpr double kPressure = 1.0e4;           // P [Pa]
constexpr double kTolerance = 0.02;           // relative, see the header

TEST(MembraneWallBoxTest, EachFaceTransmitsPressureTimesArea) {
  BoxMembraneSpec spec;
  spec.inner_size = Eigen::Vector3d::Constant(2.0 * kHalfInner);
  spec.sphere_diameter = kDiameter;
  spec.max_spacing = 1.2 * kDiameter;
  spec.normal_stiffness = kBondStiffness;
  spec.shear_stiffness = 0.5 * kBondStiffness;
  const double mass = dem_test::SphereMass(0.5 * kDiameter, kDensity);
  const double collision_time = dem_test::kPiValue * std::sqrt(mass / kWallStiffness);
  const double dt = collision_time / 30.0;
  const int ramp_steps = 2000, hold_steps = 6000;
  spec.pressure = {0.0, kPressure, 0.0, ramp_steps * dt};

  Particles particles;
  std::vector<Membrane> membranes = {
      membrane_test::AddBoxMembrane(spec, 1, kDensity, 0, &particles)};
  ASSERT_EQ(particles.size(), 728);
  PairParameters params = dem_test::RestitutionContact(kWallStiffness, 0.5);
  SystemSettings settings;
  settings.dimension = 3;
  settings.box = dem_test::OpenBox(3.0 * kHalfInner);
  settings.time_step = dt;
  settings.neighbor_skin = 0.2 * kDiameter;
  settings.scheme = IntegratorScheme::kCenteredDamped;
  // ζ ≈ 0.2 for a sphere on a wall (critical: 2 sqrt(k_w/m) = 2.5e5 1/s).
  settings.global_damping = 5.0e4;
  settings.threads = 1;
  std::vector<WallEntry> walls;
  for (int axis = 0; axis < 3; ++axis) {
    for (double sign : {1.0, -1.0}) {
      const Eigen::Vector3d normal = sign * Eigen::Vector3d::Unit(axis);
      walls.push_back(dem_test::PlaneWall("face", kHalfInner * normal, normal, 0));
    }
  }
  DemSystem system(settings, particles, walls, dem_test::UniformPairTable(1, params));
  system.SetMembranes(membranes);
  system.Initialize();
  dem_test::RunSteps(system, ramp_steps + hold_steps);
  ASSERT_EQ(system.MembranePressure(0), kPressure);

  for (int w = 0; w < 6; ++w) {
    const int axis = w / 2;
    const double area = membrane_test::MemberExtent(system, 0, (axis + 1) % 3) *
                        membrane_test::MemberExtent(system, 0, (axis + 2) % 3);
    const Eigen::Vector3d normal = walls[w].geometry.Proximity(Eigen::Vector3d::Zero()).normal;
    // Force on the wall, along its outward normal the membrane pushes it inward: −n.
    const double pushed = -system.WallForce(w).dot(normal);
    const double expected = kPressure * area;
    std::printf("wall %d: F = %.6f N, P A = %.6f N, relative error %.2e\n", w, pushed, expected,
                pushed / expected - 1.0);
    EXPECT_NEAR(pushed, expected, kTolerance * expected) << "wall " << w;
  }
  // Residual motion: at rest, no sphere moves by more than 1e-3 of the static wall overlap
  // (P s² / k_w ≈ 3.5 µm) per collision time.
  const double overlap = kPressure * std::pow(1.2 * kDiameter, 2) / kWallStiffness;
  EXPECT_LT(system.MaxSpeed(), 1e-3 * overlap / collision_time);
}

}  // namespace
}  // namespace granular
