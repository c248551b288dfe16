#include "granular/geometry/level_set_shape.h"

#include <cmath>

#include "Eigen/Geometry"
#include "granular/common/constants.h"
#include "granular/geometry/shape_sources.h"
#include "gtest/gtest.h"

namespace granular {
namespace {

TEST(LevelSetShapeTest, SphereShapeIsCentredWithABoundingRadius) {
  const double radius = 1e-3;
  LevelSetShapeOptions options;
  options.grid_spacing = radius / 6;
  options.num_surface_nodes = 200;
  auto shape = BuildLevelSetShape(*Sphere(radius), options);
  ASSERT_TRUE(shape.ok()) << shape.status();
  EXPECT_LT(shape->mass_properties.centroid.norm(), 1e-12 * radius);
  EXPECT_TRUE(shape->rotation_SB.isIdentity(0.0));
  EXPECT_EQ(shape->surface_nodes.size(), 200u);
  EXPECT_GE(shape->bounding_radius, radius);
  // At most the node shell plus one cell diagonal beyond the largest negative node.
  EXPECT_LT(shape->bounding_radius, radius + 2.0 * std::sqrt(3.0) * options.grid_spacing);
}

// A box displaced and rotated in its source frame: the pipeline must find its centroid and
// principal axes and resample it axis-aligned, with the long axis first (smallest moment).
TEST(LevelSetShapeTest, RotatedOffsetBoxIsResampledInItsPrincipalFrame) {
  const Eigen::Vector3d half(1.0e-3, 0.6e-3, 0.4e-3);
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.6, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d offset(0.3e-3, -0.2e-3, 0.1e-3);
  ShapeSource source;
  source.name = "tilted_box";
  source.signed_distance = [&](const Eigen::Vector3d& p) {
    return BoxSignedDistance(rotation.transpose() * (p - offset), half);
  };
  source.bounds_min = offset - Eigen::Vector3d::Constant(half.norm());
  source.bounds_max = offset + Eigen::Vector3d::Constant(half.norm());
  LevelSetShapeOptions options;
  options.grid_spacing = 0.08e-3;
  options.num_surface_nodes = 100;
  auto shape = BuildLevelSetShape(source, options);
  ASSERT_TRUE(shape.ok()) << shape.status();
  // Centroid within a small fraction of a cell (grid asymmetry of the rotated box is O(h²)).
  EXPECT_LT((shape->centroid_S - offset).norm(), 0.1 * options.grid_spacing);
  // Body axes = source box axes up to sign; the rotation error is O(h²/L²)-relative in the
  // inertia split, i.e. a few mrad here.
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_GT(std::abs(shape->rotation_SB.col(axis).dot(rotation.col(axis))), 1.0 - 1e-4) << axis;
  }
  EXPECT_NEAR(shape->rotation_SB.determinant(), 1.0, 1e-12);
  // In the body frame the box is axis-aligned and centred: φ at the face centres ≈ 0.
  const LevelSet& ls = shape->level_set;
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Vector3d face = Eigen::Vector3d::Zero();
    face[axis] = half[axis];
    EXPECT_NEAR(ls.Value(face), 0.0, 0.05 * options.grid_spacing) << axis;
    EXPECT_NEAR(ls.Value(-face), 0.0, 0.05 * options.grid_spacing) << axis;
  }
  EXPECT_LT(shape->mass_properties.centroid.norm(), 0.1 * options.grid_spacing);
  EXPECT_TRUE(shape->mass_properties.principal_axes.isIdentity(1e-3));
}

// The polygon level set of a square equals the exact box SDF at the nodes, and the pipeline's
// 2D nodes sit on its outline.
TEST(LevelSetShapeTest, PolygonSquareLevelSet) {
  const double a = 1e-3;
  auto square = Polygon({{-a, -a}, {a, -a}, {a, a}, {-a, a}});
  ASSERT_TRUE(square.ok());
  LevelSetShapeOptions options;
  options.grid_spacing = a / 10;
  options.num_surface_nodes = 40;
  auto shape = BuildLevelSetShape(*square, options);
  ASSERT_TRUE(shape.ok()) << shape.status();
  const LevelSet& ls = shape->level_set;
  EXPECT_EQ(ls.dimension(), 2);
  EXPECT_EQ(ls.counts(), Eigen::Vector3i(23, 23, 1));
  for (int j = 0; j < ls.counts().y(); ++j) {
    for (int i = 0; i < ls.counts().x(); ++i) {
      const Eigen::Vector3d p = ls.NodePosition(i, j, 0);
      EXPECT_NEAR(ls.NodeValue(i, j, 0),
                  BoxSignedDistance(Eigen::Vector3d(p.x(), p.y(), 0.0), Eigen::Vector3d(a, a, 1.0)),
                  1e-15);
    }
  }
  // Square: area 4a² with the O(ε) corner bias, perimeter 8a; nodes on the outline.
  EXPECT_NEAR(shape->mass_properties.volume / (4 * a * a), 1.0, 0.01);
  for (const Eigen::Vector3d& node : shape->surface_nodes.positions) {
    EXPECT_NEAR(std::max(std::abs(node.x()), std::abs(node.y())), a, 0.02 * options.grid_spacing);
  }
}

// Mesh level set of a cube (12 triangles): exact SDF at the nodes, volume (2a)³.
TEST(LevelSetShapeTest, TriangleMeshCubeLevelSet) {
  const double a = 1e-3;
  std::vector<Eigen::Vector3d> v;
  for (int c = 0; c < 8; ++c) v.emplace_back(c & 1 ? a : -a, c & 2 ? a : -a, c & 4 ? a : -a);
  const std::vector<std::array<int, 3>> triangles = {
      {0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
      {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  auto mesh = TriangleMesh(v, triangles);
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  LevelSetShapeOptions options;
  options.grid_spacing = a / 5;
  options.num_surface_nodes = 60;
  auto shape = BuildLevelSetShape(*mesh, options);
  ASSERT_TRUE(shape.ok()) << shape.status();
  const LevelSet& ls = shape->level_set;
  EXPECT_EQ(ls.counts(), Eigen::Vector3i(13, 13, 13));
  for (int k = 0; k < 13; ++k) {
    for (int j = 0; j < 13; ++j) {
      for (int i = 0; i < 13; ++i) {
        EXPECT_NEAR(ls.NodeValue(i, j, k),
                    BoxSignedDistance(ls.NodePosition(i, j, k), Eigen::Vector3d::Constant(a)), 1e-15);
      }
    }
  }
  // Edge bias 0.117 ε² ΣL / V (mass_properties_test) = 3.2 % at h = a/5, plus O(ε³) corner
  // terms: measured +4.0 %.
  EXPECT_NEAR(shape->mass_properties.volume / (8 * a * a * a), 1.0, 0.05);
}

TEST(LevelSetShapeTest, RejectsBadOptions) {
  LevelSetShapeOptions options;
  options.grid_spacing = 0.0;
  options.num_surface_nodes = 10;
  EXPECT_FALSE(BuildLevelSetShape(*Sphere(1e-3), options).ok());
  options.grid_spacing = 1e-2;  // coarser than the sphere: no node inside
  EXPECT_FALSE(BuildLevelSetShape(*Sphere(1e-3), options).ok());
  options.grid_spacing = 1e-4;
  options.num_surface_nodes = 2;
  EXPECT_FALSE(BuildLevelSetShape(*Sphere(1e-3), options).ok());
}

}  // namespace
}  // namespace granular
