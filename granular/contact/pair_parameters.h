// pair_parameters.h -- the resolved coefficients of one material pair's contact law. SI units.
#ifndef GRANULAR_CONTACT_PAIR_PARAMETERS_H_
#define GRANULAR_CONTACT_PAIR_PARAMETERS_H_

namespace granular {

enum class RollingModel { kNone, kEpsd2, kConstantTorque };

struct PairParameters {
  double normal_stiffness = 0.0;       // k_n [N/m]
  double tangential_stiffness = 0.0;   // k_t [N/m]
  // Either a fixed gamma_n [kg/s] (absolute damping) or, when `restitution` > 0 and
  // `absolute_normal_damping` < 0, gamma_n from e and the contact's effective mass.
  double absolute_normal_damping = -1.0;
  double restitution = 1.0;
  double tangential_damping = 0.0;     // gamma_t [kg/s]
  double sliding_friction = 0.0;       // mu
  double rolling_friction = 0.0;       // mu_r
  double rolling_damping_ratio = 0.0;  // epsd viscous rolling damping ratio
  RollingModel rolling_model = RollingModel::kNone;
};

}  // namespace granular

#endif  // GRANULAR_CONTACT_PAIR_PARAMETERS_H_
