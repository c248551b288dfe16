// Determinism and restart with a membrane: the membrane pass (dem_system.h) is serial in a fixed
// order, so 1, 2 and 4 threads must give the same bits, and a run saved through the checkpoint
// byte format (with the bonds' shear springs) and restored into a fresh system must continue
// bit-identically. Setup: a box membrane (728 spheres of 0.5 mm) around 125 free beads with
// random velocities under gravity, the pressure ramping during the run, velocity Verlet; bond
// damping and shear springs active, so every part of the membrane state matters. Exact
// comparison (memcmp): there is no tolerance to justify.
#include <omp.h>

#include <cstring>
#include <memory>
#include <vector>

#include "granular/boundary/membrane.h"
#include "granular/common/rng.h"
#include "granular/sim/checkpoint.h"
#include "granular/sim/dem_system.h"
#include "gtest/gtest.h"
#include "tests/dem/dem_test_util.h"
#include "tests/membrane/membrane_test_util.h"

namespace granular {
namespace {

constexpr double kDiameter = 0.5e-3;   // membrane spheres [m]
constexpr double kBead = 1.0e-3;       // bead diameter [m]
constexpr double kDensity = 1000.0;    // [kg/m³]
constexpr double kStiffness = 1.0e3;   // [N/m]
constexpr int kSteps = 600;

struct Setup {
  SystemSettings settings;
  Particles particles;
  PairTable pairs;
  std::vector<Membrane> membranes;
};

Setup MakeSetup(int threads) {
  Setup setup;
  Rng rng(20261213);
  int64_t id = 1;
  for (int k = 0; k < 5; ++k) {
    for (int j = 0; j < 5; ++j) {
      for (int i = 0; i < 5; ++i) {
        const Eigen::Vector3d x = 1.15 * kBead * (Eigen::Vector3d(i, j, k) - Eigen::Vector3d::Constant(2.0));
        setup.particles.Add(id++, x, 0.5 * kBead, dem_test::SphereMass(0.5 * kBead, kDensity),
                            dem_test::kSphereInertiaFactor, 0, Particles::kFree);
        setup.particles.velocity.back() =
            Eigen::Vector3d(rng.Uniform(-0.2, 0.2), rng.Uniform(-0.2, 0.2), rng.Uniform(-0.2, 0.2));
      }
    }
  }
  BoxMembraneSpec spec;
  spec.inner_size = Eigen::Vector3d::Constant(6e-3);
  spec.sphere_diameter = kDiameter;
  spec.max_spacing = 1.2 * kDiameter;
  spec.normal_stiffness = 100.0;
  spec.shear_stiffness = 50.0;
  spec.normal_damping = 1e-3;
  spec.shear_damping = 5e-4;
  const double mass = dem_test::SphereMass(0.5 * kDiameter, kDensity);
  const double dt = dem_test::kPiValue * std::sqrt(mass / kStiffness) / 30.0;
  spec.pressure = {5.0e2, 2.0e3, 100 * dt, 300 * dt};
  setup.membranes = {membrane_test::AddBoxMembrane(spec, 1000, kDensity, 0, &setup.particles)};
  PairParameters params = dem_test::RestitutionContact(kStiffness, 0.5);
  params.tangential_stiffness = 0.5 * kStiffness;
  params.sliding_friction = 0.4;
  setup.pairs = dem_test::UniformPairTable(1, params);
  setup.settings.dimension = 3;
  setup.settings.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  setup.settings.box = dem_test::OpenBox(10e-3);
  setup.settings.time_step = dt;
  setup.settings.neighbor_skin = 0.1 * kDiameter;
  setup.settings.threads = threads;
  return setup;
}

struct Result {
  std::vector<Eigen::Vector3d> positions, velocities, angular_velocities;
  std::vector<Eigen::Vector3d> shear;
  int64_t contacts = 0;
};

// `checkpoint_step` > 0: save there through the checkpoint byte format, restore into a fresh
// system (membranes from the set-up, as BuildSystem would give them) and continue.
Result RunMembrane(int threads, int checkpoint_step = 0) {
  Setup setup = MakeSetup(threads);
  auto make = [&]() {
    auto system = std::make_unique<DemSystem>(setup.settings, setup.particles,
                                              std::vector<WallEntry>{}, setup.pairs);
    system->SetMembranes(setup.membranes);
    return system;
  };
  std::unique_ptr<DemSystem> system = make();
  EXPECT_EQ(omp_get_max_threads(), threads);
  system->Initialize();
  Result result;
  for (int step = 1; step <= kSteps; ++step) {
    const bool at_checkpoint = step == checkpoint_step;
    const absl::Status status = system->Step(/*force_rebuild=*/at_checkpoint);
    EXPECT_TRUE(status.ok()) << status;
    result.contacts += system->ContactCount();
    if (at_checkpoint) {
      ByteWriter writer;
      PutSystemState(system->Save(), writer);
      ByteReader reader(writer.bytes());
      SystemState state;
      EXPECT_TRUE(GetSystemState(reader, state));
      EXPECT_TRUE(reader.at_end());
      EXPECT_EQ(state.membrane_shear_displacements.size(), 1u);
      system = make();
      system->Restore(state);
    }
  }
  const Snapshot snapshot = system->MakeSnapshot(false);
  result.positions = snapshot.particles.positions;
  result.velocities = snapshot.particles.velocities;
  result.angular_velocities = snapshot.particles.angular_velocities;
  result.shear = system->membranes()[0].shear_displacements;
  return result;
}

using dem_test::SameBits;

void ExpectIdentical(const Result& a, const Result& b, const char* what) {
  EXPECT_TRUE(SameBits(a.positions, b.positions)) << what << ": positions differ";
  EXPECT_TRUE(SameBits(a.velocities, b.velocities)) << what << ": velocities differ";
  EXPECT_TRUE(SameBits(a.angular_velocities, b.angular_velocities)) << what;
  EXPECT_TRUE(SameBits(a.shear, b.shear)) << what << ": bond shear springs differ";
  EXPECT_EQ(a.contacts, b.contacts) << what;
}

TEST(MembraneDeterminismTest, ThreadCountAndRestartInvariant) {
  const Result one = RunMembrane(1);
  EXPECT_GT(one.contacts, 100);  // beads touch each other and the membrane
  double shear = 0.0;
  for (const Eigen::Vector3d& s : one.shear) shear += s.norm();
  EXPECT_GT(shear, 0.0);  // the shear springs are loaded
  ExpectIdentical(one, RunMembrane(2), "1 vs 2 threads");
  ExpectIdentical(one, RunMembrane(4), "1 vs 4 threads");
  ExpectIdentical(one, RunMembrane(2, kSteps / 2), "uninterrupted vs restarted");
}

}  // namespace
}  // namespace granular
