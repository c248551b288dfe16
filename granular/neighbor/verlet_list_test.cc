#include "granular/neighbor/verlet_list.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <set>
#include <utility>

#include "granular/common/rng.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

// The cell list must find exactly the pairs an O(N^2) minimum-image search finds, each once,
// with a transposed index that lists every pair once under its second member, in order.
void ExpectMatchesBruteForce(const PeriodicBox& box, const std::vector<Eigen::Vector3d>& positions,
                             const std::vector<double>& radii, double skin,
                             size_t min_expected_pairs, VerletList* out = nullptr) {
  const int n = static_cast<int>(positions.size());
  std::vector<uint8_t> pairable(n, 1);
  VerletList list;
  list.Build(positions, radii, pairable, box, skin);

  std::set<std::pair<int, int>> found;
  for (int i = 0; i < n; ++i) {
    for (int64_t p = list.row_begin(i); p < list.row_begin(i + 1); ++p) {
      const int j = list.second(p);
      EXPECT_GT(j, i);
      const Eigen::Vector3d separation = positions[i] - positions[j] - list.shift(p);
      EXPECT_LT(separation.norm(), radii[i] + radii[j] + skin);
      EXPECT_TRUE(found.emplace(i, j).second) << "pair listed twice";
      EXPECT_EQ(list.first_of(p), i);
      EXPECT_EQ(list.FindPair(i, j), p);
    }
  }
  std::set<std::pair<int, int>> expected;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const Eigen::Vector3d shift = box.MinimumImageShift(positions[i], positions[j]);
      if ((positions[i] - positions[j] - shift).norm() < radii[i] + radii[j] + skin) {
        expected.emplace(i, j);
      }
    }
  }
  EXPECT_EQ(found, expected);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (expected.count({i, j}) == 0) EXPECT_EQ(list.FindPair(i, j), -1);
    }
  }
  EXPECT_GT(expected.size(), min_expected_pairs);  // the fixture really has pairs of each kind

  int64_t seen = 0;
  for (int j = 0; j < n; ++j) {
    int64_t previous = -1;
    for (int64_t k = list.transposed_begin(j); k < list.transposed_begin(j + 1); ++k) {
      const int64_t pair = list.transposed_pair(k);
      EXPECT_EQ(list.second(pair), j);
      EXPECT_GT(pair, previous);
      previous = pair;
      ++seen;
    }
  }
  EXPECT_EQ(seen, list.pair_count());
  if (out != nullptr) *out = list;
}

// n spheres of radius 0.4-0.6 mm placed uniformly in a 10 x 8 x 12 mm box.
struct RandomBed {
  PeriodicBox box;
  std::vector<Eigen::Vector3d> positions;
  std::vector<double> radii;
};

RandomBed MakeRandomBed(uint64_t seed, int n, bool periodic_y) {
  RandomBed bed;
  bed.box.min = Eigen::Vector3d(0, 0, 0);
  bed.box.max = Eigen::Vector3d(10e-3, 8e-3, 12e-3);
  bed.box.periodic[0] = true;
  bed.box.periodic[1] = periodic_y;
  Rng rng(seed);
  bed.positions.resize(n);
  bed.radii.resize(n);
  for (int i = 0; i < n; ++i) {
    bed.positions[i] = Eigen::Vector3d(rng.Uniform(0, 10e-3), rng.Uniform(0, 8e-3),
                                       rng.Uniform(0, 12e-3));
    bed.radii[i] = rng.Uniform(0.4e-3, 0.6e-3);
  }
  return bed;
}

TEST(VerletListTest, MatchesBruteForceWithPeriodicImages) {
  const RandomBed bed = MakeRandomBed(1, 600, /*periodic_y=*/true);
  const PeriodicBox& box = bed.box;
  const std::vector<Eigen::Vector3d>& positions = bed.positions;
  const std::vector<double>& radii = bed.radii;
  VerletList list;
  ExpectMatchesBruteForce(box, positions, radii, 0.1e-3, 100, &list);
  // No particle is large (above twice the median radius): one grid sized by the largest.
  double max_radius = 0.0;
  for (double r : radii) max_radius = std::max(max_radius, r);
  EXPECT_EQ(list.cell_size(), 2.0 * max_radius + 0.1e-3);
}

