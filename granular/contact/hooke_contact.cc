#include "granular/contact/hooke_contact.h"

#include <cmath>

#include "granular/common/check.h"
#include "granular/common/constants.h"

namespace granular {

double NormalDampingFromRestitution(double restitution, double effective_mass,
                                    double normal_stiffness) {
  GRANULAR_DCHECK(restitution > 0.0 && restitution <= 1.0);
  const double log_e = std::log(restitution);
  return -2.0 * log_e * std::sqrt(effective_mass * normal_stiffness / (kPi * kPi + log_e * log_e));
}

double DampedCollisionTime(double effective_mass, double normal_stiffness, double gamma_n) {
  const double omega_sq = normal_stiffness / effective_mass -
                          gamma_n * gamma_n / (4.0 * effective_mass * effective_mass);
  GRANULAR_CHECK(omega_sq > 0.0, "overdamped contact has no collision time");
  return kPi / std::sqrt(omega_sq);
}

double UndampedCollisionTime(double effective_mass, double normal_stiffness) {
  return kPi * std::sqrt(effective_mass / normal_stiffness);
}

ContactForce HookeContactForce(const PairParameters& params, const ContactGeometry& geometry,
                               double dt, ContactHistory& history) {
  const Eigen::Vector3d& n = geometry.normal;
  const double normal_speed = geometry.relative_velocity.dot(n);
  const Eigen::Vector3d tangential_velocity = geometry.relative_velocity - normal_speed * n;

  const double gamma_n =
      params.absolute_normal_damping >= 0.0
          ? params.absolute_normal_damping
          : NormalDampingFromRestitution(params.restitution, geometry.effective_mass,
                                         params.normal_stiffness);
  const double normal_magnitude =
      params.normal_stiffness * geometry.overlap - gamma_n * normal_speed;

  ContactForce result;
  result.normal_force = normal_magnitude * n;

  // Rotate the stored spring into the current tangent plane, preserving its length.
  Eigen::Vector3d& spring = history.tangential_displacement;
  const double old_length_sq = spring.squaredNorm();
  if (old_length_sq > 0.0) {
    spring -= spring.dot(n) * n;
    const double new_length_sq = spring.squaredNorm();
    if (new_length_sq > 0.0) spring *= std::sqrt(old_length_sq / new_length_sq);
  }
  spring += tangential_velocity * dt;

  Eigen::Vector3d tangential_force =
      -params.tangential_stiffness * spring - params.tangential_damping * tangential_velocity;
  const double cap = params.sliding_friction * std::abs(normal_magnitude);
  const double tangential_sq = tangential_force.squaredNorm();
  if (tangential_sq > cap * cap) {
    if (tangential_sq > 0.0) {
      tangential_force *= cap / std::sqrt(tangential_sq);
    }
    // Slip: the spring carries the capped force (minus the dashpot share).
    if (params.tangential_stiffness > 0.0) {
      spring = -(tangential_force + params.tangential_damping * tangential_velocity) /
               params.tangential_stiffness;
    } else {
      spring.setZero();
    }
  }
  result.tangential_force = tangential_force;
  return result;
}

}  // namespace granular
