// Whether a run may continue from a checkpoint written under another config.
//
// It may when the continued run is bit-identical to a fresh run of the new config: the two
// configs differ at most in output.path and in the duration_s of stages the checkpoint has not
// finished, the stage the checkpoint lies in has not yet run as long as its new duration, and
// the time series is sampled at a set interval (its default interval follows the planned length
// of the run). This is how a finished run's sampling window is lengthened from its last
// checkpoint instead of being run again from the start.
#ifndef GRANULAR_SIM_RESTART_CONFIG_H_
#define GRANULAR_SIM_RESTART_CONFIG_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "proto/study.pb.h"

namespace granular {

struct CheckpointPosition {
  int32_t stage = 0;           // the stage the checkpoint lies in (stages_size() once all ended)
  int64_t steps_in_stage = 0;  // steps that stage had run when the checkpoint was written
  double time_step_s = 0.0;
};

// A stage's length in steps, as the runner counts it (at least one step).
int64_t StageStepCount(const proto::Stage& stage, double time_step_s);

// On success, one line per changed stage duration ("stage 'sample': duration_s 5 -> 15"), empty
// when the configs are the same. The error says what differs and what a restart may change.
absl::StatusOr<std::vector<std::string>> CheckRestartConfig(const proto::Study& written,
                                                            const proto::Study& current,
                                                            const CheckpointPosition& position);

}  // namespace granular

#endif  // GRANULAR_SIM_RESTART_CONFIG_H_