// The rows are built by as many threads as OpenMP gives; the list must not depend on how many.
TEST(VerletListTest, ListIsTheSameForAnyThreadCount) {
  const int n = 1500;
  const RandomBed bed = MakeRandomBed(2, n, /*periodic_y=*/false);
  std::vector<uint8_t> pairable(n, 1);
  for (int i = 0; i < n; i += 7) pairable[i] = 0;  // some unpairable (glued) particles
  auto build = [&](int threads) {
    omp_set_num_threads(threads);
    VerletList list;
    list.Build(bed.positions, bed.radii, pairable, bed.box, 0.1e-3);
    std::vector<std::array<int64_t, 4>> pairs;
    for (int i = 0; i < n; ++i) {
      for (int64_t p = list.row_begin(i); p < list.row_begin(i + 1); ++p) {
        pairs.push_back({i, list.first_of(p), list.second(p),
                         static_cast<int64_t>(list.shift(p).x() * 1e9)});
      }
    }
    return pairs;
  };
  const auto one = build(1);
  EXPECT_GT(one.size(), 1000u);
  EXPECT_EQ(build(2), one);
  EXPECT_EQ(build(3), one);
  EXPECT_EQ(build(7), one);
}

// Large bodies among many small ones (frames of bounding radius ~7 mm in a membrane of 0.5 mm
// spheres): the small spheres get a grid of their own size, the large ones scan it over their
// reach. Same pairs as the brute force, with and without periodic axes (images of large-small
// pairs included), and the small grid's cells are the small spheres' size.
TEST(VerletListTest, LargeAmongSmallMatchesBruteForce) {
  for (const bool periodic : {false, true}) {
    PeriodicBox box;
    box.min = Eigen::Vector3d(0, 0, 0);
    box.max = Eigen::Vector3d(60e-3, 50e-3, 40e-3);
    box.periodic[0] = periodic;
    box.periodic[1] = periodic;
    Rng rng(periodic ? 3 : 2);
    std::vector<Eigen::Vector3d> positions;
    std::vector<double> radii;
    for (int i = 0; i < 3000; ++i) {
      positions.emplace_back(rng.Uniform(0, 60e-3), rng.Uniform(0, 50e-3), rng.Uniform(0, 40e-3));
      radii.push_back(rng.Uniform(0.45e-3, 0.55e-3));
      if (i % 100 == 7) radii.back() = rng.Uniform(5e-3, 7e-3);  // 30 large, spread in memory
    }
    // Large bodies at the periodic seams and corners.
    positions[7] = Eigen::Vector3d(0.5e-3, 25e-3, 20e-3);
    positions[107] = Eigen::Vector3d(59.8e-3, 49.7e-3, 20e-3);
    VerletList list;
    ExpectMatchesBruteForce(box, positions, radii, 0.1e-3, 800, &list);
    EXPECT_LT(list.cell_size(), 2.0 * 0.55e-3 + 0.1e-3 + 1e-12) << "periodic " << periodic;
  }
}

TEST(VerletListTest, RebuildTriggersAfterHalfSkin) {
  PeriodicBox box;
  box.max = Eigen::Vector3d(1, 1, 1);
  std::vector<Eigen::Vector3d> positions = {Eigen::Vector3d(0.5, 0.5, 0.5)};
  VerletList list;
  list.Build(positions, {0.01}, {1}, box, 0.02);
  positions[0].x() += 0.0099;
  EXPECT_FALSE(list.NeedsRebuild(positions));
  positions[0].x() += 0.0002;
  EXPECT_TRUE(list.NeedsRebuild(positions));
}

}  // namespace
}  // namespace granular

namespace granular {
namespace {

// A few millimetre beads in a 1 m box would need ~1e9 cells of the interaction size; the grid
// must coarsen instead of exhausting memory, and still find the touching pair.
TEST(VerletListTest, SparseBedInHugeBoxStaysBounded) {
  PeriodicBox box;
  box.max = Eigen::Vector3d(1.0, 1.0, 1.0);
  std::vector<Eigen::Vector3d> positions = {Eigen::Vector3d(0.5, 0.5, 0.5),
                                            Eigen::Vector3d(0.5019, 0.5, 0.5),
                                            Eigen::Vector3d(0.1, 0.9, 0.3)};
  VerletList list;
  list.Build(positions, {1e-3, 1e-3, 1e-3}, {1, 1, 1}, box, 1e-4);
  ASSERT_EQ(list.pair_count(), 1);
  EXPECT_EQ(list.second(0), 1);
}

}  // namespace
}  // namespace granular
