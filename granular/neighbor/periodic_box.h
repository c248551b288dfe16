// periodic_box.h -- the domain box and minimum-image shifts for periodic axes. SI units.
#ifndef GRANULAR_NEIGHBOR_PERIODIC_BOX_H_
#define GRANULAR_NEIGHBOR_PERIODIC_BOX_H_

#include <cmath>

#include "Eigen/Core"

namespace granular {

struct PeriodicBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  bool periodic[3] = {false, false, false};

  Eigen::Vector3d Length() const { return max - min; }

  // Maps a position back into [min, max) along periodic axes.
  Eigen::Vector3d Wrap(const Eigen::Vector3d& position) const {
    Eigen::Vector3d wrapped = position;
    for (int axis = 0; axis < 3; ++axis) {
      if (!periodic[axis]) continue;
      const double length = max[axis] - min[axis];
      wrapped[axis] -= length * std::floor((wrapped[axis] - min[axis]) / length);
      // floor can round a value just below max up to exactly max.
      if (wrapped[axis] >= max[axis]) wrapped[axis] -= length;
    }
    return wrapped;
  }

  // The image shift s (a multiple of the box lengths) minimising |a - b - s|.
  Eigen::Vector3d MinimumImageShift(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    Eigen::Vector3d shift = Eigen::Vector3d::Zero();
    for (int axis = 0; axis < 3; ++axis) {
      if (!periodic[axis]) continue;
      const double length = max[axis] - min[axis];
      shift[axis] = length * std::round((a[axis] - b[axis]) / length);
    }
    return shift;
  }
};

}  // namespace granular

#endif  // GRANULAR_NEIGHBOR_PERIODIC_BOX_H_
