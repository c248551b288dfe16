#include "granular/contact/level_set_contact.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <utility>
#include <vector>

#include "granular/common/constants.h"
#include "granular/geometry/level_set_shape.h"
#include "granular/geometry/shape_sources.h"
#include "Eigen/Geometry"
#include "gtest/gtest.h"

namespace granular {
namespace {

constexpr double kRadius = 1e-3;            // [m]
constexpr double kSpacing = kRadius / 16;   // h [m]
constexpr double kOverlap = 0.1 * kRadius;  // δ [m]
// Each level set's trilinear value error is below 3h²/(8R) (level_set_test); a node sits on its
// own interpolated surface and is probed in the other's, so d = δ to within twice that.
constexpr double kOverlapTolerance = 2.0 * 3.0 * kSpacing * kSpacing / (8.0 * kRadius);
// The interpolant's gradient has a first-order direction error below h/R (level_set_test).
constexpr double kNormalTolerance = kSpacing / kRadius;

LevelSetShape SphereShape(int nodes, double spacing = kSpacing) {
  LevelSetShapeOptions options;
  options.grid_spacing = spacing;
  options.num_surface_nodes = nodes;
  auto shape = BuildLevelSetShape(*Sphere(kRadius), options);
  EXPECT_TRUE(shape.ok()) << shape.status();
  return *std::move(shape);
}

// ∫ d dA over the part of one sphere's surface inside the other, d = R − |x − c₂|, centre
// distance D: with s = |x − c₂|, dA = 2π R s ds / D, so the integral is
// (2π R / D) [R s²/2 − s³/3] from s = D − R to R. Both surfaces sample it, and the area rule
// halves each share, so Σ A_z d_z over both directions tends to this value.
double CapIntegral(double distance) {
  auto f = [](double s) { return kRadius * s * s / 2.0 - s * s * s / 3.0; };
  return 2.0 * kPi * kRadius / distance * (f(kRadius) - f(distance - kRadius));
}

struct Configuration {
  Pose first, second;
  Eigen::Vector3d axis;  // unit, from first towards second
};

// The second sphere sits along the direction of the first's node 0, so with the max rule a node
// is exactly where the overlap is deepest.
Configuration Overlapping(const LevelSetShape& shape, double overlap) {
  Configuration c;
  c.axis = shape.surface_nodes.positions[0].normalized();
  c.second.position_W = (2.0 * kRadius - overlap) * c.axis;
  return c;
}

TEST(LevelSetContactTest, MaxPenetrationRecoversOverlapAndNormal) {
  const LevelSetShape shape = SphereShape(400);
  const Configuration c = Overlapping(shape, kOverlap);
  std::vector<LevelSetContactPoint> points;
  LevelSetContactOptions options;
  options.rule = LevelSetContactRule::kMaxPenetration;
  ASSERT_EQ(DetectLevelSetContact(shape, c.first, shape, c.second, options, &points), 1);
  const LevelSetContactPoint& p = points[0];
  EXPECT_NEAR(p.overlap, kOverlap, kOverlapTolerance);
  // Normal from second towards first: −axis.
  EXPECT_LT((p.normal_W + c.axis).norm(), kNormalTolerance);
  // Mid-overlap point on the centre line at R − δ/2.
  EXPECT_LT((p.point_W - (kRadius - 0.5 * kOverlap) * c.axis).norm(), kOverlapTolerance + kSpacing * kNormalTolerance);
  EXPECT_EQ(p.key, LevelSetContactKey(0, 0));
}

TEST(LevelSetContactTest, SumOverNodesReturnsEveryPenetratingNode) {
  const LevelSetShape shape = SphereShape(400);
  const Configuration c = Overlapping(shape, kOverlap);
  std::vector<LevelSetContactPoint> points;
  LevelSetContactOptions options;
  options.rule = LevelSetContactRule::kSumOverNodes;
  const int count = DetectLevelSetContact(shape, c.first, shape, c.second, options, &points);
  // Each cap (area ≈ π R δ) holds ≈ N δ/(4R) = 10 of the N = 400 nodes per sphere.
  EXPECT_GT(count, 10);
  double deepest = 0.0;
  Eigen::Vector3d resultant = Eigen::Vector3d::Zero();
  std::set<uint64_t> keys;
  for (const LevelSetContactPoint& p : points) {
    EXPECT_GT(p.overlap, 0.0);
    EXPECT_LT(p.overlap, kOverlap + kOverlapTolerance);
    deepest = std::max(deepest, p.overlap);
    resultant += p.overlap * p.normal_W;  // eq. 2.5 with k_n = 1
    keys.insert(p.key);
  }
  EXPECT_EQ(keys.size(), points.size());  // stable, distinct per node
  EXPECT_NEAR(deepest, kOverlap, kOverlapTolerance);
  // The resultant of eq. 2.5 points along the centre line; node placement is not symmetric
  // about it, so allow the angle subtended by one node spacing at the cap edge (~0.15 rad).
  EXPECT_LT((resultant.normalized() + c.axis).norm(), 0.15);
}

// Appendix A: at fixed δ the per-node sum grows with the node count (mesh dependence), the max
// rule does not, and the area-weighted sum converges to the cap integral. Measured (δ = 0.1 R,
// h = R/16), N = 100 / 400 / 1600:
//   Σ d_z        2.23e-4, 9.53e-4, 3.85e-3 m   (∝ N: the mesh dependence of eq. 2.5)
//   max d_z      0.86 δ, 0.94 δ, 0.97 δ        (→ δ as the node spacing shrinks)
//   Σ A_z d_z    −9.4 %, −4.2 %, −1.9 % of the cap integral: first order in the node spacing.
TEST(LevelSetContactTest, RulesUnderNodeRefinement) {
  std::vector<double> sums, maxima, area_errors;
  for (int nodes : {100, 400, 1600}) {
    const LevelSetShape shape = SphereShape(nodes);
    // Put the second sphere on a fixed axis (not on a node) so refinement is fair to all rules.
    Configuration c;
    c.axis = Eigen::Vector3d(1, 2, 3).normalized();
    c.second.position_W = (2.0 * kRadius - kOverlap) * c.axis;
    std::vector<LevelSetContactPoint> points;
    LevelSetContactOptions options;
    options.rule = LevelSetContactRule::kSumOverNodes;
    DetectLevelSetContact(shape, c.first, shape, c.second, options, &points);
    double sum = 0.0;
    for (const auto& p : points) sum += p.overlap;
    options.rule = LevelSetContactRule::kMaxPenetration;
    DetectLevelSetContact(shape, c.first, shape, c.second, options, &points);
    const double maximum = points.empty() ? 0.0 : points[0].overlap;
    options.rule = LevelSetContactRule::kAreaWeighted;
    DetectLevelSetContact(shape, c.first, shape, c.second, options, &points);
    double weighted = 0.0;
    for (const auto& p : points) weighted += p.area * p.overlap;
    const double exact = CapIntegral(2.0 * kRadius - kOverlap);
    std::printf("N = %d: sum d = %.3e, max d = %.3e, sum A d = %.4e (cap %.4e, rel %.3f)\n",
                nodes, sum, maximum, weighted, exact, weighted / exact - 1.0);
    sums.push_back(sum);
    maxima.push_back(maximum);
    area_errors.push_back(std::abs(weighted / exact - 1.0));
  }
  // Sum rule: proportional to N (×4 per refinement, ±30 % for which nodes fall in the cap).
  EXPECT_NEAR(sums[2] / sums[1], 4.0, 1.2);
  // Max rule: d ≤ δ, approaching δ as the node spacing shrinks (deficit ≲ R α², α = half the
  // angular spacing ≈ sqrt(π/N)); at N = 1600 within 0.002 R + grid tolerance.
  for (size_t i = 0; i < maxima.size(); ++i) EXPECT_LT(maxima[i], kOverlap + kOverlapTolerance);
  EXPECT_NEAR(maxima[2], kOverlap, kPi / 1600 * kRadius + kOverlapTolerance);
  // Area rule: converges; at N = 1600 (≈ 40 nodes per cap) within 10 %.
  EXPECT_LT(area_errors[2], 0.1);
  EXPECT_LT(area_errors[1], area_errors[0]);
  EXPECT_LT(area_errors[2], area_errors[1]);
}

TEST(LevelSetContactTest, EarlyRejectionBeyondBoundingSpheres) {
  const LevelSetShape shape = SphereShape(100, kRadius / 8);
  Pose first, second;
  second.position_W = Eigen::Vector3d(0, 0, 2.0 * shape.bounding_radius + 1e-9);
  EXPECT_FALSE(BoundingSpheresOverlap(shape, first, shape, second));
  std::vector<LevelSetContactPoint> points(3);
  EXPECT_EQ(DetectLevelSetContact(shape, first, shape, second, {}, &points), 0);
  EXPECT_TRUE(points.empty());
  // Inside the bounding spheres but separated by a gap: no point either.
  second.position_W = Eigen::Vector3d(0, 0, 2.0 * kRadius + 0.5 * (2.0 * shape.bounding_radius - 2.0 * kRadius));
  EXPECT_TRUE(BoundingSpheresOverlap(shape, first, shape, second));
  EXPECT_EQ(DetectLevelSetContact(shape, first, shape, second, {}, &points), 0);
}

// Rotating the whole configuration rotates the answer: the level sets are probed at the same
// body-frame points, so overlaps agree to rounding.
TEST(LevelSetContactTest, ResultIsFrameIndifferent) {
  const LevelSetShape shape = SphereShape(200, kRadius / 8);
  const Configuration c = Overlapping(shape, kOverlap);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -1, 0.2).normalized()));
  Pose first = c.first, second = c.second;
  first.orientation_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  second.orientation_WB = Eigen::Quaterniond(Eigen::AngleAxisd(-0.8, Eigen::Vector3d::UnitX()));
  Pose first_rotated{q * first.position_W, q * first.orientation_WB};
  Pose second_rotated{q * second.position_W, q * second.orientation_WB};
  LevelSetContactOptions options;
  options.rule = LevelSetContactRule::kSumOverNodes;
  std::vector<LevelSetContactPoint> a, b;
  DetectLevelSetContact(shape, first, shape, second, options, &a);
  DetectLevelSetContact(shape, first_rotated, shape, second_rotated, options, &b);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].key, b[i].key);
    EXPECT_NEAR(a[i].overlap, b[i].overlap, 1e-12 * kOverlap);
    EXPECT_LT((q * a[i].normal_W - b[i].normal_W).norm(), 1e-12);
    EXPECT_LT((q * a[i].point_W - b[i].point_W).norm(), 1e-15);
  }
}

