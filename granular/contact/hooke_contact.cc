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

}  // namespace granular
