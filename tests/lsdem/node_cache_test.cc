// The per-pair and per-wall node lists of LS contact detection (LevelSetNodeCache in
// granular/contact/level_set_contact.h) are a cost device: a 3D pile of superellipsoids run with
// them and without them, and with them on 1 and 2 threads, must end in the same bits, while the
// lists are reused on most steps. From free fall into the impacts of a forming pile, so the lists
// are built, reused, invalidated by travel and dropped at neighbour-list rebuilds. Exact
// comparison (memcmp): there is no tolerance to justify.
#include <cstring>
#include <vector>

#include "granular/sim/build_system.h"
#include "granular/sim/study_config.h"
#include "gtest/gtest.h"
#include "tests/dem/dem_test_util.h"

namespace granular {
namespace {

constexpr int kSteps = 10000;  // free fall from <= 9 mm lasts ~6300 steps

struct Result {
  Snapshot snapshot;
  int64_t pair_contacts = 0;
  int64_t wall_contacts = 0;
};

Result RunPile(bool node_cache, int threads) {
  auto study = LoadStudy("tests/configs/lsdem_node_cache_pile.pbtxt");
  EXPECT_TRUE(study.ok()) << study.status();
  study->mutable_level_set_contact()->set_disable_node_cache(!node_cache);
  auto built = BuildSystem(*study, "tests/configs", threads);
  EXPECT_TRUE(built.ok()) << built.status();
  DemSystem& system = *built->system;
  system.Initialize();
  for (int step = 0; step < kSteps; ++step) {
    const absl::Status status = system.Step();
    EXPECT_TRUE(status.ok()) << status;
  }
  Result result;
  result.snapshot = system.MakeSnapshot(/*with_contacts=*/true);
  for (size_t c = 0; c < result.snapshot.contacts.size(); ++c) {
    (result.snapshot.contacts.wall_indices[c] < 0 ? result.pair_contacts
                                                   : result.wall_contacts) += 1;
  }
  return result;
}

void ExpectIdentical(const Result& a, const Result& b, const char* what) {
  using dem_test::SameBits;
  EXPECT_TRUE(SameBits(a.snapshot.particles.positions, b.snapshot.particles.positions)) << what;
  EXPECT_TRUE(SameBits(a.snapshot.particles.velocities, b.snapshot.particles.velocities)) << what;
  EXPECT_TRUE(SameBits(a.snapshot.particles.angular_velocities,
                       b.snapshot.particles.angular_velocities))
      << what;
  EXPECT_TRUE(SameBits(a.snapshot.particles.orientations, b.snapshot.particles.orientations))
      << what;
  EXPECT_EQ(a.pair_contacts, b.pair_contacts) << what;
  EXPECT_EQ(a.wall_contacts, b.wall_contacts) << what;
}

TEST(LevelSetNodeCacheTest, PileEndsInTheSameBitsWithAndWithoutNodeLists) {
  const Result cached = RunPile(/*node_cache=*/true, 1);
  // The pile is forming: bodies press on each other and on the floor.
  EXPECT_GT(cached.pair_contacts, 10);
  EXPECT_GT(cached.wall_contacts, 10);
  ExpectIdentical(cached, RunPile(/*node_cache=*/false, 1), "node lists on vs off");
  ExpectIdentical(cached, RunPile(/*node_cache=*/true, 2), "1 vs 2 threads");
}

}  // namespace
}  // namespace granular
