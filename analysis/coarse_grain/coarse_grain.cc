#include "analysis/coarse_grain/coarse_grain.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "analysis/coordination/coordination.h"
#include "analysis/stress/codirectionality.h"
#include "analysis/stress/stress.h"
#include "granular/common/constants.h"

namespace granular::analysis {
namespace {

absl::Status CheckIncreasing(const std::vector<double>& values, const char* name) {
  if (values.empty()) return absl::InvalidArgumentError(absl::StrCat("grid.", name, " is empty"));
  for (size_t i = 1; i < values.size(); ++i) {
    if (!(values[i] > values[i - 1])) {
      return absl::InvalidArgumentError(
          absl::StrCat("grid.", name, " must be strictly increasing (index ", i, ")"));
    }
  }
  return absl::OkStatus();
}

std::vector<double> Steps(double first, double last, double step) {
  std::vector<double> values;
  // Half a step of slack so round-off does not drop the last point.
  for (int k = 0; first + k * step <= last + 0.5 * step; ++k) values.push_back(first + k * step);
  return values;
}

// ∂v/∂(axis) at grid index `i` along one axis from the defined neighbours; absent if none.
std::optional<Eigen::Vector3d> Derivative(const std::vector<std::optional<Eigen::Vector3d>>& v,
                                          const std::vector<double>& coordinate, int i) {
  const int n = static_cast<int>(coordinate.size());
  const bool has_before = i > 0 && v[i - 1].has_value();
  const bool has_after = i + 1 < n && v[i + 1].has_value();
  if (has_before && has_after) {
    return Eigen::Vector3d((*v[i + 1] - *v[i - 1]) / (coordinate[i + 1] - coordinate[i - 1]));
  }
  if (!v[i].has_value()) return std::nullopt;
  if (has_after) return Eigen::Vector3d((*v[i + 1] - *v[i]) / (coordinate[i + 1] - coordinate[i]));
  if (has_before) return Eigen::Vector3d((*v[i] - *v[i - 1]) / (coordinate[i] - coordinate[i - 1]));
  return std::nullopt;
}

// θ_c and θ_f in the flow plane and their folded misalignment δθ (§3.3), plus δθ between the 3D
// major axes: the rules shared by the time-averaged tensors and each snapshot's own; each absent
// when its tensor is degenerate.
struct FlowPlaneAngles {
  std::optional<double> theta_c;
  std::optional<double> theta_f;
  std::optional<double> misalignment;
  std::optional<double> misalignment_3d;
};

FlowPlaneAngles AnglesInFlowPlane(const FabricTensors& fabric, const CoarseGrainOptions& options) {
  const Eigen::Vector3d axis_u = Eigen::Vector3d::Unit(options.flow_plane_u);
  const Eigen::Vector3d axis_v = Eigen::Vector3d::Unit(options.flow_plane_v);
  FlowPlaneAngles angles;
  angles.theta_c = MajorAngleInPlane(fabric.chi_c, axis_u, axis_v, options.degeneracy_tolerance);
  angles.theta_f = MajorAngleInPlane(fabric.chi_f, axis_u, axis_v, options.degeneracy_tolerance);
  if (angles.theta_c.has_value() && angles.theta_f.has_value()) {
    angles.misalignment = FoldedMisalignment(*angles.theta_c, *angles.theta_f);
  }
  angles.misalignment_3d = MajorAxisMisalignment(fabric, options.degeneracy_tolerance);
  return angles;
}

// The part of box (ix, iz) inside `space` [m^3], clipped along each frame axis that lies along a
// world axis on which the space is not periodic. Bit-identical to the whole box's volume when
// nothing is clipped (`inside` then stays exactly 1).
double BoxVolumeInside(const CoarseGrainGrid& grid, int ix, int iz,
                       const std::optional<VoronoiContainer>& space) {
  const double whole = grid.box_size.prod();
  if (!space.has_value()) return whole;
  const Eigen::Vector3d center_W =
      grid.frame.origin_W +
      grid.frame.rotation_WF * Eigen::Vector3d(grid.x_values[ix], grid.y_center, grid.z_values[iz]);
  double inside = 1.0;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d axis_W = grid.frame.rotation_WF.col(k);
    for (int a = 0; a < 3; ++a) {
      if (space->periodic[a] || std::abs(axis_W[a]) < kAlongAxisComponent) continue;
      const double half = 0.5 * grid.box_size[k];
      const double low = center_W[a] - half, high = center_W[a] + half;
      if (low >= space->min[a] && high <= space->max[a]) continue;
      inside *= std::max(0.0, std::min(high, space->max[a]) - std::max(low, space->min[a])) /
                (high - low);
    }
  }
  return whole * inside;
}

}  // namespace

