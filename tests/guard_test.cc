// Instability guards: an unphysical state stops the run with the step, the particle id and the
// quantity named, and the last good checkpoint is kept.
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "granular/sim/dem_system.h"
#include "granular/sim/study_config.h"
#include "granular/sim/study_runner.h"
#include "gtest/gtest.h"
#include "tests/dem/dem_test_util.h"

namespace granular {
namespace {

using namespace ::granular::dem_test;  // test fixtures (SphereMass, OpenBox, ...)

constexpr double kRadius = 0.5e-3;    // [m]
constexpr double kDensity = 2450.0;   // [kg/m^3]

SystemSettings Settings(double dt) {
  SystemSettings settings;
  settings.box = OpenBox(0.01);
  settings.time_step = dt;
  settings.neighbor_skin = 0.1e-3;
  settings.threads = 1;
  settings.max_distance_outside_domain = 1e-3;
  return settings;
}

Particles TwoSpheres(double approach_speed) {
  Particles particles;
  const double mass = SphereMass(kRadius, kDensity);
  particles.Add(7, Eigen::Vector3d(-0.6e-3, 0, 0), kRadius, mass, kSphereInertiaFactor, 0,
                Particles::kFree);
  particles.Add(9, Eigen::Vector3d(0.6e-3, 0, 0), kRadius, mass, kSphereInertiaFactor, 0,
                Particles::kFree);
  particles.velocity[0] = Eigen::Vector3d(approach_speed, 0, 0);
  particles.velocity[1] = Eigen::Vector3d(-approach_speed, 0, 0);
  return particles;
}

absl::Status RunUntilError(DemSystem& system, int max_steps) {
  for (int step = 0; step < max_steps; ++step) {
    const absl::Status status = system.Step();
    if (!status.ok()) return status;
  }
  return absl::OkStatus();
}

// A soft contact hit at 5 m/s: the overlap reaches v sqrt(m*/k) ~ 0.5 r, beyond the 0.2 r limit.
TEST(GuardTest, ExcessiveOverlapNamesStepPairAndRatio) {
  DemSystem system(Settings(1e-6), TwoSpheres(5.0), {},
                   UniformPairTable(1, RestitutionContact(50.0, 0.9)));
  system.Initialize();
  const absl::Status status = RunUntilError(system, 20000);
  ASSERT_FALSE(status.ok());
  const std::string message(status.message());
  EXPECT_NE(message.find("step "), std::string::npos) << message;
  EXPECT_NE(message.find("particle ids 7 and 9"), std::string::npos) << message;
  EXPECT_NE(message.find("of the smaller radius, above the limit 0.2"), std::string::npos)
      << message;
}

TEST(GuardTest, LeavingTheDomainNamesParticleAxisAndPosition) {
  Particles particles = TwoSpheres(0.0);
  particles.velocity[1] = Eigen::Vector3d(0, 0, 20.0);  // leaves through the top at 20 m/s
  DemSystem system(Settings(1e-5), particles, {},
                   UniformPairTable(1, RestitutionContact(3000.0, 0.9)));
  system.Initialize();
  const absl::Status status = RunUntilError(system, 2000);
  ASSERT_FALSE(status.ok());
  const std::string message(status.message());
  EXPECT_NE(message.find("particle id 9 left the domain: position[2]"), std::string::npos)
      << message;
}

// With removal on, the leaver is dropped instead (a bead rolling off the plate) and the run goes
// on; the particle left behind moves exactly as if it had been alone, and a restart from a
// state saved before the removal drops the leaver at the same step, bit for bit.
TEST(GuardTest, LeaversAreRemovedWhenAskedAndTheRestGoesOnUnchanged) {
  Particles particles = TwoSpheres(0.0);
  particles.velocity[0] = Eigen::Vector3d(0.01, 0.02, 0);  // stays inside, drifting
  particles.velocity[1] = Eigen::Vector3d(0, 0, 20.0);     // leaves through the top
  SystemSettings settings = Settings(1e-5);
  settings.gravity = Eigen::Vector3d(0, 0, -9.81);
  settings.remove_particles_leaving_domain = true;
  const PairTable pairs = UniformPairTable(1, RestitutionContact(3000.0, 0.9));
  DemSystem system(settings, particles, {}, pairs);
  system.Initialize();
  DemSystem restarted(settings, particles, {}, pairs);
  SystemState saved;
  for (int step = 0; step < 2000; ++step) {
    ASSERT_TRUE(system.Step().ok()) << "step " << step;
    // Out at 20 m/s past z = 10 mm + 1 mm margin after ~55 steps: save just before.
    if (step == 39) saved = system.Save();
  }
  ASSERT_EQ(saved.particles.size(), 2);
  EXPECT_EQ(system.removed_particle_count(), 1);
  ASSERT_EQ(system.particles().size(), 1);
  EXPECT_EQ(system.particles().id[0], 7);

  Particles alone;
  alone.Add(7, particles.position[0], kRadius, particles.mass[0], kSphereInertiaFactor, 0,
            Particles::kFree);
  alone.velocity[0] = particles.velocity[0];
  DemSystem reference(settings, alone, {}, pairs);
  reference.Initialize();
  for (int step = 0; step < 2000; ++step) ASSERT_TRUE(reference.Step().ok());
  EXPECT_EQ(system.particles().position[0], reference.particles().position[0]);
  EXPECT_EQ(system.particles().velocity[0], reference.particles().velocity[0]);

  restarted.Restore(saved);
  for (int step = 40; step < 2000; ++step) ASSERT_TRUE(restarted.Step().ok());
  EXPECT_EQ(restarted.particles().size(), 1);
  EXPECT_EQ(restarted.particles().position[0], system.particles().position[0]);
  EXPECT_EQ(restarted.particles().velocity[0], system.particles().velocity[0]);
}

TEST(GuardTest, NonFiniteStateNamesParticle) {
  Particles particles = TwoSpheres(0.0);
  particles.velocity[0].y() = std::numeric_limits<double>::quiet_NaN();
  DemSystem system(Settings(1e-5), particles, {},
                   UniformPairTable(1, RestitutionContact(3000.0, 0.9)));
  system.Initialize();
  const absl::Status status = system.Step();
  ASSERT_FALSE(status.ok());
  EXPECT_NE(std::string(status.message()).find("particle id 7 has a non-finite"),
            std::string::npos)
      << status.message();
}

// The tiny collapse fixture checkpoints every 1000 steps; an overlap limit of 1e-6 r trips at
// the first real contact (beads reach the floor after ~3000 steps), after some checkpoints
// were written. The error points at the checkpoint, which must still restart cleanly.
TEST(GuardTest, TrippedGuardKeepsLastGoodCheckpoint) {
  auto study = LoadStudy("tests/configs/tiny_collapse.pbtxt");
  ASSERT_TRUE(study.ok()) << study.status();
  const std::string checkpoint = std::string(std::getenv("TEST_TMPDIR")) + "/guard.ckpt";
  proto::Study strict = *study;
  strict.mutable_guards()->set_max_overlap_fraction_of_radius(1e-6);
  RunOptions options;
  options.base_dir = "tests/configs";
  options.quiet = true;
  options.threads = 1;
  options.checkpoint_path = checkpoint;
  const auto failed = RunStudy(strict, options);
  ASSERT_FALSE(failed.ok());
  EXPECT_NE(failed.status().message().find("last good checkpoint kept at " + checkpoint),
            std::string::npos)
      << failed.status();
  // The kept checkpoint belongs to the strict config; it restarts (and trips again later),
  // proving it is complete and readable.
  options.restart = true;
  const auto again = RunStudy(strict, options);
  ASSERT_FALSE(again.ok());
  EXPECT_NE(again.status().message().find("overlap between particle ids"), std::string::npos)
      << again.status();
}

}  // namespace
}  // namespace granular
