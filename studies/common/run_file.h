// A study's run file (HDF5, granular/io layout) written from a RunRecord, and the RunRecord
// read back from one, so any study's analysis can be re-run on a finished run without
// simulating it again.
#ifndef STUDIES_COMMON_RUN_FILE_H_
#define STUDIES_COMMON_RUN_FILE_H_

#include <map>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "granular/io/hdf5_reader.h"
#include "granular/sim/study_runner.h"
#include "proto/study.pb.h"

namespace granular {

// Writes the frames, the time series, `observables` as /results and the metadata a
// re-analysis needs (config text, seed, Δt, k_n and d̄ to 17 digits, the stage records).
absl::Status WriteRunFile(const std::string& path, const proto::Study& study,
                          const std::string& config_text, const RunRecord& record,
                          const std::map<std::string, double>& observables);

// The study a re-analysis of the run applies: the config embedded in the run file, or the one
// at `config_path` when that is not empty (to change analysis settings after the fact).
absl::StatusOr<proto::Study> StudyForRun(const RunReader& reader, const std::string& config_path);

// The record an analysis sees: the frames, the runner's time series in its column order
// (RunTimeSeriesNames; an error naming one the file lacks), the stage records of `study`
// and BuildInfo's time step, normal stiffness and mean diameter (what the run file keeps of
// it). Step counts and timings are not in a run file and stay zero. The frames are read from
// `reader` as the analysis visits them (a paper-scale run's do not fit in memory), so `reader`
// must outlive the record.
absl::StatusOr<RunRecord> ReadRunRecord(const RunReader& reader, const proto::Study& study);

}  // namespace granular

#endif  // STUDIES_COMMON_RUN_FILE_H_
