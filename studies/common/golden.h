// golden.h -- golden files: checked-in values a study's regression test compares against.
//
// A golden file is a text GoldenSet (proto/golden.proto): each quantity with its value, its
// tolerance and a one-line reason. Files are written only by MakeGolden from a run's results
// and a ToleranceSpec kept beside the study, never by hand.
#ifndef STUDIES_COMMON_GOLDEN_H_
#define STUDIES_COMMON_GOLDEN_H_

#include <map>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "proto/golden.pb.h"

namespace granular {

struct GoldenMismatch {
  std::string quantity;
  double expected = 0.0;
  double actual = 0.0;
  double allowed = 0.0;  // absolute + relative * |expected|
};

// Compares `results` with `golden`: every golden quantity must be present and within
// |actual - value| <= absolute_tolerance + relative_tolerance * |value|. A non-finite actual
// value always mismatches.
std::vector<GoldenMismatch> CompareWithGolden(const proto::GoldenSet& golden,
                                              const std::map<std::string, double>& results,
                                              std::vector<std::string>* missing);

// Ok, or FailedPrecondition listing each mismatch (quantity, expected, actual, allowed).
absl::Status CheckGolden(const proto::GoldenSet& golden,
                         const std::map<std::string, double>& results);

// A golden set from `results` for the quantities named in `spec`, carrying their tolerances
// and reasons. Every spec quantity must be in `results`.
absl::StatusOr<proto::GoldenSet> MakeGolden(const std::string& study, const std::string& config,
                                            const proto::ToleranceSpec& spec,
                                            const std::map<std::string, double>& results);

absl::StatusOr<proto::GoldenSet> ReadGoldenFile(const std::string& path);
absl::StatusOr<proto::ToleranceSpec> ReadToleranceSpec(const std::string& path);
absl::Status WriteGoldenFile(const std::string& path, const proto::GoldenSet& golden);

}  // namespace granular

#endif  // STUDIES_COMMON_GOLDEN_H_
