// Drum calibration (thesis App. C.2): θ_d from rendered front-glass images and the near-glass
// velocity profile v_yw(z) of the walled drum (W ≈ 21 d̄, wall friction 0.4) at the three
// experimental speeds. Runs the ch3 drum configs: `bazel run
// //studies/appC_calibration:drum_calibration -- --config=$PWD/studies/ch3_rotating_drum/configs/
// drum_w21_mu0.4_w11.23_ci.pbtxt` (the calibration speed; 2.59 and 5.73 °/s validate).
#include "studies/appC_calibration/drum_calibration_observables.h"
#include "studies/common/study_main.h"

int main(int argc, char** argv) {
  granular::StudyDefinition definition;
  definition.name = "drum_calibration";
  definition.default_config = "studies/ch3_rotating_drum/configs/drum_w21_mu0.4_w11.23_ci.pbtxt";
  definition.extract_results = [](const granular::proto::Study& study,
                                   const granular::RunRecord& record)
      -> absl::StatusOr<granular::StudyResults> {
    absl::StatusOr<granular::DrumCalibration> calibration =
        granular::AnalyseDrumCalibration(study, record);
    if (!calibration.ok()) return calibration.status();
    granular::StudyResults results;
    results.scalars = calibration->scalars;
    results.text_files["front_velocity.csv"] = calibration->front_velocity_csv;
    results.text_files["theta_d.csv"] = calibration->angle_csv;
    return results;
  };
  return granular::StudyMain(argc, argv, definition);
}
