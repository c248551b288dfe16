// pile_angle.h -- static angle of repose θ_r of a heap from particle positions (thesis
// Appendix C.1, column-collapse calibration, Fig. C.1). SI units, angles in radians.
//
// RULE. Heights h are measured along `up` from the pile centre; the horizontal distance s of a
// particle is its distance from the vertical axis through the centre (conical pile) or from the
// vertical plane through the centre with horizontal normal `wedge_normal` (wedge/ridge pile,
// both flanks folded together). The surface is a height map: the horizontal plane is cut into
// square cells of edge `bin_width`, and each cell's top particle (max h + r) is a surface point
// at its own s. Surface points are averaged in bins of s (width `bin_width`); fixed-area cells
// sample every bin alike (a plain per-bin maximum would not: conical bins hold ∝ s particles,
// so their maximum creeps up with s and flattens the fit). With base = the lowest particle
// bottom min(h − r) (or `base_height`) and peak = the highest bin surface, the flank is the set
// of bins
// whose surface lies between base + lower_fraction·(peak − base) and
// base + upper_fraction·(peak − base): this drops the flat centre plateau (near the peak) and
// the toe (near the floor). A straight line fitted to surface height vs s over the flank gives
// θ_r = atan(−slope), with its standard error from the fit scatter.
#ifndef ANALYSIS_REPOSE_PILE_ANGLE_H_
#define ANALYSIS_REPOSE_PILE_ANGLE_H_

#include <optional>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "granular/io/snapshot.h"

namespace granular::analysis {

enum class PileGeometry { kConical, kWedge };

struct PileAngleOptions {
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();  // against gravity
  PileGeometry geometry = PileGeometry::kConical;
  // A point on the pile axis (conical) or on its crest plane (wedge); absent: the horizontal
  // centroid of the particles.
  std::optional<Eigen::Vector3d> center_W;
  Eigen::Vector3d wedge_normal = Eigen::Vector3d::UnitX();  // horizontal, across the ridge
  // Bin width in s [m]; absent: the mean particle diameter.
  std::optional<double> bin_width;
  std::optional<double> base_height;  // [m] along `up` from the centre; absent: lowest bottom
  double lower_fraction = 0.15;
  double upper_fraction = 0.85;
};

struct PileAngle {
  double angle = 0.0;           // θ_r [rad]
  double angle_error = 0.0;     // standard error [rad]
  int flank_bins = 0;
  double peak_height = 0.0;     // [m] above the centre
  double base_height = 0.0;     // [m]
};

// Fails if fewer than 3 flank bins, on bad options, or if the flank does not descend.
absl::StatusOr<PileAngle> PileReposeAngle(const std::vector<Eigen::Vector3d>& positions,
                                          const std::vector<double>& radii,
                                          const PileAngleOptions& options = {});

// Over the snapshot's non-fixed particles.
absl::StatusOr<PileAngle> PileReposeAngle(const Snapshot& snapshot,
                                          const PileAngleOptions& options = {});

}  // namespace granular::analysis

#endif  // ANALYSIS_REPOSE_PILE_ANGLE_H_
