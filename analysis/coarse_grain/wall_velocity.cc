#include "analysis/coarse_grain/wall_velocity.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace granular::analysis {

WallBandOptions DefaultWallBands(const Frame& frame, const Eigen::Vector3d& wall_point_W,
                                 const Eigen::Vector3d& wall_normal_W, double mean_diameter,
                                 double max_depth) {
  WallBandOptions options;
  options.frame = frame;
  options.wall_point_W = wall_point_W;
  options.wall_normal_W = wall_normal_W;
  options.wall_distance = 2.0 * mean_diameter;
  options.band_length_y = 20.0 * mean_diameter;
  options.band_height_z = 2.0 * mean_diameter;
  for (int k = 0; k * mean_diameter <= max_depth + 0.5 * mean_diameter; ++k) {
    options.z_values.push_back(k * mean_diameter);
  }
  return options;
}

absl::StatusOr<WallBandAccumulator> WallBandAccumulator::Create(const WallBandOptions& options) {
  const absl::Status status = ValidateFrame(options.frame);
  if (!status.ok()) return status;
  if (!(options.wall_distance > 0.0) || !(options.band_length_y > 0.0) ||
      !(options.band_height_z > 0.0) || options.wall_normal_W.norm() == 0.0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "WallBandOptions: wall_distance (", options.wall_distance, " m), band_length_y (",
        options.band_length_y, " m), band_height_z (", options.band_height_z,
        " m) must be > 0 and the wall normal non-zero"));
  }
  WallBandAccumulator accumulator;
  accumulator.options_ = options;
  const size_t bands = options.z_values.size();
  accumulator.sum_.assign(bands, 0.0);
  accumulator.snapshot_mean_sum_.assign(bands, 0.0);
  accumulator.snapshot_mean_squares_.assign(bands, 0.0);
  accumulator.samples_.assign(bands, 0);
  accumulator.snapshots_with_samples_.assign(bands, 0);
  return accumulator;
}

absl::Status WallBandAccumulator::Add(const Snapshot& snapshot) {
  const absl::Status status = ValidateSnapshotArrays(snapshot);
  if (!status.ok()) return status;
  const Eigen::Vector3d normal = options_.wall_normal_W.normalized();
  const size_t bands = options_.z_values.size();
  std::vector<double> this_sum(bands, 0.0);
  std::vector<int> this_count(bands, 0);
  const ParticleFrame& particles = snapshot.particles;
  for (size_t i = 0; i < particles.size(); ++i) {
    if (!particles.is_fixed.empty() && particles.is_fixed[i]) continue;
    if (std::abs((particles.positions[i] - options_.wall_point_W).dot(normal)) >
        options_.wall_distance) {
      continue;
    }
    const Eigen::Vector3d p = options_.frame.PositionInFrame(particles.positions[i]);
    if (std::abs(p.y() - options_.y_center) > 0.5 * options_.band_length_y) continue;
    const double v_y =
        options_.frame.VelocityInFrame(particles.positions[i], particles.velocities[i]).y();
    for (size_t k = 0; k < bands; ++k) {
      if (std::abs(p.z() - options_.z_values[k]) > 0.5 * options_.band_height_z) continue;
      this_sum[k] += v_y;
      ++this_count[k];
    }
  }
  for (size_t k = 0; k < bands; ++k) {
    if (this_count[k] == 0) continue;
    sum_[k] += this_sum[k];
    samples_[k] += this_count[k];
    const double band_mean = this_sum[k] / this_count[k];
    snapshot_mean_sum_[k] += band_mean;
    snapshot_mean_squares_[k] += band_mean * band_mean;
    ++snapshots_with_samples_[k];
  }
  ++snapshot_count_;
  return absl::OkStatus();
}

absl::StatusOr<std::vector<WallBandVelocity>> WallBandAccumulator::Finish() const {
  if (snapshot_count_ == 0) {
    return absl::FailedPreconditionError("NearWallVelocityProfile: no snapshots");
  }
  const size_t bands = options_.z_values.size();
  std::vector<WallBandVelocity> profile(bands);
  for (size_t k = 0; k < bands; ++k) {
    profile[k].z = options_.z_values[k];
    profile[k].sample_count = samples_[k];
    if (samples_[k] > 0) profile[k].mean_downstream_velocity = sum_[k] / samples_[k];
    const int m = snapshots_with_samples_[k];
    if (m >= 2) {
      const double mean = snapshot_mean_sum_[k] / m;
      // Sample standard deviation over snapshots.
      profile[k].temporal_spread =
          std::sqrt(std::max(0.0, (snapshot_mean_squares_[k] - m * mean * mean) / (m - 1)));
    }
  }
  return profile;
}

absl::StatusOr<std::vector<WallBandVelocity>> NearWallVelocityProfile(
    const std::vector<Snapshot>& snapshots, const WallBandOptions& options) {
  absl::StatusOr<WallBandAccumulator> accumulator = WallBandAccumulator::Create(options);
  if (!accumulator.ok()) return accumulator.status();
  for (const Snapshot& snapshot : snapshots) {
    const absl::Status status = accumulator->Add(snapshot);
    if (!status.ok()) return status;
  }
  return accumulator->Finish();
}

}  // namespace granular::analysis
