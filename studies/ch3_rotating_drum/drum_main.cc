// Rotating drum (thesis ch. 3): fill, spin up, sample; coarse-grained fields, layer depths and
// μ(I) at the drum centre. `bazel run //studies/ch3_rotating_drum:rotating_drum` runs the ci
// golden config; --config picks any of configs/ (see README.md).
#include "studies/ch3_rotating_drum/drum_observables.h"
#include "studies/common/study_main.h"

int main(int argc, char** argv) {
  granular::StudyDefinition definition;
  definition.name = "ch3_rotating_drum";
  definition.default_config =
      "studies/ch3_rotating_drum/configs/drum_periodic_w33.69_ci.pbtxt";
  definition.extract_results = [](const granular::proto::Study& study,
                                   const granular::RunRecord& record)
      -> absl::StatusOr<granular::StudyResults> {
    absl::StatusOr<granular::DrumAnalysis> analysis = granular::AnalyseDrumRun(study, record);
    if (!analysis.ok()) return analysis.status();
    granular::StudyResults results;
    results.scalars = analysis->scalars;
    results.text_files = analysis->tables;
    return results;
  };
  return granular::StudyMain(argc, argv, definition);
}
