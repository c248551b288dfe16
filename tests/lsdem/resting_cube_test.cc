// An LS cube resting on a face on a plane wall stays at rest (statics of the per-node wall
// contact, sum and area-weighted rules).
//
// Cube: half-side a = 1 mm on a grid aligned with its faces (h = a/8), 200 surface nodes, of
// which ~1/6 lie on the bottom face; it is released touching the plane and settles under gravity
// with contact damping and Coulomb friction. At rest the node springs carry m g. The check runs
// over a second, equally long phase: the kinetic energy must stay below 1e-12 m g a (numerical
// rest: the static overlap is ~1e-3 a, so a residual oscillation of amplitude 1e-6 of it has
// energy ~1e-15 m g a) and the orientation may turn by at most 1e-8 rad (a slow creep would show
// as a growing tilt). Max-penetration is not tested here: a single deepest node cannot hold a
// flat face (it carries the whole weight off the centre of mass, so the cube rocks).
#include <cmath>
#include <cstdio>

#include "granular/geometry/shape_sources.h"
#include "granular/sim/dem_system.h"
#include "gtest/gtest.h"
#include "tests/dem/dem_test_util.h"
#include "tests/lsdem/lsdem_test_util.h"

namespace granular {
namespace {

constexpr double kHalfSide = 1e-3;   // a [m]
constexpr double kDensity = 2500.0;  // [kg/m³]
constexpr double kGravity = 9.81;    // [m/s²]

void RestOnFace(LevelSetContactRule rule) {
  const ShapeTable table = lsdem_test::MakeTable(
      {lsdem_test::MakeShape(Box(Eigen::Vector3d::Constant(kHalfSide)), kHalfSide / 8, 200)});
  const LevelSetShape& cube = (*table)[0];
  const double mass = lsdem_test::ShapeMass(cube, kDensity);
  // Per-node stiffness: ~33 bottom nodes hold m g at a static overlap of ~1e-3 a.
  const double bottom_nodes = 200.0 / 6.0;
  const double stiffness = mass * kGravity / (bottom_nodes * 1e-3 * kHalfSide);
  PairParameters params = dem_test::RestitutionContact(stiffness, 0.3);
  params.tangential_stiffness = 0.5 * stiffness;
  params.sliding_friction = 0.5;
  SystemSettings settings;
  settings.dimension = 3;
  settings.gravity = Eigen::Vector3d(0.0, 0.0, -kGravity);
  settings.box = dem_test::OpenBox(0.02);
  // t_c of the whole face: π sqrt(m / (33 k)); 50 steps per period.
  settings.time_step = dem_test::kPiValue * std::sqrt(mass / (bottom_nodes * stiffness)) / 50.0;
  settings.neighbor_skin = 0.1 * kHalfSide;
  settings.threads = 1;
  settings.level_set_contact.options.rule = rule;
  // kAreaWeighted: A_ref = one node's mean share, so the face carries about the same stiffness.
  settings.level_set_contact.reference_area = cube.mass_properties.surface_area / 200.0;
  Particles particles;
  // The cube's body axes are principal; for a cube any axes are, and the degenerate-moment rule
  // keeps the grid axes, so identity orientation puts a face on the plane.
  lsdem_test::AddBody(*table, 0, 1, Eigen::Vector3d(0.0, 0.0, kHalfSide), Eigen::Quaterniond::Identity(),
                      kDensity, &particles);
  std::vector<WallEntry> walls = {dem_test::PlaneWall("floor", Eigen::Vector3d::Zero(),
                                                      Eigen::Vector3d::UnitZ(), 0)};
  DemSystem system(settings, std::move(particles), std::move(walls),
                   dem_test::UniformPairTable(1, params), table);
  system.Initialize();
  const int phase_steps = 4000;  // 80 face periods each
  for (int step = 0; step < phase_steps; ++step) ASSERT_TRUE(system.Step().ok());
  const Eigen::Quaterniond settled = system.particles().orientation[0];
  const double height = system.particles().position[0].z();
  double max_kinetic = 0.0;
  for (int step = 0; step < phase_steps; ++step) {
    ASSERT_TRUE(system.Step().ok());
    max_kinetic = std::max(max_kinetic, system.KineticEnergy());
  }
  const double drift = settled.angularDistance(system.particles().orientation[0]);
  const double scale = mass * kGravity * kHalfSide;
  const int contacts =
      static_cast<int>(system.MakeSnapshot(true).contacts.first_ids.size());
  std::printf("rule %d: %d node contacts, sink %.3e a, max KE %.2e m g a, tilt drift %.2e rad, "
              "wall force %.6f m g\n",
              static_cast<int>(rule), contacts, (kHalfSide - height) / kHalfSide,
              max_kinetic / scale, drift, system.WallForce(0).z() / (mass * kGravity));
  EXPECT_GT(contacts, 10);  // a face, not a corner
  EXPECT_LT(max_kinetic, 1e-12 * scale);
  EXPECT_LT(drift, 1e-8);
  EXPECT_NEAR(system.WallForce(0).z(), -mass * kGravity, 1e-6 * mass * kGravity);
  EXPECT_GT(height, 0.99 * kHalfSide);  // sank by the static overlap only
}

TEST(LevelSetRestingCubeTest, SumOverNodesStaysAtRest) {
  RestOnFace(LevelSetContactRule::kSumOverNodes);
}

TEST(LevelSetRestingCubeTest, AreaWeightedStaysAtRest) {
  RestOnFace(LevelSetContactRule::kAreaWeighted);
}

}  // namespace
}  // namespace granular
