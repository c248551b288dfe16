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

#include "Eigen/Core"
#include "granular/contact/hooke_contact.h"
#include "granular/contact/pair_parameters.h"

namespace granular {

Eigen::Vector3d RollingResistanceTorque(const PairParameters& params,
                                        const Eigen::Vector3d& normal,
                                        const Eigen::Vector3d& relative_angular_velocity,
                                        double effective_radius, double normal_force_magnitude,
                                        double dt, ContactHistory& history);

}  // namespace granular

#endif  // GRANULAR_CONTACT_ROLLING_RESISTANCE_H_