absl::StatusOr<CoarseGrainGrid> DrumCentreGrid(const Frame& frame, double mean_diameter,
                                               double x_first, double x_last, double max_depth) {
  if (!(mean_diameter > 0.0) || !(x_last >= x_first) || !(max_depth >= 0.0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "DrumCentreGrid: need d̄ > 0, x_last >= x_first and max_depth >= 0; got d̄ = ",
        mean_diameter, " m, x = [", x_first, ", ", x_last, "] m, max_depth = ", max_depth, " m"));
  }
  CoarseGrainGrid grid;
  grid.frame = frame;
  grid.x_values = Steps(x_first, x_last, mean_diameter);
  grid.z_values = Steps(0.0, max_depth, mean_diameter);
  // §3.3: L_y = 20 d̄, L_x = L_z = 2 d̄.
  grid.box_size = Eigen::Vector3d(2.0, 20.0, 2.0) * mean_diameter;
  return grid;
}

absl::StatusOr<CoarseGrainAccumulator> CoarseGrainAccumulator::Create(
    const CoarseGrainGrid& grid, const CoarseGrainOptions& options) {
  absl::Status status = ValidateFrame(grid.frame);
  if (!status.ok()) return status;
  status = CheckIncreasing(grid.x_values, "x_values");
  if (!status.ok()) return status;
  status = CheckIncreasing(grid.z_values, "z_values");
  if (!status.ok()) return status;
  if (!(grid.box_size.minCoeff() > 0.0)) {
    return absl::InvalidArgumentError("grid.box_size must be > 0 m on every axis");
  }
  if (!(options.mean_diameter > 0.0) || !(options.solid_density > 0.0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "CoarseGrainOptions: mean_diameter (", options.mean_diameter, " m) and solid_density (",
        options.solid_density, " kg/m^3) must be > 0"));
  }
  if (options.drum_angular_speed.has_value() && !(*options.drum_angular_speed > 0.0)) {
    return absl::InvalidArgumentError("CoarseGrainOptions.drum_angular_speed must be > 0 rad/s");
  }
  const int u = options.flow_plane_u, v = options.flow_plane_v;
  if (u < 0 || u > 2 || v < 0 || v > 2 || u == v) {
    return absl::InvalidArgumentError(absl::StrCat(
        "CoarseGrainOptions: flow plane axes must be two distinct of 0, 1, 2; got ", u, ", ", v));
  }
  return CoarseGrainAccumulator(grid, options);
}

std::pair<int, int> CoarseGrainAccumulator::CoveringRange(const std::vector<double>& centers,
                                                          double half, double value) {
  // Boxes with |value − center| <= half: centers in [value − half, value + half].
  const int begin = static_cast<int>(
      std::lower_bound(centers.begin(), centers.end(), value - half) - centers.begin());
  const int end = static_cast<int>(
      std::upper_bound(centers.begin(), centers.end(), value + half) - centers.begin());
  return {begin, end};
}