// 2D: two disks overlapping by δ along a node direction, max rule.
TEST(LevelSetContactTest, DisksInTwoDimensions) {
  LevelSetShapeOptions options;
  options.grid_spacing = kRadius / 16;
  options.num_surface_nodes = 60;
  auto disk = BuildLevelSetShape(*Disk(kRadius), options);
  ASSERT_TRUE(disk.ok()) << disk.status();
  const Eigen::Vector3d axis = disk->surface_nodes.positions[0].normalized();
  Pose first, second;
  second.position_W = (2.0 * kRadius - kOverlap) * axis;
  second.orientation_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  std::vector<LevelSetContactPoint> points;
  ASSERT_EQ(DetectLevelSetContact(*disk, first, *disk, second, {}, &points), 1);
  // Bilinear error bound 2h²/(8R) per level set.
  EXPECT_NEAR(points[0].overlap, kOverlap, 2.0 * 2.0 * kSpacing * kSpacing / (8.0 * kRadius));
  EXPECT_LT((points[0].normal_W + axis).norm(), kNormalTolerance);
  EXPECT_EQ(points[0].normal_W.z(), 0.0);
}

// The early rejections (reach boxes, node clusters, gradient only where φ < 0) must not change
// the result: every rule gives the points of a plain loop over all nodes of both bodies, for
// elongated superellipsoids and for an octahedral frame (non-convex, bars) in random poses.
std::vector<LevelSetContactPoint> PlainNodeLoop(const LevelSetShape& first, const Pose& pose_first,
                                                const LevelSetShape& second,
                                                const Pose& pose_second) {
  std::vector<LevelSetContactPoint> points;
  for (int direction = 0; direction < 2; ++direction) {
    const LevelSetShape& master = direction == 0 ? first : second;
    const LevelSetShape& slave = direction == 0 ? second : first;
    const Pose& pm = direction == 0 ? pose_first : pose_second;
    const Pose& ps = direction == 0 ? pose_second : pose_first;
    for (size_t z = 0; z < master.surface_nodes.size(); ++z) {
      const Eigen::Vector3d x_W = pm.position_W + pm.orientation_WB * master.surface_nodes.positions[z];
      const Eigen::Vector3d x_S = ps.orientation_WB.inverse() * (x_W - ps.position_W);
      const double phi = slave.level_set.Value(x_S);
      if (!(phi < 0.0)) continue;
      LevelSetContactPoint point;
      point.overlap = -phi;
      point.key = LevelSetContactKey(direction, static_cast<int>(z));
      points.push_back(point);
    }
  }
  return points;
}

