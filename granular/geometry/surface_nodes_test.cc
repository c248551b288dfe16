#include "granular/geometry/surface_nodes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "granular/common/constants.h"
#include "granular/geometry/level_set.h"
#include "granular/geometry/shape_sources.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

constexpr double kRadius = 1e-3;  // [m]

LevelSet SampleSource(const ShapeSource& source, double spacing) {
  const GridSpec grid =
      AlignedGridCovering(source.dimension, source.bounds_min, source.bounds_max, spacing, 2);
  auto ls = LevelSet::Sample(source.dimension, grid.origin, spacing, grid.counts,
                             source.signed_distance);
  EXPECT_TRUE(ls.ok()) << ls.status();
  return *std::move(ls);
}

// Nodes lie on the interpolated zero level; the interpolant is within 3h²/(8R) (2D: 2h²/(8R))
// of the true circle, so |x| = R to that tolerance. Arc-length spacing is uniform up to the
// Newton projection's sideways shift (O(h²) as well), so neighbour gaps agree to a few percent.
TEST(SurfaceNodesTest, DiskContourNodesAreEvenlySpacedOnTheCircle) {
  const double spacing = kRadius / 10;
  const LevelSet ls = SampleSource(*Disk(kRadius), spacing);
  constexpr int kNodes = 50;
  auto nodes = ContourNodes2d(ls, kNodes);
  ASSERT_TRUE(nodes.ok()) << nodes.status();
  ASSERT_EQ(nodes->size(), kNodes);
  const double radial_tolerance = 2.0 * spacing * spacing / (8.0 * kRadius);
  double total = 0.0;
  const double expected_gap = 2.0 * std::sin(kPi / kNodes) * kRadius;  // chord
  for (int i = 0; i < kNodes; ++i) {
    EXPECT_NEAR(nodes->positions[i].norm(), kRadius, radial_tolerance);
    EXPECT_NEAR(ls.Value(nodes->positions[i]), 0.0, 1e-9 * spacing);
    const double gap = (nodes->positions[(i + 1) % kNodes] - nodes->positions[i]).norm();
    EXPECT_NEAR(gap / expected_gap, 1.0, 0.03) << i;
    total += nodes->areas[i];
  }
  // Arc length of the marching-squares polygon: chords of the curve, O(h²) short of 2πR.
  EXPECT_NEAR(total / (2 * kPi * kRadius), 1.0, 0.01);
  EXPECT_FALSE(ContourNodes2d(ls, 2).ok());
}

TEST(SurfaceNodesTest, SphereRayNodesAndAreaShares) {
  const double spacing = kRadius / 8;
  const LevelSet ls = SampleSource(*Sphere(kRadius), spacing);
  constexpr int kNodes = 102;
  auto nodes = RayNodes3d(ls, kNodes, Eigen::Vector3d::Zero());
  ASSERT_TRUE(nodes.ok()) << nodes.status();
  ASSERT_EQ(nodes->size(), kNodes);
  const double radial_tolerance = 3.0 * spacing * spacing / (8.0 * kRadius);
  double total = 0.0, smallest = 1e300, largest = 0.0;
  for (int i = 0; i < kNodes; ++i) {
    EXPECT_NEAR(nodes->positions[i].norm(), kRadius, radial_tolerance);
    total += nodes->areas[i];
    smallest = std::min(smallest, nodes->areas[i]);
    largest = std::max(largest, nodes->areas[i]);
  }
  // Shares sum to the delta-integrated area (O(h²) of 4πR², see mass_properties_test) and
  // Fibonacci Voronoi cells are nearly equal (within ±30 % of the mean, incl. grid noise).
  EXPECT_NEAR(total / (4 * kPi * kRadius * kRadius), 1.0, 0.3 / 64.0 + 1e-3);
  const double mean = total / kNodes;
  EXPECT_GT(smallest, 0.7 * mean);
  EXPECT_LT(largest, 1.3 * mean);
}

TEST(SurfaceNodesTest, FarthestPointNodesCoverASphereUniformly) {
  const double spacing = kRadius / 8;
  const LevelSet ls = SampleSource(*Sphere(kRadius), spacing);
  constexpr int kNodes = 100;
  auto nodes = FarthestPointNodes3d(ls, kNodes);
  ASSERT_TRUE(nodes.ok()) << nodes.status();
  // Farthest-point sampling: every node's nearest neighbour is at least half the ideal spacing
  // sqrt(4πR²/N) (a packing argument: FPS is a 2-approximation of the best covering).
  const double ideal = std::sqrt(4 * kPi * kRadius * kRadius / kNodes);
  for (int i = 0; i < kNodes; ++i) {
    EXPECT_NEAR(ls.Value(nodes->positions[i]), 0.0, 1e-9 * spacing);
    double nearest = 1e300;
    for (int j = 0; j < kNodes; ++j) {
      if (j != i) nearest = std::min(nearest, (nodes->positions[j] - nodes->positions[i]).norm());
    }
    EXPECT_GT(nearest, 0.5 * ideal) << i;
  }
}

// A square ring of bars is not star-shaped about its centre (the centre is outside): RayNodes3d
// refuses it, FarthestPointNodes3d handles it.
TEST(SurfaceNodesTest, RingNeedsFarthestPointSampling) {
  const double a = 2e-3, r = 0.4e-3;
  std::vector<Bar> bars;
  const Eigen::Vector3d corners[4] = {{-a, -a, 0}, {a, -a, 0}, {a, a, 0}, {-a, a, 0}};
  for (int i = 0; i < 4; ++i) bars.push_back(Bar{corners[i], corners[(i + 1) % 4], r});
  const LevelSet ls = SampleSource(*BarUnion("ring", bars), 0.2e-3);
  EXPECT_FALSE(RayNodes3d(ls, 50, Eigen::Vector3d::Zero()).ok());
  auto nodes = FarthestPointNodes3d(ls, 200);
  ASSERT_TRUE(nodes.ok()) << nodes.status();
  double total = 0.0;
  for (size_t i = 0; i < nodes->size(); ++i) total += nodes->areas[i];
  // The ring's area: 4 cylinders of length 2a minus... ≈ 4 · 2πr · 2a (the corner pieces
  // replace the missing cylinder ends, to within ~r/a = 20 %).
  EXPECT_NEAR(total / (4 * 2 * kPi * r * 2 * a), 1.0, 0.2);
}

}  // namespace
}  // namespace granular
