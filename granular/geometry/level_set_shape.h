// level_set_shape.h -- everything an LS-DEM particle needs about its shape, built once and shared
// by all particles of that shape (a particle stores only a shape index and a pose).
//
// Pipeline (BuildLevelSetShape): sample the source SDF on a grid in its own frame S; integrate
// the centroid c and principal axes R (mass_properties.h); resample the source exactly in the
// body frame B, x_S = c + R x_B, so the body origin is the centroid and the body axes are
// principal (the rigid-body integrator then needs only the principal moments, eq. 2.1); place
// the surface nodes; compute the bounding radius used for early contact rejection. SI units.
#ifndef GRANULAR_GEOMETRY_LEVEL_SET_SHAPE_H_
#define GRANULAR_GEOMETRY_LEVEL_SET_SHAPE_H_

#include <cstdint>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "granular/geometry/level_set.h"
#include "granular/geometry/mass_properties.h"
#include "granular/geometry/shape_sources.h"
#include "granular/geometry/surface_nodes.h"

namespace granular {

enum class SurfaceNodeMethod {
  kAuto,               // 2D: arc length; 3D: rays if the shape is star-shaped, else farthest-point
  kContour2d,          // ContourNodes2d
  kRays3d,             // RayNodes3d from the centroid (YADE)
  kFarthestPoint3d,    // FarthestPointNodes3d
};

struct LevelSetShapeOptions {
  double grid_spacing = 0.0;  // h [m], > 0
  int padding_cells = 1;      // >= 1 cells of positive φ around the solid's box
  int num_surface_nodes = 0;  // >= 3 (2D) or >= 4 (3D)
  SurfaceNodeMethod node_method = SurfaceNodeMethod::kAuto;
  double smoothing_width_cells = 1.5;  // smoothed-Heaviside ε / h for the mass properties
};

struct LevelSetShape {
  std::string name;
  int dimension = 3;
  LevelSet level_set;              // body frame: origin at the centroid, principal axes
  MassProperties mass_properties;  // of `level_set`, per unit density (centroid ≈ 0, axes ≈ 1)
  SurfaceNodes surface_nodes;      // body frame
  // Radius about the body origin containing every surface node and every point where the
  // interpolated φ < 0 (all negative nodes plus one cell diagonal), so two particles whose centres
  // are farther apart than the sum of their radii cannot have a penetrating node [m].
  double bounding_radius = 0.0;
  // Body-frame box containing every surface node and every point where the interpolated φ < 0
  // (the cells with a negative corner); tighter than the sphere for elongated shapes and bars,
  // used for pair (oriented-box) and per-node early rejection [m]. z = 0 in 2D.
  Eigen::Vector3d reach_box_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d reach_box_max = Eigen::Vector3d::Zero();
  // The surface nodes in spatially compact clusters (consecutive in Morton order of their
  // positions, kNodesPerCluster each) so contact detection can skip a whole cluster whose
  // bounding sphere misses the other body's reach box: cluster c holds the node indices
  // cluster_nodes[cluster_begin[c] .. cluster_begin[c + 1]), all within cluster_radius[c] of
  // cluster_centre[c] (body frame). Empty: no clusters (every node is tested).
  std::vector<int32_t> cluster_nodes;
  std::vector<int32_t> cluster_begin;
  std::vector<Eigen::Vector3d> cluster_centre;
  std::vector<double> cluster_radius;
  // Where the body frame sits in the source frame: x_S = centroid_S + rotation_SB x_B.
  Eigen::Vector3d centroid_S = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation_SB = Eigen::Matrix3d::Identity();
};

inline constexpr int kNodesPerCluster = 8;

// Fills the cluster fields of `shape` from its surface nodes and reach box (BuildLevelSetShape
// calls it; call it again after replacing the nodes).
void BuildNodeClusters(LevelSetShape* shape);

absl::StatusOr<LevelSetShape> BuildLevelSetShape(const ShapeSource& source,
                                                 const LevelSetShapeOptions& options);

}  // namespace granular

#endif  // GRANULAR_GEOMETRY_LEVEL_SET_SHAPE_H_
