#include "granular/contact/rolling_resistance.h"

#include <cmath>

namespace granular {

Eigen::Vector3d RollingResistanceTorque(const PairParameters& params,
                                        const Eigen::Vector3d& normal,
                                        const Eigen::Vector3d& relative_angular_velocity,
                                        double effective_radius, double normal_force_magnitude,
                                        double dt, ContactHistory& history) {
  if (params.rolling_model == RollingModel::kNone || params.rolling_friction <= 0.0) {
    return Eigen::Vector3d::Zero();
  }
  const Eigen::Vector3d rolling_rate =
      relative_angular_velocity - relative_angular_velocity.dot(normal) * normal;
  const double torque_cap =
      params.rolling_friction * effective_radius * std::abs(normal_force_magnitude);

  if (params.rolling_model == RollingModel::kConstantTorque) {
    const double rate = rolling_rate.norm();
    // Below this rate the direction is numerically meaningless; the torque would only chatter.
    constexpr double kMinimumRollingRate = 1e-12;  // [rad/s]
    if (rate < kMinimumRollingRate) return Eigen::Vector3d::Zero();
    return -torque_cap / rate * rolling_rate;
  }

  // EPSD2: keep the spring torque in the tangent plane as the contact frame turns.
  Eigen::Vector3d& spring_torque = history.rolling_torque;
  spring_torque -= spring_torque.dot(normal) * normal;
  const double rolling_stiffness = 2.25 * params.normal_stiffness * params.rolling_friction *
                                   params.rolling_friction * effective_radius * effective_radius;
  spring_torque -= rolling_stiffness * dt * rolling_rate;
  const double spring_sq = spring_torque.squaredNorm();
  if (spring_sq > torque_cap * torque_cap) {
    spring_torque *= torque_cap / std::sqrt(spring_sq);
  }
  return spring_torque;
}

}  // namespace granular
