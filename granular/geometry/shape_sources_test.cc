#include "granular/geometry/shape_sources.h"

#include <array>
#include <cmath>
#include <vector>

#include "granular/common/constants.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

// Deterministic query points in [-scale, scale]³ (a fixed low-discrepancy lattice).
std::vector<Eigen::Vector3d> QueryPoints(double scale, int count, bool planar) {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) {
    const double u = std::fmod(0.5 + i * 0.6180339887498949, 1.0);
    const double v = std::fmod(0.5 + i * 0.7548776662466927, 1.0);
    const double w = std::fmod(0.5 + i * 0.5698402909980532, 1.0);
    points.emplace_back(scale * (2 * u - 1), scale * (2 * v - 1), planar ? 0.0 : scale * (2 * w - 1));
  }
  return points;
}

// Rounding-level agreement between two exact formulas for the same distance.
constexpr double kExactTolerance = 1e-15;  // [m] for mm-sized shapes

TEST(ShapeSourcesTest, BoxDistanceIsExact) {
  const Eigen::Vector3d half(1e-3, 2e-3, 3e-3);
  auto box = Box(half);
  ASSERT_TRUE(box.ok());
  EXPECT_NEAR(box->signed_distance(Eigen::Vector3d::Zero()), -1e-3, kExactTolerance);
  EXPECT_NEAR(box->signed_distance(Eigen::Vector3d(2e-3, 0, 0)), 1e-3, kExactTolerance);
  EXPECT_NEAR(box->signed_distance(Eigen::Vector3d(2e-3, 3e-3, 0)), std::sqrt(2.0) * 1e-3,
              kExactTolerance);
  EXPECT_NEAR(box->signed_distance(Eigen::Vector3d(0.5e-3, 1.8e-3, 0)), -0.2e-3, kExactTolerance);
  EXPECT_FALSE(Box(Eigen::Vector3d(1, 0, 1)).ok());
}

// A square outline must reproduce the exact box SDF everywhere (distance to the nearest edge,
// sign by crossing parity), for either winding.
TEST(ShapeSourcesTest, PolygonOfASquareMatchesRectangle) {
  const double a = 1e-3;
  std::vector<Eigen::Vector2d> square = {{-a, -a}, {a, -a}, {a, a}, {-a, a}};
  auto ccw = Polygon(square);
  std::vector<Eigen::Vector2d> reversed(square.rbegin(), square.rend());
  auto cw = Polygon(reversed);
  auto rectangle = Rectangle(Eigen::Vector2d(a, a));
  ASSERT_TRUE(ccw.ok() && cw.ok() && rectangle.ok());
  for (const Eigen::Vector3d& p : QueryPoints(2 * a, 500, true)) {
    const double expected = rectangle->signed_distance(p);
    EXPECT_NEAR(ccw->signed_distance(p), expected, kExactTolerance);
    EXPECT_NEAR(cw->signed_distance(p), expected, kExactTolerance);
  }
}

TEST(ShapeSourcesTest, PolygonRejectsBadOutlines) {
  EXPECT_FALSE(Polygon({{0, 0}, {1, 0}}).ok());
  // A bow tie intersects itself.
  EXPECT_FALSE(Polygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}}).ok());
  EXPECT_FALSE(Polygon({{0, 0}, {1, 0}, {1, 0}, {0, 1}}).ok());
}

