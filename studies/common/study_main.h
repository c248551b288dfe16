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

struct StudyDefinition {
  std::string name;
  std::string default_config;  // runfiles-relative path used when --config is not given
  ObservableExtractor extract;
};

int StudyMain(int argc, char** argv, const StudyDefinition& definition);

}  // namespace granular

#endif  // STUDIES_COMMON_STUDY_MAIN_H_
