// drum_front_observables.h -- the sim2real adapter of the drum calibration's own observables
// (studies/appC_calibration/drum_calibration_observables.h, thesis App. C.2): what a camera at
// the front glass of a walled drum measures, asked for as the diagnosis's (observable,
// coordinate) pairs (the `drum_front` extractor of extractors.h):
//
//   theta_d_deg, theta_d_sd_deg, front_velocity_max_m_per_s,
//   front_velocity_decay_length_diameters, ...  the calibration's scalars, unchanged (a scalar the
//                                       calibration could not compute, e.g. the decay length
//                                       when its fit failed, is an error, not a silent value);
//   front_velocity_m_per_s (coordinate z [m])   v_yw at depth z below the drum axis, measured
//                                       perpendicular to the mean surface in the frame turning
//                                       with the drum: linear between the calibration's bands
//                                       (centres every d̄, each 2 d̄ deep). A z outside the bands,
//                                       or next to a band with no grains (above the surface or
//                                       below the mantle), is an error naming z.
#ifndef STUDIES_SIM2REAL_DRUM_FRONT_OBSERVABLES_H_
#define STUDIES_SIM2REAL_DRUM_FRONT_OBSERVABLES_H_

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "granular/sim/study_runner.h"
#include "proto/study.pb.h"

namespace granular::sim2real {

struct FrontVelocityBand {
  double z = 0.0;                // [m]
  std::optional<double> v_yw;    // [m/s]; empty when the band held no grain
};

// Parses the calibration's front_velocity_csv (z_over_d, v_yw_m_per_s, ...), z scaled by d̄.
absl::StatusOr<std::vector<FrontVelocityBand>> ParseFrontVelocityCsv(const std::string& csv,
                                                                     double mean_diameter);

// v_yw at z, linear between the two bands around it (see the header comment for the errors).
absl::StatusOr<double> FrontVelocityAt(const std::vector<FrontVelocityBand>& bands, double z);

struct DrumFrontObservables {
  std::map<std::string, double> scalars;   // the calibration's, unchanged
  std::vector<FrontVelocityBand> bands;    // v_yw(z)
};

// Runs the calibration's analysis (AnalyseDrumCalibration) on the run's sampling frames.
absl::StatusOr<DrumFrontObservables> AnalyseDrumFront(const proto::Study& study,
                                                      const RunRecord& record);

}  // namespace granular::sim2real

#endif  // STUDIES_SIM2REAL_DRUM_FRONT_OBSERVABLES_H_