// The 12-triangle cube: exact distance to triangles, inside by winding number.
std::vector<Eigen::Vector3d> CubeVertices(double a) {
  std::vector<Eigen::Vector3d> v;
  for (int c = 0; c < 8; ++c) v.emplace_back(c & 1 ? a : -a, c & 2 ? a : -a, c & 4 ? a : -a);
  return v;
}
std::vector<std::array<int, 3>> CubeTriangles() {
  // Outward winding (counter-clockwise seen from outside).
  return {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
          {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
}

TEST(ShapeSourcesTest, TriangleMeshOfACubeMatchesBox) {
  const double a = 1e-3;
  auto mesh = TriangleMesh(CubeVertices(a), CubeTriangles());
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  std::vector<std::array<int, 3>> inward = CubeTriangles();
  for (auto& t : inward) std::swap(t[1], t[2]);
  auto inward_mesh = TriangleMesh(CubeVertices(a), inward);
  ASSERT_TRUE(inward_mesh.ok()) << inward_mesh.status();
  auto box = Box(Eigen::Vector3d::Constant(a));
  for (const Eigen::Vector3d& p : QueryPoints(2 * a, 500, false)) {
    const double expected = box->signed_distance(p);
    EXPECT_NEAR(mesh->signed_distance(p), expected, 1e-15) << p.transpose();
    EXPECT_NEAR(inward_mesh->signed_distance(p), expected, 1e-15) << p.transpose();
  }
}

TEST(ShapeSourcesTest, TriangleMeshRejectsOpenAndInconsistentMeshes) {
  std::vector<std::array<int, 3>> open = CubeTriangles();
  open.pop_back();
  EXPECT_FALSE(TriangleMesh(CubeVertices(1e-3), open).ok());
  std::vector<std::array<int, 3>> flipped = CubeTriangles();
  std::swap(flipped[0][1], flipped[0][2]);
  EXPECT_FALSE(TriangleMesh(CubeVertices(1e-3), flipped).ok());
  std::vector<std::array<int, 3>> out_of_range = CubeTriangles();
  out_of_range[3][0] = 8;
  EXPECT_FALSE(TriangleMesh(CubeVertices(1e-3), out_of_range).ok());
}

// With εe = εn = 1 and equal half-extents the superellipsoid is a sphere, whose distance is
// known in closed form: the Newton solve must reach it to its 1e-13 relative tolerance.
TEST(ShapeSourcesTest, SuperellipsoidReducesToSphere) {
  const double r = 1e-3;
  auto sphere = Superellipsoid(Eigen::Vector3d::Constant(r), 1.0, 1.0);
  ASSERT_TRUE(sphere.ok());
  for (const Eigen::Vector3d& p : QueryPoints(2 * r, 300, false)) {
    EXPECT_NEAR(sphere->signed_distance(p), p.norm() - r, 1e-12 * r) << p.transpose();
  }
  auto circle = Superellipse(Eigen::Vector2d(r, r), 2.0);
  ASSERT_TRUE(circle.ok());
  for (const Eigen::Vector3d& p : QueryPoints(2 * r, 300, true)) {
    EXPECT_NEAR(circle->signed_distance(p), p.head<2>().norm() - r, 1e-12 * r);
  }
}

// For the YADE-like boxy superellipsoid (ε = 0.5) compare with brute force over a dense surface
// sampling: the Newton distance can never exceed the sampled minimum (it is a true surface
// distance and the solve starts from a sample), and the sampled minimum exceeds the true one by
// at most the sample spacing s²/(8 ρ)-ish; we bound it by the spacing s itself.
TEST(ShapeSourcesTest, SuperellipsoidDistanceMatchesBruteForce) {
  const Eigen::Vector3d half(0.70e-3, 0.55e-3, 0.45e-3);
  const double e = 0.5;
  auto shape = Superellipsoid(half, e, e);
  ASSERT_TRUE(shape.ok());
  // Dense surface samples by the standard signed-power parametrisation.
  auto spow = [](double c, double p) { return (c < 0 ? -1.0 : 1.0) * std::pow(std::abs(c), p); };
  std::vector<Eigen::Vector3d> surface;
  constexpr int kLatitudes = 400, kLongitudes = 800;
  for (int i = 0; i <= kLatitudes; ++i) {
    const double eta = -kPi / 2 + kPi * i / kLatitudes;
    for (int j = 0; j < kLongitudes; ++j) {
      const double omega = -kPi + 2 * kPi * j / kLongitudes;
      surface.emplace_back(half.x() * spow(std::cos(eta), e) * spow(std::cos(omega), e),
                           half.y() * spow(std::cos(eta), e) * spow(std::sin(omega), e),
                           half.z() * spow(std::sin(eta), e));
    }
  }
  double max_gap = 0.0;
  for (size_t s = 1; s < surface.size(); ++s) {
    if (s % kLongitudes != 0) max_gap = std::max(max_gap, (surface[s] - surface[s - 1]).norm());
  }
  for (const Eigen::Vector3d& p : QueryPoints(1.0e-3, 40, false)) {
    double brute = 1e300;
    for (const Eigen::Vector3d& q : surface) brute = std::min(brute, (q - p).norm());
    const double newton = std::abs(shape->signed_distance(p));
    EXPECT_LE(newton, brute + 1e-15) << p.transpose();
    EXPECT_GE(newton, brute - max_gap) << p.transpose();
  }
  // Sign: centre inside, a far point outside.
  EXPECT_LT(shape->signed_distance(Eigen::Vector3d::Zero()), 0.0);
  EXPECT_NEAR(shape->signed_distance(Eigen::Vector3d::Zero()), -half.z(), 1e-12 * half.z());
  EXPECT_NEAR(shape->signed_distance(Eigen::Vector3d(1.0e-3, 0, 0)), 0.30e-3, 1e-12 * half.x());
}

TEST(ShapeSourcesTest, SuperellipsoidVolumeLimits) {
  const Eigen::Vector3d half(1.0, 2.0, 3.0);
  EXPECT_NEAR(SuperellipsoidVolume(half, 1.0, 1.0), 4.0 / 3.0 * kPi * 6.0, 1e-12);
  // ε → 0 tends to the box 8 abc; at ε = 0.1 the corner rounding removes ~1 %.
  EXPECT_NEAR(SuperellipsoidVolume(half, 0.1, 0.1) / 48.0, 1.0, 0.03);
  // (εe, εn) = (1, 0.1): elliptic xy sections with a boxy z profile, close to the elliptic
  // cylinder π a b · 2c.
  EXPECT_NEAR(SuperellipsoidVolume(half, 1.0, 0.1) / (kPi * 2.0 * 6.0), 1.0, 0.03);
  EXPECT_FALSE(Superellipsoid(half, 1.5, 1.0).ok());
}

TEST(ShapeSourcesTest, BarUnionIsTheMinimumOfCapsules) {
  Bar x_bar{Eigen::Vector3d(-1e-3, 0, 0), Eigen::Vector3d(1e-3, 0, 0), 0.2e-3};
  Bar y_bar{Eigen::Vector3d(0, -1e-3, 0), Eigen::Vector3d(0, 1e-3, 0), 0.2e-3};
  auto cross = BarUnion("cross", {x_bar, y_bar});
  ASSERT_TRUE(cross.ok());
  EXPECT_FALSE(cross->distance_is_exact);
  EXPECT_NEAR(cross->signed_distance(Eigen::Vector3d(0.5e-3, 0.5e-3, 0)),
              0.5e-3 - 0.2e-3, kExactTolerance);
  EXPECT_NEAR(cross->signed_distance(Eigen::Vector3d(1.5e-3, 0, 0)), 0.3e-3, kExactTolerance);
  EXPECT_NEAR(CapsuleSignedDistance(Eigen::Vector3d(0, 0, 1e-3), x_bar.start, x_bar.end, 0.2e-3),
              0.8e-3, kExactTolerance);
  Bar square = x_bar;
  square.section = BarSection::kSquare;
  auto square_union = BarUnion("square", {square});
  ASSERT_TRUE(square_union.ok());
  // Corner of the square section at the mid-point: distance to the nearest face.
  EXPECT_NEAR(square_union->signed_distance(Eigen::Vector3d(0, 0.1e-3, 0.15e-3)), -0.05e-3,
              kExactTolerance);
  EXPECT_FALSE(BarUnion("none", {}).ok());
}

}  // namespace
}  // namespace granular