void ExpectSameAsPlainLoop(const LevelSetShape& shape, double spread, uint32_t seed) {
  std::srand(seed);
  auto uniform = [] { return static_cast<double>(std::rand()) / RAND_MAX; };
  int touching = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Pose a, b;
    a.orientation_WB = Eigen::Quaterniond::UnitRandom();
    b.orientation_WB = Eigen::Quaterniond::UnitRandom();
    b.position_W = spread * Eigen::Vector3d(uniform() - 0.5, uniform() - 0.5, uniform() - 0.5);
    std::vector<LevelSetContactPoint> points;
    LevelSetContactOptions options;
    options.rule = LevelSetContactRule::kSumOverNodes;
    DetectLevelSetContact(shape, a, shape, b, options, &points);
    const std::vector<LevelSetContactPoint> expected = PlainNodeLoop(shape, a, shape, b);
    ASSERT_EQ(points.size(), expected.size()) << "trial " << trial;
    for (size_t p = 0; p < points.size(); ++p) {
      EXPECT_EQ(points[p].key, expected[p].key);
      // Same interpolant; the plain loop maps nodes by quaternions instead of matrices.
      EXPECT_NEAR(points[p].overlap, expected[p].overlap, 1e-12 * shape.bounding_radius);
    }
    touching += !points.empty();
  }
  EXPECT_GT(touching, 30);  // the poses exercise contacts, not only rejections
}

