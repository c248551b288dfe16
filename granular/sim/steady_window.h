// steady_window.h -- is a run steady over the trailing window of its time series? The rule of
// the rotating drum's stationarity test (studies/ch3_rotating_drum/README.md), applied while the
// run goes on, so a spin-up can end when the flow has settled instead of after a fixed turn.
#ifndef GRANULAR_SIM_STEADY_WINDOW_H_
#define GRANULAR_SIM_STEADY_WINDOW_H_

#include <optional>
#include <vector>

#include "Eigen/Core"

namespace granular {

// Angle of `point` about the axis through `axis_point` along `axis`, in the plane normal to the
// axis, from the downward direction of `gravity` there; positive right-handed about `axis`
// [deg, in (-180, 180]]. In a half-filled drum turning about `axis`, the free beads' centre of
// mass sits at this angle when the bed's surface is tilted by it. `axis` need not be unit;
// gravity must have a component normal to it.
double TiltAboutAxisDeg(const Eigen::Vector3d& point, const Eigen::Vector3d& axis_point,
                        const Eigen::Vector3d& axis, const Eigen::Vector3d& gravity);

struct WindowChange {
  double tilt_change_deg = 0.0;  // mean over the later half minus mean over the earlier half
  // Mean kinetic energy of the later half over that of the earlier half, minus 1 (0 when both
  // are zero; infinite when only the earlier one is).
  double kinetic_energy_relative_change = 0.0;
  int earlier_samples = 0;
  int later_samples = 0;
};

// The window is (t_last - window_s, t_last], split at its middle; samples exactly on the split
// belong to the earlier half. nullopt while the series does not reach back a whole window
// (t_0 > t_last - window_s) or either half has fewer than two samples. The three series are
// parallel and ordered in time.
std::optional<WindowChange> TrailingWindowChange(const std::vector<double>& times_s,
                                                 const std::vector<double>& tilt_deg,
                                                 const std::vector<double>& kinetic_energy_j,
                                                 double window_s);

bool IsSteady(const WindowChange& change, double max_tilt_change_deg,
              double max_kinetic_energy_relative_change);

}  // namespace granular

#endif  // GRANULAR_SIM_STEADY_WINDOW_H_