absl::Status CoarseGrainAccumulator::Add(const Snapshot& snapshot) {
  absl::Status status = ValidateSnapshotArrays(snapshot);
  if (!status.ok()) return status;
  const ParticleFrame& particles = snapshot.particles;
  const ContactFrame& contacts = snapshot.contacts;
  const Frame& frame = grid_.frame;
  const Eigen::Vector3d half = 0.5 * grid_.box_size;

  absl::StatusOr<std::vector<int>> contact_counts =
      ContactCountPerParticle(snapshot, options_.contact_filter);
  if (!contact_counts.ok()) return contact_counts.status();
  std::vector<std::optional<double>> cells;
  std::vector<double> solid;
  if (options_.compute_volume_fraction) {
    absl::StatusOr<std::vector<std::optional<double>>> computed =
        RadicalVoronoiCellMeasures(snapshot, options_.voronoi_container);
    if (!computed.ok()) return computed.status();
    cells = *std::move(computed);
    absl::StatusOr<std::vector<double>> measures =
        ParticleSolidMeasures(snapshot, options_.solid_density);
    if (!measures.ok()) return measures.status();
    solid = *std::move(measures);
  }

  for (size_t i = 0; i < particles.size(); ++i) {
    if (!particles.is_fixed.empty() && particles.is_fixed[i]) continue;
    const Eigen::Vector3d p = frame.PositionInFrame(particles.positions[i]);
    if (std::abs(p.y() - grid_.y_center) > half.y()) continue;
    const auto [x_begin, x_end] = CoveringRange(grid_.x_values, half.x(), p.x());
    const auto [z_begin, z_end] = CoveringRange(grid_.z_values, half.z(), p.z());
    if (x_begin >= x_end || z_begin >= z_end) continue;
    const double mass = particles.masses.empty() ? 1.0 : particles.masses[i];
    const Eigen::Vector3d velocity = frame.VelocityInFrame(particles.positions[i],
                                                           particles.velocities[i]);
    for (int iz = z_begin; iz < z_end; ++iz) {
      for (int ix = x_begin; ix < x_end; ++ix) {
        BoxSums& box = sums_[grid_.index(ix, iz)];
        box.particle_count += 1.0;
        box.mass += mass;
        box.momentum += mass * velocity;
        box.mass_speed_squared += mass * velocity.squaredNorm();
        box.contact_endpoints += (*contact_counts)[i];
        if (options_.compute_volume_fraction && cells[i].has_value()) {
          box.solid_volume += solid[i];
          box.cell_volume += *cells[i];
          ++box.volume_particles;
        }
      }
    }
  }

  // Contacts: filter once over the whole grid's extent, then bin by contact point.
  Region extent;
  extent.frame = frame;
  extent.center_F = Eigen::Vector3d(0.5 * (grid_.x_values.front() + grid_.x_values.back()),
                                    grid_.y_center,
                                    0.5 * (grid_.z_values.front() + grid_.z_values.back()));
  extent.size_F = grid_.box_size + Eigen::Vector3d(grid_.x_values.back() - grid_.x_values.front(),
                                                   0.0,
                                                   grid_.z_values.back() - grid_.z_values.front());
  absl::StatusOr<std::vector<int>> selected =
      ContactsInRegion(snapshot, extent, options_.contact_filter);
  if (!selected.ok()) return selected.status();
  std::vector<FabricAccumulator> snapshot_fabric(sums_.size());
  for (const int c : *selected) {
    const Eigen::Vector3d point = frame.PositionInFrame(contacts.points[c]);
    const auto [x_begin, x_end] = CoveringRange(grid_.x_values, half.x(), point.x());
    const auto [z_begin, z_end] = CoveringRange(grid_.z_values, half.z(), point.z());
    const Eigen::Vector3d force = frame.VectorInFrame(ContactForce(contacts, c));
    const Eigen::Matrix3d moment =
        ContactStressMoment(force, frame.VectorInFrame(contacts.branch_vectors[c]));
    const Eigen::Vector3d normal = frame.VectorInFrame(contacts.normals[c]);
    // |f| = sqrt(f_n² + f_t²) (eq. 3.1).
    const double magnitude =
        std::hypot(contacts.normal_forces[c].norm(), contacts.tangential_forces[c].norm());
    for (int iz = z_begin; iz < z_end; ++iz) {
      for (int ix = x_begin; ix < x_end; ++ix) {
        BoxSums& box = sums_[grid_.index(ix, iz)];
        box.stress_moment += moment;
        box.fabric.Add(normal, magnitude);
        snapshot_fabric[grid_.index(ix, iz)].Add(normal, magnitude);
      }
    }
  }
  for (size_t b = 0; b < sums_.size(); ++b) {
    if (snapshot_fabric[b].contact_count == 0) continue;
    const absl::StatusOr<FabricTensors> fabric = snapshot_fabric[b].Finish();
    if (!fabric.ok()) continue;
    const FlowPlaneAngles angles = AnglesInFlowPlane(*fabric, options_);
    if (angles.misalignment.has_value()) {
      sums_[b].snapshot_misalignment_sum += *angles.misalignment;
      ++sums_[b].snapshot_misalignment_count;
    }
    if (angles.misalignment_3d.has_value()) {
      sums_[b].snapshot_misalignment_3d_sum += *angles.misalignment_3d;
      ++sums_[b].snapshot_misalignment_3d_count;
    }
  }
  ++snapshot_count_;
  return absl::OkStatus();
}