// The YADE benchmark's superellipsoid (elongated, 102 nodes) and an octahedral frame (bars,
// non-convex, 600 nodes).
LevelSetShape ElongatedSuperellipsoid() {
  LevelSetShapeOptions options;
  options.grid_spacing = 0.05e-3;
  options.num_surface_nodes = 102;
  auto shape = BuildLevelSetShape(
      *Superellipsoid(Eigen::Vector3d(0.70e-3, 0.55e-3, 0.45e-3), 0.5, 0.5), options);
  EXPECT_TRUE(shape.ok()) << shape.status();
  return *std::move(shape);
}

LevelSetShape OctahedralBarFrame() {
  LevelSetShapeOptions options;
  options.grid_spacing = 0.5e-3;
  options.num_surface_nodes = 600;
  std::vector<Bar> bars;
  const double a = 5e-3;
  const Eigen::Vector3d v[6] = {{a, 0, 0}, {-a, 0, 0}, {0, a, 0}, {0, -a, 0}, {0, 0, a}, {0, 0, -a}};
  for (int i = 0; i < 6; ++i)
    for (int j = i + 1; j < 6; ++j)
      if ((v[i] + v[j]).norm() > 1e-9) bars.push_back({v[i], v[j], 0.6e-3});
  auto shape = BuildLevelSetShape(*BarUnion("frame", bars), options);
  EXPECT_TRUE(shape.ok()) << shape.status();
  return *std::move(shape);
}

TEST(LevelSetContactTest, EarlyRejectionKeepsEveryPenetratingNodeOfSuperellipsoids) {
  ExpectSameAsPlainLoop(ElongatedSuperellipsoid(), 2.2e-3, 1);
}

TEST(LevelSetContactTest, EarlyRejectionKeepsEveryPenetratingNodeOfFrames) {
  ExpectSameAsPlainLoop(OctahedralBarFrame(), 14e-3, 2);
}

