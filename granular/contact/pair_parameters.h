// pair_parameters.h -- the resolved coefficients of one material pair's contact law. SI units.
#ifndef GRANULAR_CONTACT_PAIR_PARAMETERS_H_
#define GRANULAR_CONTACT_PAIR_PARAMETERS_H_

#include <cmath>

namespace granular {

enum class RollingModel { kNone, kEpsd2, kConstantTorque };

struct PairParameters {
  // Returns a copy with restitution_damping_factor filled in.
  PairParameters WithCachedDamping() const;

  double normal_stiffness = 0.0;       // k_n [N/m]
  double tangential_stiffness = 0.0;   // k_t [N/m]
  // Either a fixed gamma_n [kg/s] (absolute damping) or, when `restitution` > 0 and
  // `absolute_normal_damping` < 0, gamma_n from e and the contact's effective mass.
  double absolute_normal_damping = -1.0;
  double restitution = 1.0;
  // beta(e) = -2 ln e / sqrt(pi^2 + ln^2 e), so gamma_n = beta sqrt(m* k_n). Filled from
  // `restitution` by PairTable (and by WithCachedDamping) so the pair loop takes no logarithm;
  // negative = not cached, computed on the fly.
  double restitution_damping_factor = -1.0;
  double tangential_damping = 0.0;     // gamma_t [kg/s]
  double sliding_friction = 0.0;       // mu
  double rolling_friction = 0.0;       // mu_r
  double rolling_damping_ratio = 0.0;  // epsd viscous rolling damping ratio
  RollingModel rolling_model = RollingModel::kNone;
};

inline PairParameters PairParameters::WithCachedDamping() const {
  PairParameters cached = *this;
  if (restitution > 0.0 && restitution <= 1.0) {
    constexpr double kPiSquared = 9.869604401089358;
    const double log_e = std::log(restitution);
    cached.restitution_damping_factor = -2.0 * log_e / std::sqrt(kPiSquared + log_e * log_e);
  }
  return cached;
}

}  // namespace granular

#endif  // GRANULAR_CONTACT_PAIR_PARAMETERS_H_
