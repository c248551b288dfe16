// Determinism and restart with LS bodies: the engine's thread-count independence (dem_system.h)
// and bit-identical checkpoint restart must survive the LS contact paths (LS-LS, LS-disk and
// LS-wall records with per-node histories). 2D, so the run is cheap: a 48 x 48 lattice of disks
// and LS grains (a superellipse and a polygon; one in three bodies is a disk) with random
// velocities in a closed box under gravity: 2304 bodies span many force blocks, so pairs that
// cross a block boundary (ComputeForces phase 1) include LS pairs. Turning off the node lists of
// LS detection (LevelSetNodeCache) must not change a bit either. Exact comparison (memcmp):
// there is no tolerance to justify.
#include <omp.h>

#include <cstring>
#include <vector>

#include "granular/common/rng.h"
#include "granular/geometry/shape_sources.h"
#include "granular/sim/checkpoint.h"
#include "granular/sim/dem_system.h"
#include "gtest/gtest.h"
#include "tests/dem/dem_test_util.h"
#include "tests/lsdem/lsdem_test_util.h"

namespace granular {
namespace {

constexpr double kRadius = 1e-3;    // disks and the grains' scale [m]
constexpr double kDensity = 2500.0;
constexpr double kThickness = 1e-3;
constexpr int kSide = 48;
constexpr int kSteps = 300;

struct Setup {
  SystemSettings settings;
  Particles particles;
  std::vector<WallEntry> walls;
  PairTable pairs;
  ShapeTable table;
};

Setup MakeSetup(LevelSetContactRule rule, int threads, bool node_cache) {
  Setup setup;
  setup.table = lsdem_test::MakeTable(
      {lsdem_test::MakeShape(Superellipse(Eigen::Vector2d(1.0e-3, 0.7e-3), 4.0), 0.1e-3, 24),
       lsdem_test::MakeShape(Polygon({{-0.9e-3, -0.8e-3}, {1.0e-3, -0.6e-3}, {0.7e-3, 0.9e-3},
                                      {-0.8e-3, 0.7e-3}}),
                             0.1e-3, 24)});
  const double spacing = 2.3 * kRadius;
  const double half = 0.5 * kSide * spacing + kRadius;
  Rng rng(20240611);
  int64_t id = 1;
  for (int j = 0; j < kSide; ++j) {
    for (int i = 0; i < kSide; ++i) {
      const Eigen::Vector3d x(-half + kRadius + (i + 0.5) * spacing,
                              -half + kRadius + (j + 0.5) * spacing, 0.0);
      const int kind = (i + 2 * j) % 3;  // 0: disk, 1, 2: grains
      if (kind == 0) {
        const double mass = kDensity * dem_test::kPiValue * kRadius * kRadius * kThickness;
        setup.particles.Add(id++, x, kRadius, mass, dem_test::kDiskInertiaFactor, 0,
                            Particles::kFree);
      } else {
        lsdem_test::AddBody(*setup.table, kind - 1, id++, x,
                            Eigen::Quaterniond(Eigen::AngleAxisd(rng.Uniform(0.0, 6.28),
                                                                 Eigen::Vector3d::UnitZ())),
                            kDensity, &setup.particles, kThickness);
      }
      setup.particles.velocity.back() =
          Eigen::Vector3d(rng.Uniform(-0.2, 0.2), rng.Uniform(-0.2, 0.2), 0.0);
      setup.particles.angular_velocity.back() = Eigen::Vector3d(0.0, 0.0, rng.Uniform(-50, 50));
    }
  }
  const double mass = kDensity * dem_test::kPiValue * kRadius * kRadius * kThickness;
  const double stiffness = 2000.0;
  PairParameters params = dem_test::RestitutionContact(stiffness, 0.5);
  params.tangential_stiffness = 0.5 * stiffness;
  params.sliding_friction = 0.4;
  setup.pairs = dem_test::UniformPairTable(1, params);
  setup.settings.dimension = 2;
  setup.settings.gravity = Eigen::Vector3d(0.0, -9.81, 0.0);
  setup.settings.box = dem_test::OpenBox(half + 2.0 * kRadius);
  setup.settings.time_step = dem_test::kPiValue * std::sqrt(0.5 * mass / stiffness) / 40.0;
  setup.settings.neighbor_skin = 0.2 * kRadius;
  setup.settings.threads = threads;
  setup.settings.level_set_contact.options.rule = rule;
  if (!node_cache) setup.settings.level_set_contact.options.node_cache_margin_fraction = 0.0;
  for (int axis = 0; axis < 2; ++axis) {
    for (double sign : {-1.0, 1.0}) {
      const Eigen::Vector3d normal = -sign * Eigen::Vector3d::Unit(axis);
      setup.walls.push_back(dem_test::PlaneWall("wall", -normal * half, normal, 0));
    }
  }
  return setup;
}

struct Result {
  std::vector<Eigen::Vector3d> positions, velocities, angular_velocities;
  std::vector<Eigen::Quaterniond> orientations;
  int64_t contacts = 0;
  size_t contact_points = 0;
};

Result Finish(DemSystem& system) {
  Result result;
  const Snapshot snapshot = system.MakeSnapshot(true);
  result.positions = snapshot.particles.positions;
  result.velocities = snapshot.particles.velocities;
  result.angular_velocities = snapshot.particles.angular_velocities;
  result.orientations = snapshot.particles.orientations;
  result.contact_points = snapshot.contacts.first_ids.size();
  return result;
}

// `checkpoint_step` > 0: save there (through the checkpoint byte format), restore into a fresh
// system and continue. `node_cache`: LS detection may reuse its node lists (cost only).
Result RunPile(LevelSetContactRule rule, int threads, int checkpoint_step = 0,
               bool node_cache = true) {
  Setup setup = MakeSetup(rule, threads, node_cache);
  auto system = std::make_unique<DemSystem>(setup.settings, setup.particles, setup.walls,
                                            setup.pairs, setup.table);
  EXPECT_EQ(omp_get_max_threads(), threads);
  system->Initialize();
  int64_t contacts = 0;
  for (int step = 1; step <= kSteps; ++step) {
    const bool at_checkpoint = step == checkpoint_step;
    const absl::Status status = system->Step(/*force_rebuild=*/at_checkpoint);
    EXPECT_TRUE(status.ok()) << status;
    contacts += system->ContactCount();
    if (at_checkpoint) {
      ByteWriter writer;
      PutSystemState(system->Save(), writer);
      ByteReader reader(writer.bytes());
      SystemState state;
      EXPECT_TRUE(GetSystemState(reader, state));
      EXPECT_FALSE(state.level_set_pair_records.empty());
      system = std::make_unique<DemSystem>(setup.settings, setup.particles, setup.walls,
                                           setup.pairs, setup.table);
      system->Restore(state);
    }
  }
  Result result = Finish(*system);
  result.contacts = contacts;
  return result;
}

using dem_test::SameBits;

void ExpectIdentical(const Result& a, const Result& b, const char* what) {
  EXPECT_TRUE(SameBits(a.positions, b.positions)) << what << ": positions differ";
  EXPECT_TRUE(SameBits(a.velocities, b.velocities)) << what << ": velocities differ";
  EXPECT_TRUE(SameBits(a.angular_velocities, b.angular_velocities)) << what;
  EXPECT_TRUE(SameBits(a.orientations, b.orientations)) << what << ": orientations differ";
  EXPECT_EQ(a.contacts, b.contacts) << what;
  EXPECT_EQ(a.contact_points, b.contact_points) << what;
}

TEST(LevelSetDeterminismTest, ThreadCountAndRestartInvariant) {
  for (LevelSetContactRule rule :
       {LevelSetContactRule::kSumOverNodes, LevelSetContactRule::kMaxPenetration}) {
    const Result one = RunPile(rule, 1);
    EXPECT_GT(one.contacts, 1000);  // the run does exercise contacts
    const Result two = RunPile(rule, 2);
    ExpectIdentical(one, two, "1 vs 2 threads");
    const Result restarted = RunPile(rule, 2, kSteps / 2);
    ExpectIdentical(one, restarted, "uninterrupted vs restarted");
    const Result full_searches = RunPile(rule, 1, 0, /*node_cache=*/false);
    ExpectIdentical(one, full_searches, "node lists on vs off");
  }
}

}  // namespace
}  // namespace granular
