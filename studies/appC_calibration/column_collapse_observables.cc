#include "studies/appC_calibration/column_collapse_observables.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "absl/strings/str_cat.h"
#include "granular/common/constants.h"

namespace granular {
namespace {

constexpr double kLowerFraction = 0.2;  // of the pile height: above the toe
constexpr double kUpperFraction = 0.8;  // below the crest
// Sub-windows of the flank for the rule's sensitivity: the thesis does not say which part of
// the photographed slope it read.
constexpr double kHalfFraction = 0.5;
constexpr double kNearCrestFraction = 0.9;

// Least-squares slope of y against x.
double Slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sy += y[k];
    sxx += x[k] * x[k];
    sxy += x[k] * y[k];
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// One flank of a silhouette `top` (heights above the base, bins of `bin_width` from `low`):
// the slope that runs down from the crest, walked outwards (`step` -1 or +1) until the toe, the
// first bin below kLowerFraction of `height`. Beads beyond the toe -- a stray pair stacked out
// on the plate -- are not part of the slope a photograph shows, and one such bin inside the
// height window would swing the fit (paper scale, mu_r = 0.2: 5.4 deg on one flank against
// 13 deg on its neighbour). Fits the bins whose height lies in [lower, upper] x height.
struct FlankFit {
  int bins = 0;
  double angle_deg = 0.0;
};
FlankFit FitFlank(const std::vector<double>& top, int crest, int step, double height,
                  double lower, double upper, double low, double bin_width) {
  std::vector<double> xs, zs;
  for (int bin = crest + step; bin >= 0 && bin < static_cast<int>(top.size()); bin += step) {
    if (top[bin] < kLowerFraction * height) break;
    if (top[bin] < lower * height || top[bin] > upper * height) continue;
    xs.push_back(low + (bin + 0.5) * bin_width);
    zs.push_back(top[bin]);
  }
  FlankFit fit;
  fit.bins = static_cast<int>(xs.size());
  if (fit.bins >= 3) fit.angle_deg = std::atan(std::abs(Slope(xs, zs))) / kDegreesToRadians;
  return fit;
}

}  // namespace

absl::StatusOr<std::map<std::string, double>> ColumnCollapseObservables(const Snapshot& final,
                                                                        double plate_z,
                                                                        double mean_diameter) {
  const ParticleFrame& p = final.particles;
  std::vector<int> free;
  for (size_t i = 0; i < p.size(); ++i)
    if (!p.is_fixed[i]) free.push_back(static_cast<int>(i));
  if (free.size() < 20) {
    return absl::FailedPreconditionError(
        absl::StrCat("column collapse: only ", free.size(), " free particles, need >= 20"));
  }
  double floor_z = plate_z;
  double glued_top_sum = 0.0;
  int glued = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (!p.is_fixed[i]) continue;
    glued_top_sum += p.positions[i].z() + p.radii[i];
    ++glued;
  }
  if (glued > 0) floor_z = glued_top_sum / glued;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i : free) centroid += p.positions[i];
  centroid /= static_cast<double>(free.size());

  std::map<std::string, double> result;
  double angle_sum = 0.0;
  int flanks = 0;
  double pile_height = 0.0;
  // The same flanks fitted on their lower (20-50 %) and upper (50-90 %) halves: a concave
  // flank reads steeper near the crest. Reported only if every half has >= 3 bins.
  double lower_sum = 0.0, upper_sum = 0.0;
  bool halves_resolved = true;
  for (int axis = 0; axis < 2; ++axis) {
    // Silhouette: top of the highest particle in each bin along `axis`.
    double low = 1e300, high = -1e300;
    for (int i : free) {
      low = std::min(low, p.positions[i][axis] - p.radii[i]);
      high = std::max(high, p.positions[i][axis] + p.radii[i]);
    }
    const int bins = std::max(1, static_cast<int>(std::ceil((high - low) / mean_diameter)));
    std::vector<double> top(bins, -1e300);
    for (int i : free) {
      const int bin = std::min(bins - 1, static_cast<int>((p.positions[i][axis] - low) / mean_diameter));
      top[bin] = std::max(top[bin], p.positions[i].z() + p.radii[i] - floor_z);
    }
    const double height = *std::max_element(top.begin(), top.end());
    pile_height = std::max(pile_height, height);
    const int crest = static_cast<int>(std::max_element(top.begin(), top.end()) - top.begin());
    for (int side = 0; side < 2; ++side) {
      const int step = side == 0 ? -1 : 1;
      const FlankFit fit = FitFlank(top, crest, step, height, kLowerFraction, kUpperFraction,
                                    low, mean_diameter);
      if (fit.bins < 3) {
        return absl::FailedPreconditionError(absl::StrCat(
            "column collapse: flank ", side, " along axis ", axis, " has ", fit.bins,
            " silhouette bins between ", kLowerFraction, " and ", kUpperFraction,
            " of the pile height; need >= 3 (pile too small?)"));
      }
      result[absl::StrCat("flank_angle_", axis == 0 ? "x" : "y", side == 0 ? "_low" : "_high",
                          "_deg")] = fit.angle_deg;
      angle_sum += fit.angle_deg;
      ++flanks;
      const FlankFit lower = FitFlank(top, crest, step, height, kLowerFraction, kHalfFraction,
                                      low, mean_diameter);
      const FlankFit upper = FitFlank(top, crest, step, height, kHalfFraction,
                                      kNearCrestFraction, low, mean_diameter);
      halves_resolved = halves_resolved && lower.bins >= 3 && upper.bins >= 3;
      lower_sum += lower.angle_deg;
      upper_sum += upper.angle_deg;
    }
  }
  double runout = 0.0;
  for (int i : free) {
    const Eigen::Vector3d offset = p.positions[i] - centroid;
    runout = std::max(runout, std::hypot(offset.x(), offset.y()) + p.radii[i]);
  }
  result["angle_of_repose_deg"] = angle_sum / flanks;
  if (halves_resolved) {
    result["angle_of_repose_lower_half_deg"] = lower_sum / flanks;
    result["angle_of_repose_upper_half_deg"] = upper_sum / flanks;
  }
  result["pile_height_m"] = pile_height;
  result["runout_radius_m"] = runout;
  result["free_particles"] = static_cast<double>(free.size());
  double center_height = 0.0;
  for (int i : free) center_height += p.positions[i].z() - plate_z;
  result["center_of_mass_height_m"] = center_height / free.size();
  result["pile_base_height_m"] = floor_z;
  return result;
}

}  // namespace granular