// The per-pair node lists (LevelSetNodeCache) must change nothing but the cost: along random
// walks of two bodies near contact (small steps, turns, and now and then a jump), every step's
// points equal the full search's bit for bit, for every rule, while most steps reuse the lists.
void ExpectCacheChangesNothing(const LevelSetShape& shape, double spread, double step,
                               uint32_t seed) {
  std::srand(seed);
  auto uniform = [] { return static_cast<double>(std::rand()) / RAND_MAX - 0.5; };
  auto random_vector = [&] { return Eigen::Vector3d(uniform(), uniform(), uniform()); };
  for (const LevelSetContactRule rule :
       {LevelSetContactRule::kMaxPenetration, LevelSetContactRule::kSumOverNodes,
        LevelSetContactRule::kAreaWeighted}) {
    LevelSetContactOptions options;
    options.rule = rule;
    LevelSetContactOptions plain = options;
    plain.node_cache_margin_fraction = 0.0;
    int64_t steps = 0, touching = 0, builds = 0;
    for (int walk = 0; walk < 20; ++walk) {
      LevelSetNodeCache cache;
      Pose a, b;
      a.orientation_WB = Eigen::Quaterniond::UnitRandom();
      b.orientation_WB = Eigen::Quaterniond::UnitRandom();
      b.position_W = spread * random_vector();
      for (int k = 0; k < 200; ++k, ++steps) {
        const bool jump = std::rand() % 50 == 0;
        const double size = jump ? 20.0 * step : step;
        b.position_W += size * random_vector();
        a.position_W += 0.5 * size * random_vector();
        const Eigen::Vector3d turn = (size / shape.bounding_radius) * random_vector();
        b.orientation_WB =
            (Eigen::Quaterniond(Eigen::AngleAxisd(turn.norm(), turn.normalized())) *
             b.orientation_WB).normalized();
        std::vector<LevelSetContactPoint> cached, full;
        DetectLevelSetContact(shape, a, shape, b, options, &cached, &cache);
        DetectLevelSetContact(shape, a, shape, b, plain, &full);
        ASSERT_EQ(cached.size(), full.size()) << "walk " << walk << " step " << k;
        for (size_t p = 0; p < cached.size(); ++p) {
          ASSERT_EQ(cached[p].key, full[p].key);
          ASSERT_EQ(cached[p].overlap, full[p].overlap);
          ASSERT_EQ(cached[p].point_W, full[p].point_W);
          ASSERT_EQ(cached[p].normal_W, full[p].normal_W);
          ASSERT_EQ(cached[p].area, full[p].area);
        }
        touching += !full.empty();
      }
      builds += cache.builds;
    }
    EXPECT_GT(touching, steps / 5) << "the walks must spend time in contact";
    // Reuse: far fewer full searches than steps (each walk needs at least one).
    EXPECT_LT(builds, steps / 3);
  }
}

TEST(LevelSetContactTest, NodeCacheChangesNothingForSuperellipsoids) {
  ExpectCacheChangesNothing(ElongatedSuperellipsoid(), 1.6e-3, 2e-6, 3);
}

TEST(LevelSetContactTest, NodeCacheChangesNothingForFrames) {
  ExpectCacheChangesNothing(OctahedralBarFrame(), 10e-3, 20e-6, 4);
}

// A margin can only be trusted with a true Lipschitz bound of the interpolated φ.
TEST(LevelSetContactTest, LipschitzBoundHoldsForRandomPointPairs) {
  const LevelSetShape shape = ElongatedSuperellipsoid();
  const LevelSet& ls = shape.level_set;
  const double bound = ls.lipschitz_bound();
  // A sampled distance function: edge slopes <= 1, so about sqrt(3) + 1.
  EXPECT_GT(bound, 1.0);
  EXPECT_LT(bound, std::sqrt(3.0) + 1.0 + 0.05);
  std::srand(5);
  auto uniform = [] { return static_cast<double>(std::rand()) / RAND_MAX - 0.5; };
  double worst = 0.0;
  for (int trial = 0; trial < 20000; ++trial) {
    const Eigen::Vector3d p = 2.4e-3 * Eigen::Vector3d(uniform(), uniform(), uniform());
    const Eigen::Vector3d q =
        p + (trial % 2 ? 0.2e-3 : 0.02e-3) * Eigen::Vector3d(uniform(), uniform(), uniform());
    if ((p - q).norm() == 0.0) continue;
    worst = std::max(worst, std::abs(ls.Value(p) - ls.Value(q)) / (p - q).norm());
  }
  EXPECT_LE(worst, bound);
  EXPECT_GT(worst, 0.5);  // the pairs do probe the slope
}

}  // namespace
}  // namespace granular
