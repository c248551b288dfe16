#include "analysis/repose/pile_angle.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "absl/strings/str_cat.h"
#include "analysis/fit/least_squares.h"

namespace granular::analysis {

absl::StatusOr<PileAngle> PileReposeAngle(const std::vector<Eigen::Vector3d>& positions,
                                          const std::vector<double>& radii,
                                          const PileAngleOptions& options) {
  if (positions.size() != radii.size() || positions.empty()) {
    return absl::InvalidArgumentError(absl::StrCat("PileReposeAngle: ", positions.size(),
                                                   " positions and ", radii.size(), " radii"));
  }
  if (options.up.norm() == 0.0) {
    return absl::InvalidArgumentError("PileReposeAngle: `up` must be non-zero");
  }
  if (!(0.0 <= options.lower_fraction && options.lower_fraction < options.upper_fraction &&
        options.upper_fraction <= 1.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("PileReposeAngle: need 0 <= lower_fraction < upper_fraction <= 1, got ",
                     options.lower_fraction, ", ", options.upper_fraction));
  }
  const Eigen::Vector3d up = options.up.normalized();
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  if (options.center_W.has_value()) {
    center = *options.center_W;
  } else {
    for (const Eigen::Vector3d& p : positions) center += p / positions.size();
  }
  Eigen::Vector3d across = options.wedge_normal - options.wedge_normal.dot(up) * up;
  if (options.geometry == PileGeometry::kWedge) {
    if (across.norm() == 0.0) {
      return absl::InvalidArgumentError("PileReposeAngle: wedge_normal must not be vertical");
    }
    across.normalize();
  }
  double mean_diameter = 0.0;
  for (const double r : radii) mean_diameter += 2.0 * r / radii.size();
  const double bin_width = options.bin_width.value_or(mean_diameter);
  if (!(bin_width > 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("PileReposeAngle: bin width must be > 0 m, got ", bin_width));
  }
  // Height map: the top particle of each horizontal square cell (edge bin_width) is a
  // surface particle, at its own horizontal distance s. The cells have a fixed area, so every
  // bin in s sees the surface with the same sampling (a per-bin maximum would not: conical
  // bins hold ∝ s particles and their maximum would drift upwards with s).
  Eigen::Vector3d e1 = up.unitOrthogonal();
  if (options.geometry == PileGeometry::kWedge) e1 = across;
  const Eigen::Vector3d e2 = up.cross(e1);
  struct SurfacePoint {
    double top = -HUGE_VAL;
    double distance = 0.0;
  };
  std::map<std::pair<int64_t, int64_t>, SurfacePoint> height_map;
  double lowest_bottom = HUGE_VAL;
  for (size_t i = 0; i < positions.size(); ++i) {
    const Eigen::Vector3d offset = positions[i] - center;
    const double height = offset.dot(up);
    const Eigen::Vector3d horizontal = offset - height * up;
    const std::pair<int64_t, int64_t> cell = {
        static_cast<int64_t>(std::floor(horizontal.dot(e1) / bin_width)),
        static_cast<int64_t>(std::floor(horizontal.dot(e2) / bin_width))};
    SurfacePoint& point = height_map[cell];
    if (height + radii[i] > point.top) {
      point.top = height + radii[i];
      point.distance = options.geometry == PileGeometry::kConical
                           ? horizontal.norm()
                           : std::abs(horizontal.dot(across));
    }
    lowest_bottom = std::min(lowest_bottom, height - radii[i]);
  }
  // Mean surface height and mean s per bin in s.
  struct BinSums {
    double distance = 0.0, top = 0.0;
    int count = 0;
  };
  std::map<int, BinSums> sums_by_bin;
  for (const auto& [cell, point] : height_map) {
    BinSums& sums = sums_by_bin[static_cast<int>(point.distance / bin_width)];
    sums.distance += point.distance;
    sums.top += point.top;
    ++sums.count;
  }
  std::map<int, std::pair<double, double>> surface_by_bin;  // bin -> (mean s, mean top)
  for (const auto& [bin, sums] : sums_by_bin) {
    surface_by_bin[bin] = {sums.distance / sums.count, sums.top / sums.count};
  }
  const double base = options.base_height.value_or(lowest_bottom);
  double peak = -HUGE_VAL;
  for (const auto& [bin, point] : surface_by_bin) peak = std::max(peak, point.second);
  if (!(peak > base)) {
    return absl::FailedPreconditionError("PileReposeAngle: the pile has no height above its base");
  }
  const double low = base + options.lower_fraction * (peak - base);
  const double high = base + options.upper_fraction * (peak - base);
  std::vector<double> s, top;
  for (const auto& [bin, point] : surface_by_bin) {
    if (point.second < low || point.second > high) continue;
    s.push_back(point.first);
    top.push_back(point.second);
  }
  if (s.size() < 3) {
    return absl::FailedPreconditionError(absl::StrCat(
        "PileReposeAngle: only ", s.size(), " bins on the flank; need at least 3"));
  }
  absl::StatusOr<FitResult> fit = FitStraightLine(s, top);
  if (!fit.ok()) return fit.status();
  const double slope = fit->parameters[1];
  if (!(slope < 0.0)) {
    return absl::FailedPreconditionError(
        "PileReposeAngle: the flank does not descend away from the centre");
  }
  PileAngle result;
  result.angle = std::atan(-slope);
  // dθ/dslope = 1/(1 + slope²).
  result.angle_error = fit->standard_errors[1] / (1.0 + slope * slope);
  result.flank_bins = static_cast<int>(s.size());
  result.peak_height = peak;
  result.base_height = base;
  return result;
}

absl::StatusOr<PileAngle> PileReposeAngle(const Snapshot& snapshot,
                                          const PileAngleOptions& options) {
  const ParticleFrame& particles = snapshot.particles;
  if (particles.positions.size() != particles.size() || particles.radii.size() != particles.size()) {
    return absl::InvalidArgumentError("PileReposeAngle: snapshot particle arrays differ in size");
  }
  std::vector<Eigen::Vector3d> positions;
  std::vector<double> radii;
  for (size_t i = 0; i < particles.size(); ++i) {
    if (!particles.is_fixed.empty() && particles.is_fixed[i]) continue;
    positions.push_back(particles.positions[i]);
    radii.push_back(particles.radii[i]);
  }
  return PileReposeAngle(positions, radii, options);
}

}  // namespace granular::analysis
