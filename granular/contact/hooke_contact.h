// hooke_contact.h -- linear spring-dashpot normal force with a Coulomb-capped tangential spring
// (thesis eq. 2.2-2.4, §3.3, App. C) and the collision-time formulas that go with it. SI units.
//
// Sign conventions: `normal` points from body 2 to body 1; forces returned act on body 1;
// `relative_velocity` is v1 - v2 at the contact point, so v_n = relative_velocity . normal is
// negative while approaching.
#ifndef GRANULAR_CONTACT_HOOKE_CONTACT_H_
#define GRANULAR_CONTACT_HOOKE_CONTACT_H_

#include <cmath>

#include "Eigen/Core"
#include "granular/contact/pair_parameters.h"

namespace granular {

// Normal damping coefficient that makes a binary linear collision return restitution e:
//   gamma_n = -2 ln(e) sqrt(m* k_n / (pi^2 + ln^2 e))     (thesis §3.3).
// e in (0, 1]; e = 1 gives 0.
double NormalDampingFromRestitution(double restitution, double effective_mass,
                                    double normal_stiffness);

// Duration of a binary collision of the damped linear oscillator:
//   t_c = pi / sqrt(k_n/m* - gamma_n^2 / (4 m*^2)).
double DampedCollisionTime(double effective_mass, double normal_stiffness, double gamma_n);

// Stability bound used by validation: the undamped period fraction, t_c(gamma = 0) = pi
// sqrt(m*/k_n). Velocity Verlet is stable for dt < 2/omega = (2/pi) t_c; we refuse anything
// above t_c / 5, well inside, because accuracy degrades long before stability is lost.
double UndampedCollisionTime(double effective_mass, double normal_stiffness);

// Per-contact state kept between steps: the accumulated tangential spring Delta s [m] and the
// rolling-spring torque [N m] (epsd2).
struct ContactHistory {
  Eigen::Vector3d tangential_displacement = Eigen::Vector3d::Zero();
  Eigen::Vector3d rolling_torque = Eigen::Vector3d::Zero();

  // The same state seen from the contact's other body: both springs change sign.
  ContactHistory SeenFromOtherBody() const {
    return {-tangential_displacement, -rolling_torque};
  }
};

struct ContactGeometry {
  Eigen::Vector3d normal;             // unit, from body 2 to body 1
  double overlap;                     // delta >= 0 [m]
  Eigen::Vector3d relative_velocity;  // v1 - v2 at the contact point [m/s]
  double effective_mass;              // m* = m1 m2 / (m1 + m2) [kg]
};

struct ContactForce {
  Eigen::Vector3d normal_force;      // on body 1 [N]
  Eigen::Vector3d tangential_force;  // on body 1 [N]
  double normal_magnitude;           // f_n . n [N]; negative while the dashpot pulls
};

// Advances `history` by one step `dt` and returns the force on body 1.
//   f_n = (k_n delta - gamma_n v_n) n
//   Delta s <- R(Delta s) + v_t dt,   f_t = -k_t Delta s - gamma_t v_t,   |f_t| <= mu |f_n|
// where R projects the old spring onto the new tangent plane keeping its length (the contact
// frame rotates with the bodies). At the Coulomb cap the spring is reset so k_t |Delta s|
// equals the cap (slip), as in LIGGGHTS.
// Inline: this is the innermost kernel of the pair loop.
[[gnu::always_inline]] inline ContactForce HookeContactForce(const PairParameters& params, const ContactGeometry& geometry,
                               double dt, ContactHistory& history) {
  const Eigen::Vector3d& n = geometry.normal;
  const double normal_speed = geometry.relative_velocity.dot(n);
  const Eigen::Vector3d tangential_velocity = geometry.relative_velocity - normal_speed * n;

  double gamma_n = params.absolute_normal_damping;
  if (gamma_n < 0.0) {
    gamma_n = params.restitution_damping_factor >= 0.0
                  ? params.restitution_damping_factor *
                        std::sqrt(geometry.effective_mass * params.normal_stiffness)
                  : NormalDampingFromRestitution(params.restitution, geometry.effective_mass,
                                                 params.normal_stiffness);
  }
  const double normal_magnitude =
      params.normal_stiffness * geometry.overlap - gamma_n * normal_speed;

  ContactForce result;
  result.normal_force = normal_magnitude * n;
  result.normal_magnitude = normal_magnitude;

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

#endif  // GRANULAR_CONTACT_HOOKE_CONTACT_H_
