#include "analysis/voronoi/voronoi.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "granular/common/constants.h"
#include "voro++/voro++.hh"

namespace granular::analysis {
namespace {

// Voro++ is fastest with a handful of particles per computational block.
constexpr double kParticlesPerBlock = 5.0;
// Voro++'s initial per-block memory (it grows as needed).
constexpr int kInitialParticlesPerBlock = 8;

}  // namespace

absl::StatusOr<std::vector<std::optional<double>>> RadicalVoronoiCellMeasures(
    const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& radii,
    const VoronoiContainer& container, int dimension) {
  if (dimension != 2 && dimension != 3) {
    return absl::InvalidArgumentError(absl::StrCat("dimension must be 2 or 3, got ", dimension));
  }
  if (positions.size() != radii.size()) {
    return absl::InvalidArgumentError(absl::StrCat("Voronoi: ", positions.size(),
                                                   " positions but ", radii.size(), " radii"));
  }
  Eigen::Vector3d lo = container.min, hi = container.max;
  std::array<bool, 3> periodic = container.periodic;
  double slab_thickness = 1.0;
  if (dimension == 2) {
    // One periodic layer: the slab thickness only has to exceed nothing; use the mean
    // diameter so blocks stay roughly cubic.
    double mean_radius = 0.0;
    for (const double r : radii) mean_radius += r / std::max<size_t>(1, radii.size());
    slab_thickness = std::max(2.0 * mean_radius, 1e-12);
    lo.z() = -0.5 * slab_thickness;
    hi.z() = 0.5 * slab_thickness;
    periodic[2] = true;
  }
  const Eigen::Vector3d extent = hi - lo;
  if (!(extent.minCoeff() > 0.0)) {
    return absl::InvalidArgumentError("Voronoi: container must have positive extent on every axis");
  }
  for (size_t i = 0; i < radii.size(); ++i) {
    if (!(radii[i] >= 0.0)) {
      return absl::InvalidArgumentError(
          absl::StrCat("Voronoi: radius[", i, "] must be >= 0 m, got ", radii[i]));
    }
  }
  const size_t n = positions.size();
  std::vector<std::optional<double>> measures(n);
  if (n == 0) return measures;
  // Blocks per axis in proportion to the extent, about kParticlesPerBlock particles each.
  const double block_edge =
      std::cbrt(extent.prod() * kParticlesPerBlock / static_cast<double>(n));
  int blocks[3];
  for (int axis = 0; axis < 3; ++axis) {
    blocks[axis] = std::clamp(static_cast<int>(extent[axis] / block_edge), 1, 1024);
  }
  voro::container_poly cells(lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z(), blocks[0], blocks[1],
                             blocks[2], periodic[0], periodic[1], periodic[2],
                             kInitialParticlesPerBlock);
  for (size_t i = 0; i < n; ++i) {
    Eigen::Vector3d p = positions[i];
    if (dimension == 2) p.z() = 0.0;
    bool inside = true;
    for (int axis = 0; axis < 3; ++axis) {
      if (!periodic[axis] && (p[axis] < lo[axis] || p[axis] > hi[axis])) inside = false;
    }
    if (inside) cells.put(static_cast<int>(i), p.x(), p.y(), p.z(), radii[i]);
  }
  voro::c_loop_all loop(cells);
  voro::voronoicell cell;
  if (loop.start()) {
    do {
      if (cells.compute_cell(cell, loop)) {
        measures[loop.pid()] = cell.volume() / (dimension == 2 ? slab_thickness : 1.0);
      }
    } while (loop.inc());
  }
  return measures;
}

VoronoiContainer DomainContainer(const Snapshot& snapshot) {
  VoronoiContainer box;
  box.min = snapshot.domain_min;
  box.max = snapshot.domain_max;
  box.periodic = {snapshot.periodic[0], snapshot.periodic[1], snapshot.periodic[2]};
  return box;
}

VoronoiContainer ContainerOnWallPlanes(VoronoiContainer box,
                                       const std::vector<Eigen::Hyperplane<double, 3>>& walls) {
  for (const Eigen::Hyperplane<double, 3>& wall : walls) {
    const Eigen::Vector3d n = wall.normal();
    for (int a = 0; a < 3; ++a) {
      if (box.periodic[a] || std::abs(n[a]) < kAlongAxisComponent) continue;
      // n ≈ ±e_a, so the plane n·x + offset = 0 crosses axis a at −offset / n_a.
      const double position = -wall.offset() / n[a];
      if (position <= box.min[a] || position >= box.max[a]) continue;
      if (n[a] > 0.0) {
        box.min[a] = position;
      } else {
        box.max[a] = position;
      }
    }
  }
  return box;
}

absl::StatusOr<std::vector<std::optional<double>>> RadicalVoronoiCellMeasures(
    const Snapshot& snapshot, const std::optional<VoronoiContainer>& container) {
  const absl::Status status = ValidateSnapshotArrays(snapshot);
  if (!status.ok()) return status;
  const VoronoiContainer box = container.has_value() ? *container : DomainContainer(snapshot);
  return RadicalVoronoiCellMeasures(snapshot.particles.positions, snapshot.particles.radii, box,
                                    snapshot.dimension);
}

absl::StatusOr<std::vector<double>> ParticleSolidMeasures(const Snapshot& snapshot,
                                                          std::optional<double> solid_density) {
  const ParticleFrame& particles = snapshot.particles;
  std::vector<double> measures(particles.size());
  for (size_t i = 0; i < particles.size(); ++i) {
    const bool is_sphere = particles.shape_ids.empty() || particles.shape_ids[i] < 0;
    if (is_sphere) {
      const double r = particles.radii[i];
      measures[i] = snapshot.dimension == 2 ? kPi * r * r : 4.0 / 3.0 * kPi * r * r * r;
      continue;
    }
    if (!solid_density.has_value() || !(*solid_density > 0.0) || particles.masses.empty()) {
      return absl::FailedPreconditionError(absl::StrCat(
          "particle ", particles.ids[i], " is a level-set shape: its solid volume needs masses "
          "and a solid density > 0 kg/m^3"));
    }
    measures[i] = particles.masses[i] / *solid_density;
  }
  return measures;
}

absl::StatusOr<double> VolumeFractionInRegion(const Snapshot& snapshot, const Region& region,
                                              const std::vector<std::optional<double>>& cells,
                                              const std::vector<double>& solid_measures) {
  const size_t n = snapshot.particles.size();
  if (cells.size() != n || solid_measures.size() != n) {
    return absl::InvalidArgumentError(absl::StrCat(
        "VolumeFractionInRegion: ", n, " particles but ", cells.size(), " cells and ",
        solid_measures.size(), " solid volumes"));
  }
  double solid = 0.0, total = 0.0;
  int used = 0;
  for (const int i : ParticlesInRegion(snapshot, region)) {
    if (!cells[i].has_value()) continue;
    solid += solid_measures[i];
    total += *cells[i];
    ++used;
  }
  if (used == 0 || !(total > 0.0)) {
    return absl::FailedPreconditionError(
        "VolumeFractionInRegion: no particle with a Voronoi cell in the region");
  }
  return solid / total;
}

}  // namespace granular::analysis
