// A wall taken out of the run takes the beads glued on it along (the column-collapse tube with
// bead-glued faces, App. C.1). Check: a bead dropped onto a bead glued on a shelf falls
// straight through the place where the glued bead was once the shelf is removed, on the
// free-fall parabola that velocity Verlet integrates exactly, x(t) = x0 - g t^2 / 2; with the
// shelf in place it lands on the glued bead instead. The glued bead is dropped by the first
// step after the removal, also when the state is saved and restored in between.
#include <cmath>

#include "Eigen/Core"
#include "granular/sim/dem_system.h"
#include "gtest/gtest.h"
#include "tests/dem/dem_test_util.h"

namespace granular {
namespace {

constexpr double kRadius = 0.5e-3;      // [m]
constexpr double kDensity = 2450.0;     // [kg/m^3]
constexpr double kGravity = 9.81;       // [m/s^2]
constexpr double kGap = 0.2e-3;         // free bead's initial clearance above the glued one [m]
constexpr double kTimeStep = 1e-6;      // [s]
constexpr int kSteps = 20000;           // 20 ms: contact with the glued bead after 6.4 ms
constexpr int64_t kFreeId = 2;

SystemSettings Settings() {
  SystemSettings settings;
  settings.box = dem_test::OpenBox(0.01);
  settings.gravity = Eigen::Vector3d(0, 0, -kGravity);
  settings.time_step = kTimeStep;
  settings.neighbor_skin = 0.1e-3;
  settings.threads = 1;
  return settings;
}

// Wall 0, the shelf, carries the glued bead (motion group 0) with the free bead above it.
struct ShelfRun {
  Particles particles;
  std::vector<WallEntry> walls;
  PairTable pairs = dem_test::UniformPairTable(1, dem_test::RestitutionContact(3000.0, 0.5));
};

ShelfRun ShelfWithGluedBead(double remove_at_time_s) {
  ShelfRun setup;
  const double mass = dem_test::SphereMass(kRadius, kDensity);
  setup.walls = {dem_test::PlaneWall("shelf", Eigen::Vector3d(0, 0, -kRadius),
                                     Eigen::Vector3d::UnitZ(), 0)};
  setup.walls[0].remove_at_time = remove_at_time_s;
  setup.particles.Add(1, Eigen::Vector3d::Zero(), kRadius, mass, dem_test::kSphereInertiaFactor,
                      0, /*group=*/0);
  setup.particles.Add(kFreeId, Eigen::Vector3d(0, 0, 2.0 * kRadius + kGap), kRadius, mass,
                      dem_test::kSphereInertiaFactor, 0, Particles::kFree);
  return setup;
}

double FreeFallHeight(double time_s) {
  return 2.0 * kRadius + kGap - 0.5 * kGravity * time_s * time_s;
}

double FreeBeadHeight(const DemSystem& system) {
  const Particles& p = system.particles();
  return p.position[dem_test::IndexOfId(p, kFreeId)].z();
}

// Rounding of 20,000 Verlet steps stays far below a nanometre.
constexpr double kFreeFallToleranceM = 1e-12;

TEST(RemovedWallTest, WithTheShelfInPlaceTheBeadLandsOnTheGluedBead) {
  ShelfRun setup = ShelfWithGluedBead(0.0);
  DemSystem system(Settings(), setup.particles, setup.walls, setup.pairs);
  system.Initialize();
  dem_test::RunSteps(system, kSteps);
  EXPECT_EQ(system.particles().size(), 2);
  EXPECT_EQ(system.removed_glued_count(), 0);
  // Resting on the glued bead, 2r above it less a contact overlap of nanometres.
  EXPECT_GT(FreeBeadHeight(system), 1.99 * kRadius);
}

TEST(RemovedWallTest, RemovingTheShelfDropsItsGluedBeadAndTheBeadFallsFreely) {
  ShelfRun setup = ShelfWithGluedBead(0.0);
  DemSystem system(Settings(), setup.particles, setup.walls, setup.pairs);
  system.Initialize();
  system.RemoveWall(0);
  EXPECT_EQ(system.particles().size(), 2);  // dropped by the next step, not at once
  dem_test::RunSteps(system, kSteps);
  ASSERT_EQ(system.particles().size(), 1);
  EXPECT_EQ(system.particles().id[0], kFreeId);
  EXPECT_EQ(system.removed_glued_count(), 1);
  EXPECT_EQ(system.removed_particle_count(), 0);  // not counted as a bead leaving the domain
  EXPECT_NEAR(FreeBeadHeight(system), FreeFallHeight(kSteps * kTimeStep), kFreeFallToleranceM);
}

TEST(RemovedWallTest, ATimedRemovalDropsTheGluedBeadBeforeTheBeadArrives) {
  ShelfRun setup = ShelfWithGluedBead(/*remove_at_time_s=*/0.005);
  DemSystem system(Settings(), setup.particles, setup.walls, setup.pairs);
  system.Initialize();
  dem_test::RunSteps(system, kSteps);
  EXPECT_EQ(system.removed_glued_count(), 1);
  EXPECT_NEAR(FreeBeadHeight(system), FreeFallHeight(kSteps * kTimeStep), kFreeFallToleranceM);
}

TEST(RemovedWallTest, AStateSavedBetweenRemovalAndStepRestartsBitForBit) {
  ShelfRun setup = ShelfWithGluedBead(0.0);
  DemSystem original(Settings(), setup.particles, setup.walls, setup.pairs);
  original.Initialize();
  dem_test::RunSteps(original, 100);
  original.RemoveWall(0);
  const SystemState saved = original.Save();
  ASSERT_EQ(saved.particles.size(), 2);

  DemSystem restarted(Settings(), setup.particles, setup.walls, setup.pairs);
  restarted.Restore(saved);
  dem_test::RunSteps(original, kSteps);
  dem_test::RunSteps(restarted, kSteps);
  EXPECT_EQ(restarted.particles().size(), 1);
  EXPECT_EQ(restarted.removed_glued_count(), 1);
  EXPECT_TRUE(dem_test::SameBits(original.particles().position, restarted.particles().position));
  EXPECT_TRUE(dem_test::SameBits(original.particles().velocity, restarted.particles().velocity));
}

}  // namespace
}  // namespace granular
