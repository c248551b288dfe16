#include "granular/sim/restart_config.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "google/protobuf/util/message_differencer.h"

namespace granular {
namespace {

// The parts of a config a restart may not change: every stage duration from `first_open_stage`
// on and the output file's name (which no step reads) are cleared.
proto::Study FixedPart(const proto::Study& study, int32_t first_open_stage) {
  proto::Study fixed = study;
  fixed.mutable_output()->clear_path();
  for (int k = std::max(0, first_open_stage); k < fixed.stages_size(); ++k) {
    fixed.mutable_stages(k)->clear_duration_s();
  }
  return fixed;
}

// The first field in which the two differ ("modified: seed: 1 -> 4"), nullopt when none does.
std::optional<std::string> FirstDifference(const proto::Study& a, const proto::Study& b) {
  std::string report;
  google::protobuf::util::MessageDifferencer differencer;
  differencer.ReportDifferencesToString(&report);
  if (differencer.Compare(a, b)) return std::nullopt;
  const std::vector<std::string> lines = absl::StrSplit(report, '\n', absl::SkipEmpty());
  return lines.empty() ? std::string("a field differs") : lines.front();
}

}  // namespace

int64_t StageStepCount(const proto::Stage& stage, double time_step_s) {
  return std::max<int64_t>(1, std::llround(stage.duration_s() / time_step_s));
}

absl::StatusOr<std::vector<std::string>> CheckRestartConfig(const proto::Study& written,
                                                            const proto::Study& current,
                                                            const CheckpointPosition& position) {
  if (const std::optional<std::string> difference = FirstDifference(
          FixedPart(written, position.stage), FixedPart(current, position.stage))) {
    return absl::FailedPreconditionError(absl::StrCat(
        "written for a different config (", *difference,
        "); a restart may change only output.path and the duration_s of stages the checkpoint has "
        "not finished"));
  }
  std::vector<std::string> changes;
  for (int k = std::max(0, position.stage); k < current.stages_size(); ++k) {
    const proto::Stage& before = written.stages(k);
    const proto::Stage& after = current.stages(k);
    if (before.duration_s() == after.duration_s()) continue;
    changes.push_back(absl::StrFormat("stage '%s': duration_s %.9g -> %.9g s", after.name(),
                                      before.duration_s(), after.duration_s()));
    if (k == position.stage &&
        StageStepCount(after, position.time_step_s) <= position.steps_in_stage) {
      return absl::FailedPreconditionError(absl::StrFormat(
          "stages[%s].duration_s = %.9g s: the checkpoint lies %.9g s into that stage, so a "
          "restart needs a duration longer than that",
          after.name(), after.duration_s(), position.steps_in_stage * position.time_step_s));
    }
  }
  if (!changes.empty() && current.output().time_series_interval_s() <= 0.0) {
    return absl::FailedPreconditionError(
        "output.time_series_interval_s is unset, so the time series' interval follows the "
        "planned length of the run and a stage cannot change length on restart; set it (> 0) "
        "in the config the run began with");
  }
  return changes;
}

}  // namespace granular
