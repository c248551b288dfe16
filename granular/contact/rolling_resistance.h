// rolling_resistance.h -- rolling-resistance torques (the thesis needs mu_r = 0.03 in the drum,
// App. C.2, and finds mu_r ~ 0.07 from column collapse, App. C.1). SI units.
//
// EPSD2: elastic-plastic spring-dashpot of Ai et al. (2011) as in LIGGGHTS' `epsd2`:
//   k_r = 2.25 k_n mu_r^2 R*^2,   M_r <- M_r - k_r omega_rel dt,   |M_r| <= mu_r R* |f_n|.
// CONSTANT_TORQUE: M_r = -mu_r R* |f_n| omega_rel/|omega_rel| (model A of Ai et al.).
// omega_rel = omega_1 - omega_2 projected on the tangent plane. The torque returned acts on
// body 1; body 2 receives its negative.
#ifndef GRANULAR_CONTACT_ROLLING_RESISTANCE_H_
#define GRANULAR_CONTACT_ROLLING_RESISTANCE_H_

#include <cmath>

#include "Eigen/Core"
#include "granular/contact/hooke_contact.h"
#include "granular/contact/pair_parameters.h"

namespace granular {

[[gnu::always_inline]] inline Eigen::Vector3d RollingResistanceTorque(const PairParameters& params,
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

#endif  // GRANULAR_CONTACT_ROLLING_RESISTANCE_H_
