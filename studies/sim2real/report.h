// report.h -- the diagnosis as a text table (stdout), a text-proto DiagnosisResult (machine
// readable) and a residual CSV that plot_residuals.py draws as one PNG per observable.
#ifndef STUDIES_SIM2REAL_REPORT_H_
#define STUDIES_SIM2REAL_REPORT_H_

#include <string>

#include "absl/status/status.h"
#include "proto/sim2real.pb.h"

namespace granular::sim2real {

std::string FormatReport(const proto::DiagnosisResult& result);
std::string ResidualCsv(const proto::DiagnosisResult& result);
absl::Status WriteText(const std::string& path, const std::string& text);

}  // namespace granular::sim2real

#endif  // STUDIES_SIM2REAL_REPORT_H_
