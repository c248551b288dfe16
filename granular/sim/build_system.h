// build_system.h -- turns a validated Study into a ready DemSystem: materials and pair table,
// stiffness and time step from the thesis's scalings, walls, and particles from their sources.
#ifndef GRANULAR_SIM_BUILD_SYSTEM_H_
#define GRANULAR_SIM_BUILD_SYSTEM_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "granular/sim/dem_system.h"
#include "proto/study.pb.h"

namespace granular {

// Derived quantities worth printing and recording with the run.
struct BuildInfo {
  double mean_diameter = 0.0;      // d̄ [m]
  double mean_mass = 0.0;          // m̄ [kg]
  double normal_stiffness = 0.0;   // k_n [N/m]
  double collision_time = 0.0;     // t_c of two mean particles [s]
  double time_step = 0.0;          // [s]
  int32_t free_particles = 0;
  int32_t fixed_particles = 0;
};

struct BuiltSystem {
  std::unique_ptr<DemSystem> system;
  BuildInfo info;
};

// `base_dir` resolves relative data-file paths. Fails with a field-named error when a value is
// only found invalid here (e.g. a time step above the contact law's stability bound).
absl::StatusOr<BuiltSystem> BuildSystem(const proto::Study& study, const std::string& base_dir,
                                        int threads_override = 0);

}  // namespace granular

#endif  // GRANULAR_SIM_BUILD_SYSTEM_H_
