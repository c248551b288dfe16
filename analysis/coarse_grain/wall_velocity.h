// wall_velocity.h -- near-wall downstream velocity profile v_yw(z) at the drum centre, as seen
// through the front glass (thesis Appendix C.2, Fig. C.3(b)-(c)). SI units.
//
// Particles whose centroid lies within `wall_distance` (2 d̄ in the thesis, "to best represent
// the glass beads captured by the camera") of the wall plane are taken; in the frame F rotating
// with the drum (y along the free surface) their v_y is averaged in bands |y − y_center| <=
// L_y/2, |z − z_k| <= L_z/2 (L_y = 20 d̄, L_z = 2 d̄) around points z_k spaced d̄ along z. The
// time average pools every particle sample of every snapshot; the spread is the standard
// deviation over snapshots of the per-snapshot band means (the error bars of Fig. C.3).
#ifndef ANALYSIS_COARSE_GRAIN_WALL_VELOCITY_H_
#define ANALYSIS_COARSE_GRAIN_WALL_VELOCITY_H_

#include <optional>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "analysis/region/region.h"
#include "granular/io/snapshot.h"

namespace granular::analysis {

struct WallBandOptions {
  Frame frame;
  Eigen::Vector3d wall_point_W = Eigen::Vector3d::Zero();   // a point on the wall plane
  Eigen::Vector3d wall_normal_W = Eigen::Vector3d::UnitX();  // plane normal (either sense)
  double wall_distance = 0.0;  // [m], e.g. 2 d̄
  std::vector<double> z_values;  // band centres [m] in F, e.g. every d̄
  double y_center = 0.0;       // [m]
  double band_length_y = 0.0;  // L_y [m], e.g. 20 d̄
  double band_height_z = 0.0;  // L_z [m], e.g. 2 d̄
};

// Thesis defaults for a given d̄: wall distance 2 d̄, bands 20 d̄ × 2 d̄, z from 0 to max_depth
// every d̄.
WallBandOptions DefaultWallBands(const Frame& frame, const Eigen::Vector3d& wall_point_W,
                                 const Eigen::Vector3d& wall_normal_W, double mean_diameter,
                                 double max_depth);

struct WallBandVelocity {
  double z = 0.0;
  std::optional<double> mean_downstream_velocity;  // v_yw [m/s]
  std::optional<double> temporal_spread;  // sd over snapshots of band means (needs >= 2)
  int sample_count = 0;                   // particle samples pooled
};

// The profile built one snapshot at a time, so a run's frames need not be in memory together.
class WallBandAccumulator {
 public:
  // Fails on bad options.
  static absl::StatusOr<WallBandAccumulator> Create(const WallBandOptions& options);
  // Fails on a snapshot whose arrays disagree in length. Fixed particles are excluded.
  absl::Status Add(const Snapshot& snapshot);
  // Fails when no snapshot was added.
  absl::StatusOr<std::vector<WallBandVelocity>> Finish() const;

 private:
  WallBandOptions options_;
  std::vector<double> sum_, snapshot_mean_sum_, snapshot_mean_squares_;
  std::vector<int> samples_, snapshots_with_samples_;
  int snapshot_count_ = 0;
};

// All snapshots at once (WallBandAccumulator over them). Fails on bad options or an empty
// snapshot list. Fixed particles are excluded.
absl::StatusOr<std::vector<WallBandVelocity>> NearWallVelocityProfile(
    const std::vector<Snapshot>& snapshots, const WallBandOptions& options);

}  // namespace granular::analysis

#endif  // ANALYSIS_COARSE_GRAIN_WALL_VELOCITY_H_
