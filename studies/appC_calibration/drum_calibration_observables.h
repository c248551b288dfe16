// drum_calibration_observables.h -- what the drum calibration (thesis App. C.2, Figs. C.2-C.3)
// measures through the front glass of a walled drum, by the experiment's own procedure:
//
//  * θ_d: each sampling frame is rendered as the high-speed camera sees it (analysis/repose:
//    dynamic_angle: 288 × 288 px at 0.1389 mm/px centred on the drum axis at the front glass,
//    beads within 2 d̄ of the glass; cut to 2 × surface_half_span when that is smaller, so a
//    small drum's image sees only the flat centre as the thesis's does), binarised, the topmost filled pixel of each column taken
//    as the surface and fitted by a line; θ_d = mean |angle| over frames, with its sd.
//  * v_yw(z): in the frame at the drum centre with y along the mean image surface (θ_d), z into
//    the bed, turning with the drum, the downstream velocity of the beads within 2 d̄ of the
//    front wall averaged in 20 d̄ × 2 d̄ bands every d̄ along z (analysis/coarse_grain:
//    wall_velocity); its maximum and the decay length λ_w of its exponential part
//    (analysis/layers: FitExponentialVelocityLayer from the depth of the maximum).
//
// The config must have a rotating wall "mantle" and a plane wall "front", and the analysis
// parameters of studies/ch3_rotating_drum (analysis_origin_x_m, ...; the sampling starts where
// the stage "sample" began unless analysis_parameters["sample_start_time_s"] says otherwise);
// the calibration runs the ch3 walled drum configs (W ≈ 21 d̄, wall friction 0.4) at the three
// experimental speeds 2.59, 5.73, 11.23 °/s.
#ifndef STUDIES_APPC_CALIBRATION_DRUM_CALIBRATION_OBSERVABLES_H_
#define STUDIES_APPC_CALIBRATION_DRUM_CALIBRATION_OBSERVABLES_H_

#include <map>
#include <string>

#include "absl/status/statusor.h"
#include "granular/sim/study_runner.h"
#include "proto/study.pb.h"

namespace granular {

struct DrumCalibration {
  std::map<std::string, double> scalars;
  std::string front_velocity_csv;  // z/d̄, v_yw [m/s], temporal sd, samples
  std::string angle_csv;           // time, θ_d per frame
};

absl::StatusOr<DrumCalibration> AnalyseDrumCalibration(const proto::Study& study,
                                                       const RunRecord& record);

}  // namespace granular

#endif  // STUDIES_APPC_CALIBRATION_DRUM_CALIBRATION_OBSERVABLES_H_
