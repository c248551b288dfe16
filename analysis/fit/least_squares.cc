#include "analysis/fit/least_squares.h"

#include <cmath>

#include "Eigen/Cholesky"
#include "Eigen/QR"
#include "absl/strings/str_cat.h"

namespace granular::analysis {
namespace {

absl::Status ValidateData(size_t x_count, size_t y_count, const std::vector<double>& sigma,
                          int parameter_count) {
  if (x_count != y_count) {
    return absl::InvalidArgumentError(
        absl::StrCat("fit: ", x_count, " abscissae/rows but ", y_count, " values"));
  }
  if (!sigma.empty() && sigma.size() != y_count) {
    return absl::InvalidArgumentError(
        absl::StrCat("fit: ", sigma.size(), " standard deviations for ", y_count, " values"));
  }
  for (size_t i = 0; i < sigma.size(); ++i) {
    if (!(sigma[i] > 0.0) || !std::isfinite(sigma[i])) {
      return absl::InvalidArgumentError(
          absl::StrCat("fit: sigma[", i, "] must be finite and > 0, got ", sigma[i]));
    }
  }
  if (static_cast<int>(y_count) <= parameter_count) {
    return absl::InvalidArgumentError(absl::StrCat("fit: need more than ", parameter_count,
                                                   " points for ", parameter_count,
                                                   " parameters, got ", y_count));
  }
  return absl::OkStatus();
}

// Covariance from the weighted normal matrix; scaled by s² = χ²/dof when unweighted.
absl::Status FillCovariance(const Eigen::MatrixXd& normal_matrix, bool weighted,
                            FitResult& result) {
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(normal_matrix);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive() ||
      ldlt.vectorD().minCoeff() <= 0.0) {
    return absl::FailedPreconditionError("fit: normal matrix is singular (parameters not "
                                         "identifiable from these data)");
  }
  result.covariance = ldlt.solve(Eigen::MatrixXd::Identity(normal_matrix.rows(),
                                                           normal_matrix.cols()));
  if (!weighted) result.covariance *= result.chi_squared / result.degrees_of_freedom;
  result.standard_errors = result.covariance.diagonal().cwiseMax(0.0).cwiseSqrt();
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<FitResult> LinearLeastSquares(const Eigen::MatrixXd& design,
                                             const std::vector<double>& y,
                                             const std::vector<double>& sigma) {
  const int parameter_count = static_cast<int>(design.cols());
  absl::Status status = ValidateData(design.rows(), y.size(), sigma, parameter_count);
  if (!status.ok()) return status;
  const int n = static_cast<int>(y.size());
  Eigen::MatrixXd weighted_design = design;
  Eigen::VectorXd weighted_y(n);
  for (int i = 0; i < n; ++i) {
    const double w = sigma.empty() ? 1.0 : 1.0 / sigma[i];
    weighted_design.row(i) *= w;
    weighted_y[i] = w * y[i];
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(weighted_design);
  if (qr.rank() < parameter_count) {
    return absl::FailedPreconditionError(absl::StrCat(
        "fit: design matrix has rank ", qr.rank(), " < ", parameter_count, " parameters"));
  }
  FitResult result;
  result.parameters = qr.solve(weighted_y);
  result.chi_squared = (weighted_design * result.parameters - weighted_y).squaredNorm();
  result.degrees_of_freedom = n - parameter_count;
  result.weighted = !sigma.empty();
  status = FillCovariance(weighted_design.transpose() * weighted_design, result.weighted, result);
  if (!status.ok()) return status;
  return result;
}

absl::StatusOr<FitResult> FitStraightLine(const std::vector<double>& x, const std::vector<double>& y,
                                          const std::vector<double>& sigma) {
  if (x.size() != y.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("FitStraightLine: ", x.size(), " x values but ", y.size(), " y values"));
  }
  Eigen::MatrixXd design(x.size(), 2);
  for (size_t i = 0; i < x.size(); ++i) {
    design(i, 0) = 1.0;
    design(i, 1) = x[i];
  }
  return LinearLeastSquares(design, y, sigma);
}

absl::StatusOr<FitResult> LevenbergMarquardt(const ModelWithGradient& model,
                                             const std::vector<double>& x,
                                             const std::vector<double>& y,
                                             const std::vector<double>& sigma,
                                             const Eigen::VectorXd& initial_parameters,
                                             const LevenbergMarquardtOptions& options) {
  const int p = static_cast<int>(initial_parameters.size());
  absl::Status status = ValidateData(x.size(), y.size(), sigma, p);
  if (!status.ok()) return status;
  const int n = static_cast<int>(y.size());

  // Weighted residuals r_i = (y_i − m_i)/σ_i and Jacobian J_ij = ∂m_i/∂p_j / σ_i.
  auto evaluate = [&](const Eigen::VectorXd& params, Eigen::VectorXd& residual,
                      Eigen::MatrixXd& jacobian) -> absl::Status {
    Eigen::VectorXd gradient(p);
    for (int i = 0; i < n; ++i) {
      gradient.setZero();
      const double value = model(x[i], params, &gradient);
      const double w = sigma.empty() ? 1.0 : 1.0 / sigma[i];
      if (!std::isfinite(value) || !gradient.allFinite()) {
        return absl::InvalidArgumentError(
            absl::StrCat("LevenbergMarquardt: model is not finite at x = ", x[i]));
      }
      residual[i] = w * (y[i] - value);
      jacobian.row(i) = w * gradient.transpose();
    }
    return absl::OkStatus();
  };

  FitResult result;
  result.weighted = !sigma.empty();
  result.degrees_of_freedom = n - p;
  Eigen::VectorXd params = initial_parameters;
  Eigen::VectorXd residual(n), trial_residual(n);
  Eigen::MatrixXd jacobian(n, p), trial_jacobian(n, p);
  status = evaluate(params, residual, jacobian);
  if (!status.ok()) return status;
  double chi_squared = residual.squaredNorm();
  double damping = options.initial_damping;
  bool converged = false;
  int iteration = 0;
  for (; iteration < options.max_iterations && !converged; ++iteration) {
    const Eigen::MatrixXd normal_matrix = jacobian.transpose() * jacobian;
    const Eigen::VectorXd gradient = jacobian.transpose() * residual;
    // Retry with growing damping until a step lowers χ².
    bool accepted = false;
    while (!accepted) {
      Eigen::MatrixXd damped = normal_matrix;
      damped.diagonal() += damping * normal_matrix.diagonal().cwiseMax(1e-300);
      const Eigen::VectorXd step = damped.ldlt().solve(gradient);
      const Eigen::VectorXd trial = params + step;
      const absl::Status trial_status = evaluate(trial, trial_residual, trial_jacobian);
      const double trial_chi_squared =
          trial_status.ok() ? trial_residual.squaredNorm() : HUGE_VAL;
      if (trial_chi_squared <= chi_squared) {
        const double decrease = chi_squared - trial_chi_squared;
        const bool small_step =
            (step.array().abs() <=
             options.relative_step_tolerance * (trial.array().abs() + 1e-300))
                .all();
        converged = small_step || decrease <= options.relative_chi_squared_tolerance *
                                                  chi_squared;
        params = trial;
        residual = trial_residual;
        jacobian = trial_jacobian;
        chi_squared = trial_chi_squared;
        damping = std::max(damping / 10.0, 1e-12);
        accepted = true;
      } else {
        damping *= 10.0;
        if (damping > 1e16) {
          // No downhill step exists at machine precision: we are at the minimum.
          converged = true;
          accepted = true;
        }
      }
    }
  }
  if (!converged) {
    return absl::DeadlineExceededError(absl::StrCat(
        "LevenbergMarquardt: no convergence in ", options.max_iterations, " iterations"));
  }
  result.parameters = params;
  result.chi_squared = chi_squared;
  result.iterations = iteration;
  status = FillCovariance(jacobian.transpose() * jacobian, result.weighted, result);
  if (!status.ok()) return status;
  return result;
}

}  // namespace granular::analysis
