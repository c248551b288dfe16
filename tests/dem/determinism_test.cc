// Determinism: the engine promises the same bits for any thread count (dem_system.h: per-pair
// force slots gathered per particle in list order). 300 frictional spheres with EPSD2 rolling
// resistance (pairs and floor) fall onto a plane for 2000 steps with 1, 2 and 4 OpenMP threads;
// positions, velocities and angular velocities must be bitwise equal, and two repeated runs
// with 4 threads must be too. Exact comparison (==/memcmp): there is no tolerance to justify.
#include <omp.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "granular/sim/dem_system.h"
#include "tests/dem/dem_test_util.h"
#include "tests/dem/pile_builder.h"

namespace granular {
namespace {

using dem_test::Trajectory;

Trajectory RunFallingPile(int threads, PairKernel kernel = PairKernel::kAuto,
                          std::string* kernel_name = nullptr) {
  const double stiffness = 1000.0, restitution = 0.5;
  dem_test::PileSpec spec;
  spec.speed = 0.5;
  double total_mass = 0.0;
  Particles particles = dem_test::BuildPile(spec, &total_mass);
  // Pack the layers 2.3 mm apart (> 2 r_max) from z = 1.15 mm: they collide at once.
  for (auto& x : particles.position) x.z() = 1.15e-3 + (x.z() - 1.5e-3) * (2.3 / 2.5);
  const PairParameters params = dem_test::FrictionalRollingContact(stiffness, restitution);

  SystemSettings settings;
  settings.box = dem_test::PileBox(spec);
  settings.gravity = Eigen::Vector3d(0, 0, -9.81);
  settings.time_step = dem_test::FiftiethOfCollisionTime(
      dem_test::SphereMass(spec.r_min, spec.density), stiffness, restitution);
  settings.neighbor_skin = 0.2e-3;
  settings.threads = threads;
  settings.pair_kernel = kernel;
  std::vector<WallEntry> walls = {dem_test::PlaneWall(
      "floor", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 1, /*rolling_friction=*/true)};
  DemSystem system(settings, particles, walls, dem_test::UniformPairTable(2, params));
  // The setting must reach OpenMP, or the comparison below would compare 1 thread with itself.
  EXPECT_EQ(omp_get_max_threads(), threads);
  if (kernel_name != nullptr) *kernel_name = system.pair_kernel_name();
  system.Initialize();
  Trajectory result;
  for (int s = 0; s < 2000; ++s) {
    const absl::Status status = system.Step();
    EXPECT_TRUE(status.ok()) << status.ToString();
    if (!status.ok()) break;
    result.contacts += system.ContactCount();
  }
  dem_test::RecordFinalState(system, &result);
  return result;
}


TEST(DeterminismTest, BitwiseIdenticalForOneTwoFourThreadsAndRepeats) {
  const Trajectory one = RunFallingPile(1);
  const Trajectory two = RunFallingPile(2);
  const Trajectory four = RunFallingPile(4);
  const Trajectory four_again = RunFallingPile(4);
  // Non-trivial: on average more than 10 pair contacts per step (measured ~23).
  EXPECT_GT(one.contacts, 2000 * 10);
  dem_test::ExpectSameTrajectory(one, two, "1 vs 2 threads");
  dem_test::ExpectSameTrajectory(one, four, "1 vs 4 threads");
  dem_test::ExpectSameTrajectory(four, four_again, "4 threads, repeated");
}

// The batch kernels (hooke_batch.h) promise the scalar kernel's bits on every instruction set;
// each width this CPU runs must reproduce the scalar run exactly (one that it cannot run falls
// back to the widest it can, which is then compared twice).
TEST(DeterminismTest, EveryPairKernelGivesTheScalarKernelsBits) {
  std::string name;
  const Trajectory scalar = RunFallingPile(1, PairKernel::kScalar, &name);
  EXPECT_EQ(name, "scalar");
  const Trajectory sse2 = RunFallingPile(1, PairKernel::kSse2, &name);
  EXPECT_EQ(name, "sse2");
  dem_test::ExpectSameTrajectory(scalar, sse2, "scalar vs sse2 kernel");
  const Trajectory avx2 = RunFallingPile(2, PairKernel::kAvx2, &name);
  std::printf("PairKernel::kAvx2 ran as %s\n", name.c_str());
  dem_test::ExpectSameTrajectory(scalar, avx2, "scalar vs avx2 kernel (2 threads)");
  const Trajectory avx512 = RunFallingPile(1, PairKernel::kAvx512, &name);
  std::printf("PairKernel::kAvx512 ran as %s\n", name.c_str());
  dem_test::ExpectSameTrajectory(scalar, avx512, "scalar vs avx512 kernel");
}

}  // namespace
}  // namespace granular
