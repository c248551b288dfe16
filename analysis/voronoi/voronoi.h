// voronoi.h -- radical (power) Voronoi cell volumes with Voro++ and the local volume fraction
//   φ = Σ_p V_p / Σ_p V_cell,p   over the particles p whose centroid lies in a region
// (thesis §3.3 (iv) and Fig. 3.1; Voro++ 0.4.6 container_poly [105]). SI units.
//
// The radical tessellation splits space by power distance |x − x_p|² − r_p², so a big sphere
// gets a proportionally bigger cell; for equal radii it is the ordinary Voronoi diagram. Cells
// of particles at a non-periodic container face are clipped by that face, so a region used for
// φ should stay a few diameters inside non-periodic faces.
//
// 2D snapshots (disks, z = 0) use a one-layer slab periodic in z: each cell is then a prism over
// the 2D power cell, and areas are returned (cell volume / slab thickness).
#ifndef ANALYSIS_VORONOI_VORONOI_H_
#define ANALYSIS_VORONOI_VORONOI_H_

#include <array>
#include <optional>
#include <vector>

#include "Eigen/Core"
#include "Eigen/Geometry"
#include "absl/status/statusor.h"
#include "analysis/region/region.h"
#include "granular/io/snapshot.h"

namespace granular::analysis {

struct VoronoiContainer {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  // [m]
  Eigen::Vector3d max = Eigen::Vector3d::Zero();  // [m]
  std::array<bool, 3> periodic = {false, false, false};
};

// A unit vector (a wall normal, a frame axis) whose component along a world axis exceeds this
// in size lies along that axis: unit on input, so only round-off separates it from ±1.
inline constexpr double kAlongAxisComponent = 1.0 - 1e-9;

// The snapshot's domain box with its periodic flags, the container used when none is given.
VoronoiContainer DomainContainer(const Snapshot& snapshot);

// `box` with each non-periodic face moved in to a plane of `walls` whose normal lies along that
// axis (within 1e-9) and which crosses the box: the face on the side the normal points away
// from (particles live where it points to). Cells of the particles against a flat wall are then
// clipped by the wall; in the box alone they reach the box face beyond it, and the regions
// holding them read φ low. Planes across an axis, outside the box or on a periodic axis leave
// the box as it is.
VoronoiContainer ContainerOnWallPlanes(VoronoiContainer box,
                                       const std::vector<Eigen::Hyperplane<double, 3>>& walls);

// Radical Voronoi cell volume [m^3] (or area [m^2] when dimension == 2) of each particle;
// absent for particles outside a non-periodic container or whose cell Voro++ could not build.
// Fails on size mismatch, an empty container, a radius < 0, or dimension not 2 or 3.
absl::StatusOr<std::vector<std::optional<double>>> RadicalVoronoiCellMeasures(
    const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& radii,
    const VoronoiContainer& container, int dimension = 3);

// The snapshot's particles (fixed ones included: they bound the cells of their neighbours) in
// `container`, or in the snapshot's domain box with its periodic flags when absent.
absl::StatusOr<std::vector<std::optional<double>>> RadicalVoronoiCellMeasures(
    const Snapshot& snapshot, const std::optional<VoronoiContainer>& container = std::nullopt);

// Solid volume [m^3] (area [m^2] in 2D) of each particle: 4/3 π r³ (π r²) for spheres (disks,
// shape_id -1); for level-set shapes mass/solid_density, which then must be given (> 0).
absl::StatusOr<std::vector<double>> ParticleSolidMeasures(
    const Snapshot& snapshot, std::optional<double> solid_density = std::nullopt);

// φ over the non-fixed particles with centroid in `region` and a defined cell. Fails if no such
// particle exists.
absl::StatusOr<double> VolumeFractionInRegion(const Snapshot& snapshot, const Region& region,
                                              const std::vector<std::optional<double>>& cells,
                                              const std::vector<double>& solid_measures);

}  // namespace granular::analysis

#endif  // ANALYSIS_VORONOI_VORONOI_H_
