#include "studies/sim2real/drum_front_observables.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/match.h"

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "studies/appC_calibration/drum_calibration_observables.h"

namespace granular::sim2real {

absl::StatusOr<std::vector<FrontVelocityBand>> ParseFrontVelocityCsv(const std::string& csv,
                                                                     double mean_diameter) {
  std::vector<std::string> lines = absl::StrSplit(csv, '\n', absl::SkipWhitespace());
  if (lines.empty() || !absl::StartsWith(lines.front(), "z_over_d,v_yw_m_per_s")) {
    return absl::InvalidArgumentError(
        "front velocity table: expected the header 'z_over_d,v_yw_m_per_s,...'");
  }
  std::vector<FrontVelocityBand> bands;
  for (size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> fields = absl::StrSplit(lines[i], ',');
    double z_over_d = 0.0, v = 0.0;
    if (fields.size() < 2 || !absl::SimpleAtod(fields[0], &z_over_d)) {
      return absl::InvalidArgumentError(
          absl::StrCat("front velocity table: bad row ", i, ": '", lines[i], "'"));
    }
    FrontVelocityBand band;
    band.z = z_over_d * mean_diameter;
    if (!fields[1].empty()) {
      if (!absl::SimpleAtod(fields[1], &v)) {
        return absl::InvalidArgumentError(
            absl::StrCat("front velocity table: bad v_yw in row ", i, ": '", fields[1], "'"));
      }
      band.v_yw = v;
    }
    bands.push_back(band);
  }
  return bands;
}

absl::StatusOr<double> FrontVelocityAt(const std::vector<FrontVelocityBand>& bands, double z) {
  // Band centres are computed as k·d̄ and printed as z/d̄; the tolerance absorbs that rounding so
  // a request on a centre reads that band alone.
  constexpr double kRelativeTolerance = 1e-9;
  for (size_t k = 0; k + 1 < bands.size(); ++k) {
    const double z0 = bands[k].z, z1 = bands[k + 1].z;
    const double slack = kRelativeTolerance * (z1 - z0);
    if (z < z0 - slack || z > z1 + slack) continue;
    const auto empty = [&](double at) -> absl::StatusOr<double> {
      return absl::FailedPreconditionError(absl::StrCat(
          "front_velocity_m_per_s at z = ", z, " m: the band at z = ", at,
          " m holds no grain (above the surface or below the mantle)"));
    };
    if (std::abs(z - z0) <= slack) {
      return bands[k].v_yw ? absl::StatusOr<double>(*bands[k].v_yw) : empty(z0);
    }
    if (std::abs(z - z1) <= slack) {
      return bands[k + 1].v_yw ? absl::StatusOr<double>(*bands[k + 1].v_yw) : empty(z1);
    }
    if (!bands[k].v_yw) return empty(z0);
    if (!bands[k + 1].v_yw) return empty(z1);
    const double t = (z - z0) / (z1 - z0);
    return (1.0 - t) * *bands[k].v_yw + t * *bands[k + 1].v_yw;
  }
  return absl::OutOfRangeError(absl::StrCat(
      "front_velocity_m_per_s at z = ", z, " m is outside the bands [",
      bands.empty() ? 0.0 : bands.front().z, ", ", bands.empty() ? 0.0 : bands.back().z, "] m"));
}

absl::StatusOr<DrumFrontObservables> AnalyseDrumFront(const proto::Study& study,
                                                      const RunRecord& record) {
  absl::StatusOr<DrumCalibration> calibration = AnalyseDrumCalibration(study, record);
  if (!calibration.ok()) return calibration.status();
  auto bands = ParseFrontVelocityCsv(calibration->front_velocity_csv, record.info.mean_diameter);
  if (!bands.ok()) return bands.status();
  return DrumFrontObservables{std::move(calibration->scalars), std::move(*bands)};
}

}  // namespace granular::sim2real
