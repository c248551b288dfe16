#include "analysis/fit/model_fits.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace granular::analysis {
namespace {

ValueWithError Parameter(const FitResult& fit, int index) {
  return ValueWithError{fit.parameters[index], fit.standard_errors[index]};
}

absl::Status CheckSameSize(const char* what, size_t a, size_t b) {
  if (a == b) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat(what, ": ", a, " abscissae but ", b, " values"));
}

}  // namespace

absl::StatusOr<LinearMuIFit> FitLinearMuI(const std::vector<double>& inertial_number,
                                          const std::vector<double>& friction_ratio,
                                          const std::vector<double>& sigma) {
  absl::Status status = CheckSameSize("FitLinearMuI", inertial_number.size(), friction_ratio.size());
  if (!status.ok()) return status;
  for (size_t i = 0; i < inertial_number.size(); ++i) {
    if (!(inertial_number[i] >= 0.0)) {
      return absl::InvalidArgumentError(absl::StrCat("FitLinearMuI: I[", i, "] must be >= 0, got ",
                                                     inertial_number[i]));
    }
  }
  absl::StatusOr<FitResult> fit = FitStraightLine(inertial_number, friction_ratio, sigma);
  if (!fit.ok()) return fit.status();
  LinearMuIFit result;
  result.fit = *std::move(fit);
  result.mu_s = Parameter(result.fit, 0);
  result.b = Parameter(result.fit, 1);
  return result;
}

absl::StatusOr<NonLinearMuIFit> FitNonLinearMuI(const std::vector<double>& inertial_number,
                                                const std::vector<double>& friction_ratio,
                                                const std::vector<double>& sigma,
                                                std::optional<double> fixed_i_0) {
  absl::Status status =
      CheckSameSize("FitNonLinearMuI", inertial_number.size(), friction_ratio.size());
  if (!status.ok()) return status;
  for (size_t i = 0; i < inertial_number.size(); ++i) {
    if (!(inertial_number[i] > 0.0)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "FitNonLinearMuI: I[", i, "] must be > 0, got ", inertial_number[i]));
    }
  }
  if (fixed_i_0.has_value() && !(*fixed_i_0 > 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("FitNonLinearMuI: fixed I_0 must be > 0, got ", *fixed_i_0));
  }
  // Linear solve at a given I_0: basis (1 − w, w), w = I/(I + I_0).
  auto linear_solve = [&](double i_0) {
    Eigen::MatrixXd design(inertial_number.size(), 2);
    for (size_t i = 0; i < inertial_number.size(); ++i) {
      const double w = inertial_number[i] / (inertial_number[i] + i_0);
      design(i, 0) = 1.0 - w;
      design(i, 1) = w;
    }
    return LinearLeastSquares(design, friction_ratio, sigma);
  };
  NonLinearMuIFit result;
  if (fixed_i_0.has_value()) {
    absl::StatusOr<FitResult> fit = linear_solve(*fixed_i_0);
    if (!fit.ok()) return fit.status();
    result.fit = *std::move(fit);
    result.mu_1 = Parameter(result.fit, 0);
    result.mu_2 = Parameter(result.fit, 1);
    result.i_0 = ValueWithError{*fixed_i_0, 0.0};
    result.i_0_fixed = true;
    return result;
  }
  std::vector<double> sorted = inertial_number;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double initial_i_0 = sorted[sorted.size() / 2];
  absl::StatusOr<FitResult> start = linear_solve(initial_i_0);
  if (!start.ok()) return start.status();
  Eigen::VectorXd initial(3);
  initial << start->parameters[0], start->parameters[1], initial_i_0;
  // μ = μ1 + (μ2 − μ1) w with w = I/(I + I0); ∂w/∂I0 = −I/(I + I0)².
  const ModelWithGradient model = [](double i, const Eigen::VectorXd& p, Eigen::VectorXd* grad) {
    const double w = i / (i + p[2]);
    (*grad)[0] = 1.0 - w;
    (*grad)[1] = w;
    (*grad)[2] = -(p[1] - p[0]) * i / ((i + p[2]) * (i + p[2]));
    return p[0] + (p[1] - p[0]) * w;
  };
  absl::StatusOr<FitResult> fit =
      LevenbergMarquardt(model, inertial_number, friction_ratio, sigma, initial);
  if (!fit.ok()) return fit.status();
  result.fit = *std::move(fit);
  result.mu_1 = Parameter(result.fit, 0);
  result.mu_2 = Parameter(result.fit, 1);
  result.i_0 = Parameter(result.fit, 2);
  return result;
}

absl::StatusOr<PowerLawFit> FitPowerLaw(const std::vector<double>& x, const std::vector<double>& y,
                                        const std::vector<double>& sigma) {
  absl::Status status = CheckSameSize("FitPowerLaw", x.size(), y.size());
  if (!status.ok()) return status;
  std::vector<double> log_x(x.size()), log_y(y.size());
  for (size_t i = 0; i < x.size(); ++i) {
    if (!(x[i] > 0.0) || !(y[i] > 0.0)) {
      return absl::InvalidArgumentError(absl::StrCat(
          "FitPowerLaw: x and y must be > 0, got x[", i, "] = ", x[i], ", y[", i, "] = ", y[i]));
    }
    log_x[i] = std::log(x[i]);
    log_y[i] = std::log(y[i]);
  }
  absl::StatusOr<FitResult> start = FitStraightLine(log_x, log_y);
  if (!start.ok()) return start.status();
  Eigen::VectorXd initial(2);
  initial << std::exp(start->parameters[0]), start->parameters[1];
  const ModelWithGradient model = [](double xi, const Eigen::VectorXd& p, Eigen::VectorXd* grad) {
    const double power = std::pow(xi, p[1]);
    (*grad)[0] = power;
    (*grad)[1] = p[0] * power * std::log(xi);
    return p[0] * power;
  };
  absl::StatusOr<FitResult> fit = LevenbergMarquardt(model, x, y, sigma, initial);
  if (!fit.ok()) return fit.status();
  PowerLawFit result;
  result.fit = *std::move(fit);
  result.prefactor = Parameter(result.fit, 0);
  result.exponent = Parameter(result.fit, 1);
  result.points_used = static_cast<int>(x.size());
  return result;
}

absl::StatusOr<PowerLawFit> FitFlexuralModulusPowerLaw(
    const std::vector<double>& mean_contact_number, const std::vector<double>& flexural_modulus,
    const std::vector<double>& confining_pressure, const std::vector<double>& sigma) {
  const size_t n = mean_contact_number.size();
  if (flexural_modulus.size() != n || confining_pressure.size() != n ||
      (!sigma.empty() && sigma.size() != n)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "FitFlexuralModulusPowerLaw: arrays differ in size (Z ", n, ", E_f ",
        flexural_modulus.size(), ", pressure ", confining_pressure.size(), ", sigma ",
        sigma.size(), ")"));
  }
  std::vector<double> z, e, s;
  for (size_t i = 0; i < n; ++i) {
    if (confining_pressure[i] == 0.0) continue;
    z.push_back(mean_contact_number[i]);
    e.push_back(flexural_modulus[i]);
    if (!sigma.empty()) s.push_back(sigma[i]);
  }
  return FitPowerLaw(z, e, s);
}

}  // namespace granular::analysis
