// study_config.h -- reading and validating a Study text proto before anything runs.
//
// Every rejection names the field path, the value and the allowed range, e.g.
//   "materials[0].density_kg_per_m3 must be > 0 kg/m^3, got 0".
#ifndef GRANULAR_SIM_STUDY_CONFIG_H_
#define GRANULAR_SIM_STUDY_CONFIG_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "proto/study.pb.h"

namespace granular {

// Parses text-format `text` (unknown fields and syntax errors are errors naming line:column).
absl::StatusOr<proto::Study> ParseStudy(const std::string& text, const std::string& source_name);
// The file's text, for a caller that keeps it (a run file stores the config it ran).
absl::StatusOr<std::string> ReadStudyText(const std::string& path);
absl::StatusOr<proto::Study> LoadStudy(const std::string& path);

// Checks ranges and cross-references. Does not check the time step against the contact law's
// stability bound; that needs particle masses and is done by BuildSystem.
absl::Status ValidateStudy(const proto::Study& study);

}  // namespace granular

#endif  // GRANULAR_SIM_STUDY_CONFIG_H_
