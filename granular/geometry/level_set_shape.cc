#include "granular/geometry/level_set_shape.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "granular/common/status_macros.h"

namespace granular {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Principal axes this close to the source axes are snapped to them, so symmetric shapes are
// resampled on exactly the source grid (rounding in the eigensolver is ~1e-15).
constexpr double kAxisSnapTolerance = 1e-12;
// A shape must span this many cells along every axis: below it the smoothed Heaviside (width 3
// cells) covers the whole solid and neither the mass properties nor the normals mean anything.
constexpr double kMinCellsAcross = 4.0;

// Box, in frame B, of the cells of `level_set` (frame S) that have a negative corner, mapped by
// x_B = Rᵀ (x_S − c). Contains every point where the interpolated φ_S < 0.
void NegativeCellBox(const LevelSet& level_set, const Eigen::Vector3d& c,
                     const Eigen::Matrix3d& r, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  const int d = level_set.dimension();
  const Eigen::Vector3i& n = level_set.counts();
  *lo = Eigen::Vector3d::Constant(kInf);
  *hi = Eigen::Vector3d::Constant(-kInf);
  for (int k = 0; k < n.z(); ++k) {
    for (int j = 0; j < n.y(); ++j) {
      for (int i = 0; i < n.x(); ++i) {
        if (!(level_set.NodeValue(i, j, k) < 0.0)) continue;
        // The node's neighbouring cells span ±h around it.
        for (int corner = 0; corner < (d == 2 ? 4 : 8); ++corner) {
          Eigen::Vector3d offset((corner & 1) ? 1.0 : -1.0, (corner & 2) ? 1.0 : -1.0,
                                 d == 2 ? 0.0 : ((corner & 4) ? 1.0 : -1.0));
          const Eigen::Vector3d p_B =
              r.transpose() *
              (level_set.NodePosition(i, j, k) + level_set.spacing() * offset - c);
          *lo = lo->cwiseMin(p_B);
          *hi = hi->cwiseMax(p_B);
        }
      }
    }
  }
}

absl::StatusOr<LevelSet> SampleOnCoveringGrid(const ShapeSource& source,
                                              const Eigen::Vector3d& lo,
                                              const Eigen::Vector3d& hi, double spacing,
                                              int padding_cells, const Eigen::Vector3d& c,
                                              const Eigen::Matrix3d& r) {
  const GridSpec grid = AlignedGridCovering(source.dimension, lo, hi, spacing, padding_cells);
  return LevelSet::Sample(source.dimension, grid.origin, spacing, grid.counts,
                          [&](const Eigen::Vector3d& p_B) {
                            Eigen::Vector3d p_S = c + r * p_B;
                            if (source.dimension == 2) p_S.z() = 0.0;
                            return source.signed_distance(p_S);
                          });
}

}  // namespace

void BuildNodeClusters(LevelSetShape* shape) {
  const std::vector<Eigen::Vector3d>& nodes = shape->surface_nodes.positions;
  shape->cluster_nodes.clear();
  shape->cluster_begin.clear();
  shape->cluster_centre.clear();
  shape->cluster_radius.clear();
  if (nodes.empty()) return;
  // Morton code of each node on a 2^10 lattice over the nodes' bounding box.
  Eigen::Vector3d lo = nodes.front(), hi = nodes.front();
  for (const Eigen::Vector3d& x : nodes) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  constexpr int kBits = 10;
  const Eigen::Vector3d extent = (hi - lo).cwiseMax(Eigen::Vector3d::Constant(1e-300));
  auto spread = [](uint64_t v) {  // bits b -> 3b
    uint64_t out = 0;
    for (int b = 0; b < kBits; ++b) out |= ((v >> b) & 1u) << (3 * b);
    return out;
  };
  std::vector<std::pair<uint64_t, int32_t>> order(nodes.size());
  for (size_t z = 0; z < nodes.size(); ++z) {
    uint64_t code = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const double u = (nodes[z][axis] - lo[axis]) / extent[axis];
      const uint64_t q = static_cast<uint64_t>(
          std::clamp(u, 0.0, 1.0) * static_cast<double>((1 << kBits) - 1) + 0.5);
      code |= spread(q) << axis;
    }
    order[z] = {code, static_cast<int32_t>(z)};
  }
  std::sort(order.begin(), order.end());
  for (const auto& entry : order) shape->cluster_nodes.push_back(entry.second);
  for (size_t begin = 0; begin < order.size(); begin += kNodesPerCluster) {
    const size_t end = std::min(order.size(), begin + kNodesPerCluster);
    Eigen::Vector3d box_lo = nodes[order[begin].second], box_hi = box_lo;
    for (size_t m = begin; m < end; ++m) {
      box_lo = box_lo.cwiseMin(nodes[order[m].second]);
      box_hi = box_hi.cwiseMax(nodes[order[m].second]);
    }
    const Eigen::Vector3d centre = 0.5 * (box_lo + box_hi);
    double radius = 0.0;
    for (size_t m = begin; m < end; ++m) {
      radius = std::max(radius, (nodes[order[m].second] - centre).norm());
    }
    shape->cluster_begin.push_back(static_cast<int32_t>(begin));
    shape->cluster_centre.push_back(centre);
    shape->cluster_radius.push_back(radius);
  }
  shape->cluster_begin.push_back(static_cast<int32_t>(order.size()));
}

