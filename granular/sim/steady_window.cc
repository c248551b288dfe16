#include "granular/sim/steady_window.h"

#include <cmath>
#include <limits>

#include "Eigen/Geometry"
#include "granular/common/constants.h"

namespace granular {

double TiltAboutAxisDeg(const Eigen::Vector3d& point, const Eigen::Vector3d& axis_point,
                        const Eigen::Vector3d& axis, const Eigen::Vector3d& gravity) {
  const Eigen::Vector3d unit_axis = axis.normalized();
  const Eigen::Vector3d down = (gravity - gravity.dot(unit_axis) * unit_axis).normalized();
  Eigen::Vector3d offset = point - axis_point;
  offset -= offset.dot(unit_axis) * unit_axis;
  const double sine = down.cross(offset).dot(unit_axis);
  const double cosine = down.dot(offset);
  return std::atan2(sine, cosine) / kDegreesToRadians;
}

std::optional<WindowChange> TrailingWindowChange(const std::vector<double>& times_s,
                                                 const std::vector<double>& tilt_deg,
                                                 const std::vector<double>& kinetic_energy_j,
                                                 double window_s) {
  if (times_s.empty() || tilt_deg.size() != times_s.size() ||
      kinetic_energy_j.size() != times_s.size() || !(window_s > 0.0)) {
    return std::nullopt;
  }
  const double last = times_s.back();
  const double start = last - window_s;
  const double middle = last - 0.5 * window_s;
  if (times_s.front() > start) return std::nullopt;
  double tilt_sum[2] = {0.0, 0.0}, energy_sum[2] = {0.0, 0.0};
  int count[2] = {0, 0};
  for (size_t k = times_s.size(); k-- > 0;) {
    if (times_s[k] <= start) break;
    const int half = times_s[k] <= middle ? 0 : 1;
    tilt_sum[half] += tilt_deg[k];
    energy_sum[half] += kinetic_energy_j[k];
    ++count[half];
  }
  if (count[0] < 2 || count[1] < 2) return std::nullopt;
  WindowChange change;
  change.earlier_samples = count[0];
  change.later_samples = count[1];
  change.tilt_change_deg = tilt_sum[1] / count[1] - tilt_sum[0] / count[0];
  const double earlier_energy = energy_sum[0] / count[0];
  const double later_energy = energy_sum[1] / count[1];
  if (earlier_energy > 0.0) {
    change.kinetic_energy_relative_change = later_energy / earlier_energy - 1.0;
  } else {
    change.kinetic_energy_relative_change =
        later_energy > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
  }
  return change;
}

bool IsSteady(const WindowChange& change, double max_tilt_change_deg,
              double max_kinetic_energy_relative_change) {
  return std::abs(change.tilt_change_deg) <= max_tilt_change_deg &&
         std::abs(change.kinetic_energy_relative_change) <= max_kinetic_energy_relative_change;
}

}  // namespace granular