absl::StatusOr<CoarseGrainedFields> CoarseGrainAccumulator::Finish() const {
  if (snapshot_count_ == 0) {
    return absl::FailedPreconditionError("CoarseGrain: no snapshots were added");
  }
  CoarseGrainedFields fields;
  fields.grid = grid_;
  fields.snapshot_count = snapshot_count_;
  fields.boxes.resize(sums_.size());
  for (int iz = 0; iz < grid_.z_count(); ++iz) {
    for (int ix = 0; ix < grid_.x_count(); ++ix) {
      const BoxSums& sums = sums_[grid_.index(ix, iz)];
      BoxFields& box = fields.boxes[grid_.index(ix, iz)];
      box.x = grid_.x_values[ix];
      box.z = grid_.z_values[iz];
      box.volume = BoxVolumeInside(grid_, ix, iz, options_.particle_space);
      box.mean_particle_count = sums.particle_count / snapshot_count_;
      if (sums.mass > 0.0) {
        const Eigen::Vector3d velocity = sums.momentum / sums.mass;
        box.velocity = velocity;
        box.speed = velocity.norm();
        box.velocity_fluctuation =
            std::sqrt(std::max(0.0, sums.mass_speed_squared / sums.mass - velocity.squaredNorm()));
      }
      if (sums.particle_count > 0.0) {
        box.coordination_number = sums.contact_endpoints / sums.particle_count;
      }
      if (sums.volume_particles > 0 && sums.cell_volume > 0.0) {
        box.volume_fraction = sums.solid_volume / sums.cell_volume;
      }
      if (sums.fabric.contact_count > 0 && box.volume > 0.0) {
        const Eigen::Matrix3d sigma = sums.stress_moment / (box.volume * snapshot_count_);
        box.stress = sigma;
        absl::StatusOr<StressInvariants> invariants = ComputeStressInvariants(sigma, 3);
        if (invariants.ok()) {
          box.stress_deviator = invariants->deviator;
          box.pressure = invariants->pressure;
          box.shear_stress = invariants->shear_stress;
          box.friction_ratio = invariants->friction_ratio;
        }
        absl::StatusOr<FabricTensors> fabric = sums.fabric.Finish();
        if (fabric.ok()) {
          box.fabric = *fabric;
          const FlowPlaneAngles angles = AnglesInFlowPlane(*fabric, options_);
          box.theta_c = angles.theta_c;
          box.theta_f = angles.theta_f;
          box.misalignment = angles.misalignment;
          box.misalignment_3d = angles.misalignment_3d;
          if (const absl::StatusOr<double> a = DeviatoricAnisotropy(fabric->chi_c, 3); a.ok()) {
            box.contact_anisotropy = *a;
          }
          if (const absl::StatusOr<double> a = DeviatoricAnisotropy(fabric->chi_f, 3); a.ok()) {
            box.force_anisotropy = *a;
          }
          if (sums.snapshot_misalignment_count > 0) {
            box.misalignment_per_snapshot =
                sums.snapshot_misalignment_sum / sums.snapshot_misalignment_count;
          }
          if (sums.snapshot_misalignment_3d_count > 0) {
            box.misalignment_3d_per_snapshot =
                sums.snapshot_misalignment_3d_sum / sums.snapshot_misalignment_3d_count;
          }
        }
      }
    }
  }
  // Shear rate from the time-averaged velocity field (∂_y neglected, §3.3 (ii)).
  for (int iz = 0; iz < grid_.z_count(); ++iz) {
    for (int ix = 0; ix < grid_.x_count(); ++ix) {
      BoxFields& box = fields.boxes[grid_.index(ix, iz)];
      std::vector<std::optional<Eigen::Vector3d>> row, column;
      for (int k = 0; k < grid_.x_count(); ++k) row.push_back(fields.at(k, iz).velocity);
      for (int k = 0; k < grid_.z_count(); ++k) column.push_back(fields.at(ix, k).velocity);
      const std::optional<Eigen::Vector3d> d_dx =
          grid_.x_count() == 1 ? std::optional<Eigen::Vector3d>(Eigen::Vector3d::Zero())
                               : Derivative(row, grid_.x_values, ix);
      const std::optional<Eigen::Vector3d> d_dz =
          grid_.z_count() == 1 ? std::optional<Eigen::Vector3d>(Eigen::Vector3d::Zero())
                               : Derivative(column, grid_.z_values, iz);
      if (!d_dx.has_value() || !d_dz.has_value() || !box.velocity.has_value()) continue;
      Eigen::Matrix3d gradient = Eigen::Matrix3d::Zero();  // L_ij = ∂v_i/∂x_j
      gradient.col(0) = *d_dx;
      gradient.col(2) = *d_dz;
      const Eigen::Matrix3d rate = 0.5 * (gradient + gradient.transpose());
      const Eigen::Matrix3d deviator = rate - rate.trace() / 3.0 * Eigen::Matrix3d::Identity();
      const double magnitude = std::sqrt(2.0 * deviator.squaredNorm());
      box.shear_rate = rate;
      box.shear_rate_deviator = deviator;
      box.shear_rate_magnitude = magnitude;
      if (box.stress_deviator.has_value()) {
        box.codirectionality_misalignment =
            CodirectionalityMisalignment(*box.stress_deviator, deviator);
      }
      if (box.pressure.has_value() && *box.pressure > 0.0) {
        box.inertial_number =
            magnitude * options_.mean_diameter * std::sqrt(options_.solid_density / *box.pressure);
      }
      if (options_.drum_angular_speed.has_value()) {
        // Ω = ω/2π turns per second; |γ̇^d|/2Ω = |γ̇^d| π/ω.
        box.local_deformation = magnitude * kPi / *options_.drum_angular_speed;
      }
    }
  }
  return fields;
}

