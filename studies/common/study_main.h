// study_main.h -- the shared main() of every study binary: flags, config validation, the run,
// the study's own observables, HDF5 output, and golden checking or writing.
//
// A study provides only its observable extractor; everything else is common so every study
// behaves the same from the command line.
#ifndef STUDIES_COMMON_STUDY_MAIN_H_
#define STUDIES_COMMON_STUDY_MAIN_H_

#include <functional>
#include <map>
#include <string>

#include "absl/status/statusor.h"
#include "granular/sim/study_runner.h"
#include "proto/study.pb.h"

namespace granular {

using ObservableExtractor = std::function<absl::StatusOr<std::map<std::string, double>>(
    const proto::Study& study, const RunRecord& record)>;

// Scalar observables (HDF5 /results, goldens, the printed summary) plus text files (CSV
// tables) written beside the run file as <run file without .h5>.<key>, e.g. key "profiles.csv".
struct StudyResults {
  std::map<std::string, double> scalars;
  std::map<std::string, std::string> text_files;
};

using ResultsExtractor =
    std::function<absl::StatusOr<StudyResults>(const proto::Study& study, const RunRecord& record)>;

struct StudyDefinition {
  std::string name;
  std::string default_config;  // runfiles-relative path used when --config is not given
  ObservableExtractor extract;
  // Optional; when set it is used instead of `extract` and may also return tables.
  ResultsExtractor extract_results;
};

int StudyMain(int argc, char** argv, const StudyDefinition& definition);

}  // namespace granular

#endif  // STUDIES_COMMON_STUDY_MAIN_H_
