// Pairs across force blocks. The force pass sums rows in blocks of DemSystem::kForceBlockSize
// particles; a contact whose members lie in different blocks reaches its second member through
// a crossing slot (dem_system.h). determinism_test's piles fit in one block, so this test runs
// a granular gas of 4,800 spheres (three blocks) in a fully periodic box without gravity or walls:
// (1) the same bits for 1, 2 and 4 threads and for the scalar kernel against the batched one;
// (2) Newton's third law across blocks: with no external force the total momentum may change only
//     by round-off. Each pair's force enters its two members with opposite signs and the same
//     bits, so the drift is a sum of velocity-update roundings: 9.3e-17 of Σ m|v| here. With
//     the engine broken on purpose it was 1.6e-2 (crossing contributions dropped) and 3.1e-3
//     (a stale crossing slot summed as if touching now). Tolerance 1e-12 of Σ m|v|.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "gtest/gtest.h"
#include "granular/common/rng.h"
#include "granular/sim/dem_system.h"
#include "tests/dem/dem_test_util.h"

namespace granular {
namespace {

constexpr int kSitesX = 20, kSitesY = 20, kSitesZ = 12;
constexpr double kSpacing = 2.3e-3;  // [m] > 2 r_max: no initial overlaps
constexpr double kRadiusMin = 0.9e-3, kRadiusMax = 1.1e-3;  // [m]
constexpr double kDensity = 2500.0;                          // [kg/m^3]
constexpr double kSpeed = 0.5;                               // velocity components in ±kSpeed
constexpr int kSteps = 1500;

struct GasRun {
  dem_test::Trajectory trajectory;
  int32_t particles = 0;
  double momentum_scale = 0.0;  // Σ m|v| at the start [kg m/s]
  double worst_momentum_drift = 0.0;  // max over steps of |P(t) - P(0)| [kg m/s]
};

Eigen::Vector3d TotalMomentum(const Particles& p) {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (int32_t i = 0; i < p.size(); ++i) total += p.mass[i] * p.velocity[i];
  return total;
}

GasRun RunGas(int threads, PairKernel kernel = PairKernel::kAuto) {
  Rng rng(7);
  Particles particles;
  int64_t id = 0;
  for (int z = 0; z < kSitesZ; ++z) {
    for (int y = 0; y < kSitesY; ++y) {
      for (int x = 0; x < kSitesX; ++x) {
        const double r = rng.Uniform(kRadiusMin, kRadiusMax);
        const Eigen::Vector3d position((x + 0.5) * kSpacing, (y + 0.5) * kSpacing,
                                       (z + 0.5) * kSpacing);
        particles.Add(id++, position, r, dem_test::SphereMass(r, kDensity),
                      dem_test::kSphereInertiaFactor, 0, Particles::kFree);
        const int32_t i = particles.size() - 1;
        particles.velocity[i] = Eigen::Vector3d(rng.Uniform(-kSpeed, kSpeed),
                                                rng.Uniform(-kSpeed, kSpeed),
                                                rng.Uniform(-kSpeed, kSpeed));
      }
    }
  }
  const double stiffness = 1000.0, restitution = 0.5;
  const PairParameters params = dem_test::FrictionalRollingContact(stiffness, restitution);

  SystemSettings settings;
  settings.box.min = Eigen::Vector3d::Zero();
  settings.box.max = Eigen::Vector3d(kSitesX, kSitesY, kSitesZ) * kSpacing;
  for (bool& periodic : settings.box.periodic) periodic = true;
  settings.gravity = Eigen::Vector3d::Zero();
  settings.time_step = dem_test::FiftiethOfCollisionTime(dem_test::SphereMass(kRadiusMin, kDensity),
                                                         stiffness, restitution);
  settings.neighbor_skin = 0.2e-3;
  settings.threads = threads;
  settings.pair_kernel = kernel;
  DemSystem system(settings, particles, {}, dem_test::UniformPairTable(1, params));
  EXPECT_EQ(omp_get_max_threads(), threads);
  system.Initialize();

  GasRun run;
  run.particles = system.particles().size();
  const Eigen::Vector3d start_momentum = TotalMomentum(system.particles());
  for (int32_t i = 0; i < system.particles().size(); ++i) {
    run.momentum_scale += system.particles().mass[i] * system.particles().velocity[i].norm();
  }
  for (int s = 0; s < kSteps; ++s) {
    const absl::Status status = system.Step();
    EXPECT_TRUE(status.ok()) << status.ToString();
    if (!status.ok()) break;
    run.trajectory.contacts += system.ContactCount();
    run.worst_momentum_drift = std::max(
        run.worst_momentum_drift, (TotalMomentum(system.particles()) - start_momentum).norm());
  }
  dem_test::RecordFinalState(system, &run.trajectory);
  return run;
}

void ExpectIdentical(const GasRun& a, const GasRun& b, const char* what) {
  dem_test::ExpectSameTrajectory(a.trajectory, b.trajectory, what);
}

TEST(ForceBlocksTest, SameBitsForAnyThreadCountAndKernelAcrossBlocks) {
  const GasRun one = RunGas(1);
  // Three blocks, and a gas that collides: on average > 300 contacts per step (measured 560).
  EXPECT_GT(one.particles, 2 * DemSystem::kForceBlockSize);
  EXPECT_GT(one.trajectory.contacts, int64_t{300} * kSteps);
  ExpectIdentical(one, RunGas(2), "1 vs 2 threads");
  ExpectIdentical(one, RunGas(4), "1 vs 4 threads");
  ExpectIdentical(one, RunGas(2, PairKernel::kScalar), "batched (1 thread) vs scalar (2)");
}

TEST(ForceBlocksTest, MomentumConservedAcrossBlocks) {
  for (const PairKernel kernel : {PairKernel::kAuto, PairKernel::kScalar}) {
    const GasRun run = RunGas(2, kernel);
    std::printf("kernel %d: %.1f contacts per step, worst |P(t) - P(0)| / sum m|v| = %.3g\n",
                static_cast<int>(kernel), static_cast<double>(run.trajectory.contacts) / kSteps,
                run.worst_momentum_drift / run.momentum_scale);
    EXPECT_LE(run.worst_momentum_drift, 1e-12 * run.momentum_scale)
        << "kernel " << static_cast<int>(kernel) << ": |P(t) - P(0)| reached "
        << run.worst_momentum_drift << " kg m/s against Σ m|v| = " << run.momentum_scale;
  }
}

}  // namespace
}  // namespace granular
