// surface_nodes.h -- the surface nodes {x_1 … x_n} of an LS-DEM particle (thesis §2.2,
// Fig. 2.1a), in the shape's body frame, each with its share of the surface area.
//
// Three samplers:
//   ContourNodes2d        N nodes evenly spaced by arc length along the zero contour (marching
//                         squares on the grid, then projected onto φ = 0 of the interpolant).
//   RayNodes3d            YADE's scheme for star-shaped grains: N Fibonacci-sphere directions
//                         from a centre, each node the zero crossing of φ along its ray.
//   FarthestPointNodes3d  Any closed surface (frames are not star-shaped): one candidate per
//                         grid cell cut by φ = 0, Newton-projected along ∇φ onto the surface, then
//                         N of them picked by farthest-point sampling (near-uniform spacing).
// Area shares (used by the area-weighted contact rule): each grid node near the surface carries
// the smoothed-delta measure δ_ε(φ)|∇φ| h^d of mass_properties; it is projected onto the surface
// and credited to the nearest surface node, so the shares sum to the level set's surface area
// and each is that node's Voronoi patch. In 2D the share is the arc length (per unit thickness).
#ifndef GRANULAR_GEOMETRY_SURFACE_NODES_H_
#define GRANULAR_GEOMETRY_SURFACE_NODES_H_

#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "granular/geometry/level_set.h"

namespace granular {

struct SurfaceNodes {
  std::vector<Eigen::Vector3d> positions;  // body frame, on φ = 0 [m]
  std::vector<double> areas;               // surface share per node [m²] (2D: [m])
  size_t size() const { return positions.size(); }
};

// `count` >= 3. Error if the level set is not 2D or has no zero contour.
absl::StatusOr<SurfaceNodes> ContourNodes2d(const LevelSet& level_set, int count);

// `count` >= 4, `center_B` strictly inside. Error if some ray leaves the grid without crossing
// φ = 0, or crosses it more than once (the shape is not star-shaped about the centre).
absl::StatusOr<SurfaceNodes> RayNodes3d(const LevelSet& level_set, int count,
                                        const Eigen::Vector3d& center_B);

// `count` >= 4 and at most the number of cut cells.
absl::StatusOr<SurfaceNodes> FarthestPointNodes3d(const LevelSet& level_set, int count);

// Recomputes `nodes->areas` from the smoothed delta as described above (ContourNodes2d,
// RayNodes3d and FarthestPointNodes3d already call it in 3D; 2D uses arc length directly).
void AssignAreaShares(const LevelSet& level_set, double smoothing_width_cells,
                      SurfaceNodes* nodes);

// Moves `p_B` onto φ = 0 by Newton steps p ← p − φ ∇φ / |∇φ|²; returns false if it did not
// reach |φ| < tolerance within max_iterations.
bool ProjectOntoSurface(const LevelSet& level_set, double tolerance, int max_iterations,
                        Eigen::Vector3d* p_B);

}  // namespace granular

#endif  // GRANULAR_GEOMETRY_SURFACE_NODES_H_