absl::StatusOr<CoarseGrainedFields> CoarseGrain(const std::vector<Snapshot>& snapshots,
                                                const CoarseGrainGrid& grid,
                                                const CoarseGrainOptions& options) {
  absl::StatusOr<CoarseGrainAccumulator> accumulator =
      CoarseGrainAccumulator::Create(grid, options);
  if (!accumulator.ok()) return accumulator.status();
  for (const Snapshot& snapshot : snapshots) {
    const absl::Status status = accumulator->Add(snapshot);
    if (!status.ok()) return status;
  }
  return accumulator->Finish();
}

std::vector<WidthAverage> WidthAveraged(
    const CoarseGrainedFields& fields,
    const std::function<std::optional<double>(const BoxFields&)>& field) {
  std::vector<WidthAverage> rows;
  for (int iz = 0; iz < fields.grid.z_count(); ++iz) {
    WidthAverage row;
    row.z = fields.grid.z_values[iz];
    double sum = 0.0, sum_squares = 0.0;
    for (int ix = 0; ix < fields.grid.x_count(); ++ix) {
      const std::optional<double> value = field(fields.at(ix, iz));
      if (!value.has_value()) continue;
      sum += *value;
      sum_squares += *value * *value;
      ++row.count;
    }
    if (row.count > 0) {
      row.mean = sum / row.count;
      row.spread = std::sqrt(std::max(0.0, sum_squares / row.count - *row.mean * *row.mean));
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace granular::analysis