absl::StatusOr<LevelSetShape> BuildLevelSetShape(const ShapeSource& source,
                                                 const LevelSetShapeOptions& options) {
  const int d = source.dimension;
  if (d != 2 && d != 3) {
    return absl::InvalidArgumentError(absl::StrCat(source.name, ": dimension must be 2 or 3"));
  }
  if (!source.signed_distance) {
    return absl::InvalidArgumentError(absl::StrCat(source.name, ": no signed distance function"));
  }
  if (!(options.grid_spacing > 0.0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        source.name, ": grid_spacing must be > 0 m, got ", options.grid_spacing));
  }
  if (options.padding_cells < 1) {
    return absl::InvalidArgumentError(absl::StrCat(
        source.name, ": padding_cells must be >= 1, got ", options.padding_cells));
  }
  const int min_nodes = d == 2 ? 3 : 4;
  if (options.num_surface_nodes < min_nodes) {
    return absl::InvalidArgumentError(absl::StrCat(source.name, ": num_surface_nodes must be >= ",
                                                   min_nodes, ", got ",
                                                   options.num_surface_nodes));
  }
  for (int axis = 0; axis < d; ++axis) {
    const double extent = source.bounds_max[axis] - source.bounds_min[axis];
    if (extent < kMinCellsAcross * options.grid_spacing) {
      return absl::InvalidArgumentError(absl::StrCat(
          source.name, ": the shape spans ", extent, " m along axis ", axis,
          ", fewer than ", kMinCellsAcross, " cells of grid_spacing ", options.grid_spacing,
          " m; refine the grid"));
    }
  }
  const MassPropertiesOptions mass_options{options.smoothing_width_cells};

  // Pass 1: source frame.
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  ASSIGN_OR_RETURN(LevelSet source_grid,
                   SampleOnCoveringGrid(source, source.bounds_min, source.bounds_max,
                                        options.grid_spacing, options.padding_cells,
                                        Eigen::Vector3d::Zero(), identity));
  const bool has_solid =
      std::any_of(source_grid.values().begin(), source_grid.values().end(),
                  [](double v) { return v < 0.0; });
  if (!has_solid) {
    return absl::InvalidArgumentError(absl::StrCat(
        source.name, ": no grid node lies inside the solid; grid_spacing ", options.grid_spacing,
        " m is too coarse"));
  }
  const MassProperties source_mass = ComputeMassProperties(source_grid, mass_options);
  LevelSetShape shape;
  shape.name = source.name;
  shape.dimension = d;
  shape.centroid_S = source_mass.centroid;
  shape.rotation_SB = source_mass.principal_axes;
  if ((shape.rotation_SB - identity).cwiseAbs().maxCoeff() < kAxisSnapTolerance) {
    shape.rotation_SB = identity;
  }

  // Pass 2: body frame. The box is the tighter of the mapped source box and the mapped cells
  // that contain solid.
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = Eigen::Vector3d::Constant(-kInf);
  for (int corner = 0; corner < 8; ++corner) {
    Eigen::Vector3d p_S((corner & 1) ? source.bounds_max.x() : source.bounds_min.x(),
                        (corner & 2) ? source.bounds_max.y() : source.bounds_min.y(),
                        (corner & 4) ? source.bounds_max.z() : source.bounds_min.z());
    const Eigen::Vector3d p_B = shape.rotation_SB.transpose() * (p_S - shape.centroid_S);
    lo = lo.cwiseMin(p_B);
    hi = hi.cwiseMax(p_B);
  }
  Eigen::Vector3d cell_lo, cell_hi;
  NegativeCellBox(source_grid, shape.centroid_S, shape.rotation_SB, &cell_lo, &cell_hi);
  lo = lo.cwiseMax(cell_lo);
  hi = hi.cwiseMin(cell_hi);
  ASSIGN_OR_RETURN(shape.level_set,
                   SampleOnCoveringGrid(source, lo, hi, options.grid_spacing,
                                        options.padding_cells, shape.centroid_S,
                                        shape.rotation_SB));
  shape.mass_properties = ComputeMassProperties(shape.level_set, mass_options);

  SurfaceNodeMethod method = options.node_method;
  if (method == SurfaceNodeMethod::kAuto) {
    method = d == 2 ? SurfaceNodeMethod::kContour2d : SurfaceNodeMethod::kRays3d;
  }
  switch (method) {
    case SurfaceNodeMethod::kContour2d: {
      ASSIGN_OR_RETURN(shape.surface_nodes,
                       ContourNodes2d(shape.level_set, options.num_surface_nodes));
      break;
    }
    case SurfaceNodeMethod::kRays3d: {
      auto rays = RayNodes3d(shape.level_set, options.num_surface_nodes, Eigen::Vector3d::Zero());
      if (rays.ok()) {
        shape.surface_nodes = *std::move(rays);
      } else if (options.node_method == SurfaceNodeMethod::kAuto) {
        // Not star-shaped about the centroid (e.g. a frame): fall back to the general sampler.
        ASSIGN_OR_RETURN(shape.surface_nodes,
                         FarthestPointNodes3d(shape.level_set, options.num_surface_nodes));
      } else {
        return rays.status();
      }
      break;
    }
    case SurfaceNodeMethod::kFarthestPoint3d: {
      ASSIGN_OR_RETURN(shape.surface_nodes,
                       FarthestPointNodes3d(shape.level_set, options.num_surface_nodes));
      break;
    }
    case SurfaceNodeMethod::kAuto:
      break;
  }

  double radius = 0.0;
  for (const Eigen::Vector3d& node : shape.surface_nodes.positions) {
    radius = std::max(radius, node.norm());
  }
  const LevelSet& ls = shape.level_set;
  const double cell_diagonal = ls.spacing() * std::sqrt(static_cast<double>(d));
  for (int k = 0; k < ls.counts().z(); ++k) {
    for (int j = 0; j < ls.counts().y(); ++j) {
      for (int i = 0; i < ls.counts().x(); ++i) {
        if (ls.NodeValue(i, j, k) < 0.0) {
          radius = std::max(radius, ls.NodePosition(i, j, k).norm() + cell_diagonal);
        }
      }
    }
  }
  shape.bounding_radius = radius;
  // The reach box: the surface nodes and every cell with a negative corner (the interpolant can
  // only be negative there), so it is exact for early rejection like the bounding radius.
  Eigen::Vector3d box_min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d box_max = -box_min;
  for (const Eigen::Vector3d& node : shape.surface_nodes.positions) {
    box_min = box_min.cwiseMin(node);
    box_max = box_max.cwiseMax(node);
  }
  Eigen::Vector3d cell = Eigen::Vector3d::Constant(ls.spacing());
  if (d == 2) cell.z() = 0.0;
  for (int k = 0; k < ls.counts().z(); ++k) {
    for (int j = 0; j < ls.counts().y(); ++j) {
      for (int i = 0; i < ls.counts().x(); ++i) {
        if (ls.NodeValue(i, j, k) < 0.0) {
          const Eigen::Vector3d x = ls.NodePosition(i, j, k);
          box_min = box_min.cwiseMin(x - cell);
          box_max = box_max.cwiseMax(x + cell);
        }
      }
    }
  }
  if (d == 2) box_min.z() = box_max.z() = 0.0;
  shape.reach_box_min = box_min;
  shape.reach_box_max = box_max;
  BuildNodeClusters(&shape);
  return shape;
}

}  // namespace granular
