// study_runner.h -- runs a Study's stages with progress reporting, output records, guards and
// checkpoint/restart.
#ifndef GRANULAR_SIM_STUDY_RUNNER_H_
#define GRANULAR_SIM_STUDY_RUNNER_H_

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "granular/io/run_metadata.h"
#include "granular/io/snapshot.h"
#include "granular/sim/build_system.h"
#include "granular/sim/frame_store.h"
#include "proto/study.pb.h"

namespace granular {

struct RunOptions {
  std::string base_dir = ".";      // resolves relative data-file paths
  int threads = 0;                 // overrides integrator.threads when > 0
  std::string checkpoint_path;     // empty = no checkpoints
  // Where the frames go. With checkpoints: always the spool `<checkpoint_path>.frames`, kept
  // beside the checkpoint (a restart needs it). Without: this path when set, as an anonymous
  // spool (unlinked at once, gone with the record), else memory. FrameSpoolPath() says which.
  std::string frame_spool_path;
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

// The runner's time-series columns, in the order of every sample (analyses index them by
// position: 0 is the kinetic energy, 3-5 the centre of mass, 6 the contact count).
const std::vector<std::string>& RunTimeSeriesNames();

struct RunRecord {
  BuildInfo info;
  FrameStore frames;  // the last one is the final state
  TimeSeries time_series;
  int64_t steps = 0;
  int64_t particle_steps = 0;
  double wall_seconds = 0.0;
  bool aborted = false;          // abort_after_step reached
  // Per stage started, in order: the time it began [s] and what ended it ("duration",
  // "kinetic_energy", "steady"; "" while it runs or when the run was aborted in it).
  std::vector<double> stage_start_times_s;
  std::vector<std::string> stage_end_reasons;
};

// When the stage of this name began in the run; nullopt if the study has no such stage or the
// run never reached it.
std::optional<double> StageStartTime(const proto::Study& study, const RunRecord& record,
                                     const std::string& stage_name);

// When a study's sampling began: analysis_parameters["sample_start_time_s"] where the config
// fixes it, else when its stage named "sample" began (the stage before may end on a steady
// stop). An error naming both when neither is known.
absl::StatusOr<double> SamplingStartTime(const proto::Study& study, const RunRecord& record);

// The stage records in a run file's metadata (keys "stage.<name>.start_time_s", exact to the
// bit, and "stage.<name>.ended_by"), so a re-analysis sees where each stage began.
void PutStageRecords(const proto::Study& study, const RunRecord& record, RunMetadata& metadata);
// Fills record.stage_start_times_s / stage_end_reasons for the stages the metadata names, in
// the study's order, up to the first it lacks (a run file written before stages were recorded
// yields none).
void GetStageRecords(const proto::Study& study, const RunMetadata& metadata, RunRecord& record);

// The spool a run with `checkpoint_path` keeps its frames in.
std::string FrameSpoolPath(const std::string& checkpoint_path);

absl::StatusOr<RunRecord> RunStudy(const proto::Study& study, const RunOptions& options);

}  // namespace granular

#endif  // GRANULAR_SIM_STUDY_RUNNER_H_
