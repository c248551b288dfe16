// measurements.h -- measured data a diagnosis compares against, in a format a scientist can
// write by hand (studies/sim2real/README.md, "Measurement files"):
//
//   # comments and blank lines are ignored
//   observable,condition,coordinate,value,uncertainty,split
//   angle_of_repose_deg,thesis_column,,13.87,0.576,calibration
//   profile_height_m,tall,0.00450,0.01234,0.00060,validation
//
// `coordinate` is empty for scalar observables; `uncertainty` is the standard uncertainty
// (one sd, > 0) in the value's unit; `split` is calibration or validation. A text-proto
// MeasurementSidecar (proto/sim2real.proto) next to it, <stem>.sidecar.pbtxt, gives citation,
// source and units; every observable in the CSV must be declared there.
#ifndef STUDIES_SIM2REAL_MEASUREMENTS_H_
#define STUDIES_SIM2REAL_MEASUREMENTS_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "proto/sim2real.pb.h"

namespace granular::sim2real {

enum class Split { kCalibration, kValidation };

struct Measurement {
  std::string observable;
  std::string condition;
  bool has_coordinate = false;
  double coordinate = 0.0;
  double value = 0.0;
  double uncertainty = 0.0;
  Split split = Split::kCalibration;
};

struct MeasurementSet {
  std::vector<Measurement> rows;
  proto::MeasurementSidecar sidecar;
};

// Errors name the file, line and column.
absl::StatusOr<std::vector<Measurement>> ParseMeasurementCsv(const std::string& text,
                                                             const std::string& source_name);
// Reads `csv_path` and its sidecar (<csv without .csv>.sidecar.pbtxt); checks that every
// observable is declared in the sidecar.
absl::StatusOr<MeasurementSet> LoadMeasurements(const std::string& csv_path);
std::string SidecarPath(const std::string& csv_path);

std::string FormatMeasurementCsv(const std::vector<Measurement>& rows);
const char* SplitName(Split split);

}  // namespace granular::sim2real

#endif  // STUDIES_SIM2REAL_MEASUREMENTS_H_
