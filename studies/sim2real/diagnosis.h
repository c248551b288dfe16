// diagnosis.h -- where, which and how far: the sim-to-real gap diagnosis of
// studies/sim2real/README.md.
//
//  (1) WHERE. Baseline runs at `baseline_seeds` seeds give ȳ and the seed-to-seed sd s per
//      measured row; z = (ȳ − y_meas)/σ_tot, σ_tot² = σ_meas² + s²/K (the simulated value is a
//      K-run mean). |z| > significance_z flags a row. The gap is significant when the
//      calibration χ² = Σ z² has P(χ²_n ≥ χ²) < alpha.
//  (2) WHICH. Each available, applicable effect gets a separable quadratic surrogate per row,
//      y(p) = ȳ0 + Σ_j [Q_j(p_j) − ȳ0], Q_j the quadratic through the baseline and two design
//      points of parameter j (the prior's ends, or its middle and far end when the baseline
//      sits at or outside an end), each the mean of `design_seeds` runs with the baseline's
//      seeds (common random numbers). Its variance (Lagrange weights squared times s²/runs)
//      adds to σ_tot². Parameters are fitted on the calibration split inside the hull of the
//      prior and the baseline; σ_p is the half-width of the Δχ² = 1 profile interval.
//      AIC = χ² + 2k, BIC = χ² + k ln n, the baseline's are its χ². pattern_cosine is the
//      cosine between the standardised residual vector and the fitted change. A fourth point
//      per parameter and the sequential-design runs enter through a discrepancy correction;
//      candidates confirmed by their own runs rank first, by the runs' χ² + 2k, then the rest
//      by AIC (README, "Method"). Verdict: no significant gap; one effect (the best-ranked,
//      confirmed); or not explained by any candidate.
//  (3) HOW FAR. Validation-split χ²/dof and RMS z before (baseline) and after (verification
//      runs at the fitted parameters, `baseline_seeds` seeds), their ratio and the shrink of
//      the excess χ² over its expectation n: 1 − max(χ²_after − n, 0)/(χ²_before − n).
#ifndef STUDIES_SIM2REAL_DIAGNOSIS_H_
#define STUDIES_SIM2REAL_DIAGNOSIS_H_

#include <string>

#include "absl/status/statusor.h"
#include "proto/sim2real.pb.h"
#include "studies/sim2real/measurements.h"
#include "studies/sim2real/simulator.h"

namespace granular::sim2real {

struct DiagnosisOptions {
  double significance_z = 3.0;
  double alpha = 1e-3;          // p-value threshold for "significant" and for "consistent"
  bool verify = true;           // validation "after" from runs, else from the surrogate
  std::string only_effect;      // evaluate just this one (tests); empty = the model's list
};

absl::StatusOr<proto::DiagnosisResult> Diagnose(const MeasurementSet& measurements,
                                                Simulator& simulator,
                                                const DiagnosisOptions& options = {});

}  // namespace granular::sim2real

#endif  // STUDIES_SIM2REAL_DIAGNOSIS_H_
