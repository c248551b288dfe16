// Shared by the restart tests: byte-for-byte comparison of two runs, and a run killed between
// checkpoints and restarted from the file it left.
#ifndef GRANULAR_TESTS_RESTART_TESTING_H_
#define GRANULAR_TESTS_RESTART_TESTING_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "granular/sim/study_runner.h"
#include "proto/study.pb.h"

namespace granular {

// Every frame's particles and contacts, the time series and the stage records, byte for byte
// (gtest expectations; `what` names the comparison in failures).
void ExpectSameRun(const RunRecord& a, const RunRecord& b, const std::string& what);

// Runs `study` writing checkpoints to options.checkpoint_path, stops it after step
// `abort_after_step` (as a SIGKILL between checkpoints would), and continues it from the
// checkpoint it left. An error if the run was not stopped there or left no checkpoint.
absl::StatusOr<RunRecord> KillAndRestart(const proto::Study& study, RunOptions options,
                                         int64_t abort_after_step);

}  // namespace granular

#endif  // GRANULAR_TESTS_RESTART_TESTING_H_
