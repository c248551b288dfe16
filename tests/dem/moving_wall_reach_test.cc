// The force pass skips a (particle, wall) pair whose distance at the last neighbour-list build
// exceeded the radius plus half the skin, because the particle cannot close that gap before the
// next build. That bound holds for a wall whose surface stays in place under its motion (a
// drum's mantle turning about its axis, Wall::SurfaceInvariantUnderMotion), not for one that
// sweeps through space. Two checks:
//  * a plane turning about an in-plane axis sweeps into a bead at rest, with no gravity, that
//    was far out of reach at the only build: the bead must be struck, not passed through;
//  * a bed of beads in a turning mantle gives the same trajectories, bit for bit, whether its
//    pairs out of reach are skipped or not. The unskipped mantle is the same mantle with a
//    translation across its axis that starts only after the run: it never moves, but a wall
//    that may leave its place is never skipped. What the skip leaves out never touches.
#include <algorithm>
#include <cmath>

#include "Eigen/Core"
#include "granular/sim/dem_system.h"
#include "gtest/gtest.h"
#include "tests/dem/dem_test_util.h"

namespace granular {
namespace {

constexpr double kRadius = 0.5e-3;   // [m]
constexpr double kDensity = 2450.0;  // [kg/m^3]
constexpr double kTimeStep = 1e-6;   // [s], t_c / 65 at k_n = 3000 N/m
constexpr double kSkin = 0.1e-3;     // [m]

SystemSettings Settings(double gravity) {
  SystemSettings settings;
  settings.box = dem_test::OpenBox(0.01);
  settings.gravity = Eigen::Vector3d(0, 0, -gravity);
  settings.time_step = kTimeStep;
  settings.neighbor_skin = kSkin;
  settings.threads = 1;
  return settings;
}

PairTable FrictionalPairs() {
  PairParameters params = dem_test::RestitutionContact(3000.0, 0.5);
  params.tangential_stiffness = 2.0 / 7.0 * params.normal_stiffness;
  params.sliding_friction = 0.5;
  return dem_test::UniformPairTable(1, params);
}

// The plane z = 0 turns about the y axis at -20 rad/s, so its +x half lifts. A bead at rest
// 5 mm out along x and 1 mm above its surface (ten half-skins beyond reach) is met when
// tan(20 t) = (1 mm + r cos) / 5 mm, at t ≈ 14.8 ms, by a surface moving at ~0.1 m/s there.
TEST(MovingWallReachTest, APlaneSweepingThroughSpaceStrikesABeadThatWasOutOfReach) {
  const double mass = dem_test::SphereMass(kRadius, kDensity);
  Particles particles;
  particles.Add(1, Eigen::Vector3d(5e-3, 0, kRadius + 1e-3), kRadius, mass,
                dem_test::kSphereInertiaFactor, 0, Particles::kFree);
  std::vector<WallEntry> walls = {
      dem_test::PlaneWall("tilting", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 0)};
  PrescribedRotationMotion tilt;
  tilt.axis = Eigen::Vector3d::UnitY();
  tilt.angular_speed = -20.0;
  walls[0].geometry.set_rotation(tilt);
  ASSERT_FALSE(walls[0].geometry.SurfaceInvariantUnderMotion());
  DemSystem system(Settings(0.0), particles, walls, FrictionalPairs());
  system.Initialize();
  dem_test::RunSteps(system, 25000);  // 25 ms
  const Eigen::Vector3d& position = system.particles().position[0];
  const Eigen::Vector3d& velocity = system.particles().velocity[0];
  // Struck: moving off the plane at about the plane's local speed (0.1 m/s), and still in
  // front of it rather than left behind its surface.
  EXPECT_GT(velocity.norm(), 0.03);
  Wall plane = walls[0].geometry;
  plane.UpdatePose(system.time());
  EXPECT_GT(plane.Proximity(position).distance, 0.5 * kRadius);
}

// Ten beads in the x = 0 plane of a mantle of radius 4 mm along x, turning at 10 rad/s under
// gravity: eight start 0.3 mm inside the mantle over its lower half, two near the axis (more
// than a millimetre out of its reach). They fall onto the mantle and are dragged up its
// rising side. 30 ms, 30,000 steps.
std::vector<Eigen::Vector3d> MantleBedPositions(bool skippable) {
  const double mass = dem_test::SphereMass(kRadius, kDensity);
  Particles particles;
  int64_t id = 1;
  for (int k = 0; k < 8; ++k) {
    const double angle = (-160.0 + 20.0 * k) * dem_test::kPiValue / 180.0;
    const double rho = 4e-3 - kRadius - 0.3e-3;
    particles.Add(id++, Eigen::Vector3d(0, rho * std::cos(angle), rho * std::sin(angle)), kRadius,
                  mass, dem_test::kSphereInertiaFactor, 0, Particles::kFree);
  }
  particles.Add(id++, Eigen::Vector3d(0, -0.6e-3, 0.4e-3), kRadius, mass,
                dem_test::kSphereInertiaFactor, 0, Particles::kFree);
  particles.Add(id++, Eigen::Vector3d(0, 0.6e-3, 0.5e-3), kRadius, mass,
                dem_test::kSphereInertiaFactor, 0, Particles::kFree);
  WallEntry mantle;
  mantle.name = "mantle";
  mantle.geometry = Wall::CylinderInside(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), 4e-3);
  PrescribedRotationMotion turn;
  turn.axis = Eigen::Vector3d::UnitX();
  turn.angular_speed = 10.0;
  mantle.geometry.set_rotation(turn);
  if (!skippable) {
    PrescribedTranslationMotion after_the_run;
    after_the_run.velocity = Eigen::Vector3d(0, 1e-3, 0);
    after_the_run.start_time = 1e3;  // [s]
    mantle.geometry.set_translation(after_the_run);
  }
  EXPECT_EQ(mantle.geometry.SurfaceInvariantUnderMotion(), skippable);
  DemSystem system(Settings(9.81), particles, {mantle}, FrictionalPairs());
  system.Initialize();
  dem_test::RunSteps(system, 30000);
  std::vector<Eigen::Vector3d> positions(10);
  for (int64_t k = 1; k <= 10; ++k) {
    positions[k - 1] = system.particles().position[dem_test::IndexOfId(system.particles(), k)];
  }
  return positions;
}

TEST(MovingWallReachTest, SkippingAMantleTurningAboutItsAxisChangesNoBit) {
  const std::vector<Eigen::Vector3d> skipped = MantleBedPositions(true);
  const std::vector<Eigen::Vector3d> unskipped = MantleBedPositions(false);
  // The near-axis beads fell onto the bed, so the runs had contacts to get wrong.
  for (size_t k = 8; k < skipped.size(); ++k) EXPECT_LT(skipped[k].z(), -1e-3);
  EXPECT_TRUE(dem_test::SameBits(skipped, unskipped));
}

}  // namespace
}  // namespace granular
