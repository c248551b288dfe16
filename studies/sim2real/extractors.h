// extractors.h -- observable extractors the diagnosis runs on simulated data: each study's own
// procedure, asked for exactly the (observable, coordinate) pairs that were measured.
#ifndef STUDIES_SIM2REAL_EXTRACTORS_H_
#define STUDIES_SIM2REAL_EXTRACTORS_H_

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "granular/sim/study_runner.h"
#include "proto/study.pb.h"

namespace granular::sim2real {

struct ObservableRequest {
  std::string observable;
  bool has_coordinate = false;
  double coordinate = 0.0;  // in the observable's coordinate unit (SI)
};

// Returns one value per request, in order; fails on an unknown observable.
using Extractor = std::function<absl::StatusOr<std::vector<double>>(
    const proto::Study& study, const RunRecord& record,
    const std::vector<ObservableRequest>& requests)>;

void RegisterExtractor(const std::string& name, Extractor extractor);
// Fails naming the registered extractors when `name` is unknown.
absl::StatusOr<Extractor> FindExtractor(const std::string& name);

// Adapts an extractor of scalar observables (a study's map<string, double>) to requests
// without coordinates.
Extractor ScalarExtractor(
    std::function<absl::StatusOr<std::map<std::string, double>>(const proto::Study&,
                                                                const RunRecord&)> scalars);

}  // namespace granular::sim2real

#endif  // STUDIES_SIM2REAL_EXTRACTORS_H_
