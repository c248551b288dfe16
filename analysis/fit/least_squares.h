// least_squares.h -- weighted linear and non-linear (Levenberg-Marquardt) least squares with
// parameter covariances, for the fits of thesis §3.4 (μ(I)) and ch. 4 (E_f = A⟨Z⟩^α).
//
// Uncertainties: with per-point standard deviations σ_i given, residuals are weighted by 1/σ_i
// and the covariance is C = (JᵀWJ)⁻¹ (absolute σ). Without σ (empty vector) every point has
// weight 1 and C = s² (JᵀJ)⁻¹ with s² = χ²/(n − p), the usual estimate from the scatter.
// Standard errors are sqrt(diag C).
#ifndef ANALYSIS_FIT_LEAST_SQUARES_H_
#define ANALYSIS_FIT_LEAST_SQUARES_H_

#include <functional>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"

namespace granular::analysis {

struct FitResult {
  Eigen::VectorXd parameters;
  Eigen::MatrixXd covariance;
  Eigen::VectorXd standard_errors;
  double chi_squared = 0.0;      // Σ ((y_i − model_i)/σ_i)² (σ_i = 1 without weights)
  int degrees_of_freedom = 0;    // n − p
  bool weighted = false;         // σ were given
  int iterations = 0;            // Levenberg-Marquardt steps taken (0 for linear fits)
};

// Linear model y ≈ X p: `design` is n × p (row i = basis functions at x_i). `sigma` is empty
// or has n entries > 0. Fails if n <= p, sizes disagree, any σ <= 0 or X has deficient rank.
absl::StatusOr<FitResult> LinearLeastSquares(const Eigen::MatrixXd& design,
                                             const std::vector<double>& y,
                                             const std::vector<double>& sigma = {});

// y = intercept + slope x: parameters (intercept, slope).
absl::StatusOr<FitResult> FitStraightLine(const std::vector<double>& x, const std::vector<double>& y,
                                          const std::vector<double>& sigma = {});

// A scalar model y = m(x; p) that also fills ∂m/∂p (size p) into `gradient`.
using ModelWithGradient =
    std::function<double(double x, const Eigen::VectorXd& parameters, Eigen::VectorXd* gradient)>;

struct LevenbergMarquardtOptions {
  int max_iterations = 200;
  // Stop when the relative decrease of χ² in an accepted step falls below this.
  double relative_chi_squared_tolerance = 1e-14;
  // Stop when every parameter moves less than this fraction of its magnitude (plus 1e-300).
  double relative_step_tolerance = 1e-12;
  double initial_damping = 1e-3;  // λ, Marquardt's scaling of diag(JᵀWJ)
};

// Minimises χ²(p) from `initial_parameters` by Levenberg-Marquardt with Marquardt's diagonal
// scaling; covariance as described at the top of this file, evaluated at the optimum. Fails on
// bad sizes, n <= p, non-finite model values, or if no convergence in max_iterations.
absl::StatusOr<FitResult> LevenbergMarquardt(const ModelWithGradient& model,
                                             const std::vector<double>& x,
                                             const std::vector<double>& y,
                                             const std::vector<double>& sigma,
                                             const Eigen::VectorXd& initial_parameters,
                                             const LevenbergMarquardtOptions& options = {});

}  // namespace granular::analysis

#endif  // ANALYSIS_FIT_LEAST_SQUARES_H_
