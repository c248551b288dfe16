// lsdem_test_util.h -- builders for LS-DEM engine tests: shapes into a shared table, LS bodies
// with mass and inertia from the level set at a density. SI units.
#ifndef TESTS_LSDEM_LSDEM_TEST_UTIL_H_
#define TESTS_LSDEM_LSDEM_TEST_UTIL_H_

#include <memory>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "granular/geometry/level_set_shape.h"
#include "granular/geometry/shape_sources.h"
#include "granular/sim/dem_system.h"
#include "gtest/gtest.h"

namespace granular {
namespace lsdem_test {

// Builds `source` (CHECKs success: test inputs are fixed).
inline LevelSetShape MakeShape(const absl::StatusOr<ShapeSource>& source, double grid_spacing,
                               int nodes) {
  EXPECT_TRUE(source.ok()) << source.status();
  LevelSetShapeOptions options;
  options.grid_spacing = grid_spacing;
  options.num_surface_nodes = nodes;
  absl::StatusOr<LevelSetShape> shape = BuildLevelSetShape(*source, options);
  EXPECT_TRUE(shape.ok()) << shape.status();
  return *std::move(shape);
}

inline ShapeTable MakeTable(std::vector<LevelSetShape> shapes) {
  return std::make_shared<const std::vector<LevelSetShape>>(std::move(shapes));
}

// Mass [kg] of `shape` at `density` (2D shapes: per `thickness` [m]).
inline double ShapeMass(const LevelSetShape& shape, double density, double thickness = 1.0) {
  return density * shape.mass_properties.volume * (shape.dimension == 2 ? thickness : 1.0);
}

inline Eigen::Vector3d ShapeMoments(const LevelSetShape& shape, double density,
                                    double thickness = 1.0) {
  return density * (shape.dimension == 2 ? thickness : 1.0) *
         shape.mass_properties.principal_moments_per_density;
}

// Adds a free LS body of shape index `k` from `table`.
inline void AddBody(const std::vector<LevelSetShape>& table, int k, int64_t id,
                    const Eigen::Vector3d& x, const Eigen::Quaterniond& q, double density,
                    Particles* particles, double thickness = 1.0,
                    int32_t group = Particles::kFree) {
  const LevelSetShape& shape = table[k];
  particles->AddLevelSetBody(id, x, q, k, shape.bounding_radius,
                             ShapeMass(shape, density, thickness),
                             ShapeMoments(shape, density, thickness), 0, group);
}

// World pose of a body whose source frame S (the coordinates its ShapeSource was written in) is
// turned by `rotation` and moved by `position`: x_W = R x_S + X with x_S = centroid_S +
// rotation_SB x_B. Degenerate principal moments leave rotation_SB to the shape builder, so it
// is never assumed to be the identity.
inline Pose PlaceSourceFrame(const LevelSetShape& shape, const Eigen::Matrix3d& rotation,
                             const Eigen::Vector3d& position) {
  Pose pose;
  pose.position_W = rotation * shape.centroid_S + position;
  pose.orientation_WB = Eigen::Quaterniond(rotation * shape.rotation_SB).normalized();
  return pose;
}

}  // namespace lsdem_test
}  // namespace granular

#endif  // TESTS_LSDEM_LSDEM_TEST_UTIL_H_
