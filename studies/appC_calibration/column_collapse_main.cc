// Column collapse (thesis App. C.1): fill a tube on a bead-glued plate, lift it, measure the
// angle of repose. `bazel run //studies/appC_calibration:column_collapse`.
#include "granular/common/status_macros.h"
#include "studies/appC_calibration/column_collapse_observables.h"
#include "studies/common/study_main.h"

int main(int argc, char** argv) {
  granular::StudyDefinition definition;
  definition.name = "column_collapse";
  definition.default_config = "studies/appC_calibration/configs/column_collapse_ci.pbtxt";
  definition.extract = [](const granular::proto::Study& study, const granular::RunRecord& record)
      -> absl::StatusOr<std::map<std::string, double>> {
    const double plate_z = 0.0;  // the plate wall lies at z = 0 in every config
    ASSIGN_OR_RETURN(const granular::Snapshot final, record.frames.ReadLast());
    // Test fixtures stop mid-collapse, where no pile exists to measure yet.
    const auto skip = study.analysis_parameters().find("skip_repose");
    if (skip != study.analysis_parameters().end() && skip->second != 0.0) {
      return std::map<std::string, double>{
          {"final_time_s", final.time},
          {"contact_count", record.time_series.samples.back()[6]}};
    }
    auto observables =
        granular::ColumnCollapseObservables(final, plate_z, record.info.mean_diameter);
    if (observables.ok()) {
      (*observables)["final_time_s"] = final.time;
      (*observables)["contact_count"] = record.time_series.samples.back()[6];
    }
    return observables;
  };
  return granular::StudyMain(argc, argv, definition);
}
