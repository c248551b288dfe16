// study_runner.h -- runs a Study's stages with progress reporting, output records, guards and
// checkpoint/restart.
#ifndef GRANULAR_SIM_STUDY_RUNNER_H_
#define GRANULAR_SIM_STUDY_RUNNER_H_

#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "granular/io/snapshot.h"
#include "granular/sim/build_system.h"
#include "proto/study.pb.h"

namespace granular {

struct RunOptions {
  std::string base_dir = ".";      // resolves relative data-file paths
  int threads = 0;                 // overrides integrator.threads when > 0
  std::string checkpoint_path;     // empty = no checkpoints
  bool restart = false;            // continue from checkpoint_path
  // Progress on stderr: a live line on a terminal, else one summary line at the end.
  bool quiet = false;
  // For tests of restart: stop (as if killed) right after this step; -1 = run to the end.
  int64_t abort_after_step = -1;
};

struct TimeSeries {
  std::vector<std::string> names;
  std::vector<double> times;                 // [s]
  std::vector<std::vector<double>> samples;  // samples[k][name index]
};

struct RunRecord {
  BuildInfo info;
  std::vector<Snapshot> frames;  // the last one is the final state
  TimeSeries time_series;
  int64_t steps = 0;
  int64_t particle_steps = 0;
  double wall_seconds = 0.0;
  bool aborted = false;          // abort_after_step reached
};

absl::StatusOr<RunRecord> RunStudy(const proto::Study& study, const RunOptions& options);

}  // namespace granular

#endif  // GRANULAR_SIM_STUDY_RUNNER_H_
