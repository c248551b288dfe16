// model_fits.h -- the constitutive and scaling fits of the thesis, with standard errors.
//
//   μ(I) linear      μ = μ_s + b I                          (§3.4, Fig. 3.5(a); [11, 34])
//   μ(I) non-linear  μ = μ_1 + (μ_2 − μ_1)/(1 + I_0/I)      (§3.4, Fig. 3.5(a); [60])
//   power law        E_f = A ⟨Z⟩^α                          (ch. 4, Fig. 4.4(a), α ≈ 3)
//
// Thesis values for reference: μ_s = 0.4148 ± 0.0017, b = 0.8628 ± 0.0216; with I_0 = 0.279
// held fixed, μ_1 = 0.4089 ± 0.0023, μ_2 = 0.7643 ± 0.0107. Uncertainties as in
// least_squares.h (weighted by σ when given, else from the scatter).
#ifndef ANALYSIS_FIT_MODEL_FITS_H_
#define ANALYSIS_FIT_MODEL_FITS_H_

#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "analysis/fit/least_squares.h"

namespace granular::analysis {

struct ValueWithError {
  double value = 0.0;
  double standard_error = 0.0;
};

struct LinearMuIFit {
  ValueWithError mu_s;
  ValueWithError b;
  FitResult fit;  // parameters (μ_s, b)
};

// Fails if I and μ differ in size, fewer than 3 points, or any I < 0.
absl::StatusOr<LinearMuIFit> FitLinearMuI(const std::vector<double>& inertial_number,
                                          const std::vector<double>& friction_ratio,
                                          const std::vector<double>& sigma = {});

struct NonLinearMuIFit {
  ValueWithError mu_1;
  ValueWithError mu_2;
  ValueWithError i_0;  // standard_error 0 when I_0 was held fixed
  bool i_0_fixed = false;
  FitResult fit;  // parameters (μ_1, μ_2) or (μ_1, μ_2, I_0)
};

// With `fixed_i_0` (as in the thesis, I_0 = 0.279) the model is linear in (μ_1, μ_2):
// μ = μ_1 (1 − w) + μ_2 w, w = I/(I + I_0), and is solved exactly; otherwise (μ_1, μ_2, I_0)
// are fitted by Levenberg-Marquardt from the linear solution at I_0 = median(I). Requires
// every I > 0.
absl::StatusOr<NonLinearMuIFit> FitNonLinearMuI(const std::vector<double>& inertial_number,
                                                const std::vector<double>& friction_ratio,
                                                const std::vector<double>& sigma = {},
                                                std::optional<double> fixed_i_0 = std::nullopt);

struct PowerLawFit {
  ValueWithError prefactor;  // A, in the units of y per unit x^α
  ValueWithError exponent;   // α
  int points_used = 0;
  FitResult fit;  // parameters (A, α), fitted in linear space
};

// y = A x^α by Levenberg-Marquardt on y itself (so σ are those of y), started from the
// log-log straight-line fit. Requires x > 0 and y > 0.
absl::StatusOr<PowerLawFit> FitPowerLaw(const std::vector<double>& x, const std::vector<double>& y,
                                        const std::vector<double>& sigma = {});

// Chapter 4: E_f = A ⟨Z⟩^α over the points whose confining pressure [Pa] is non-zero
// (|p| > 0); zero-pressure points are excluded as in the thesis (⟨Z⟩ < 2 there and the
// membrane dominates the measured stiffness).
absl::StatusOr<PowerLawFit> FitFlexuralModulusPowerLaw(
    const std::vector<double>& mean_contact_number, const std::vector<double>& flexural_modulus,
    const std::vector<double>& confining_pressure, const std::vector<double>& sigma = {});

}  // namespace granular::analysis

#endif  // ANALYSIS_FIT_MODEL_FITS_H_
