#include "analysis/stress/codirectionality.h"

#include "Eigen/Eigenvalues"
#include "analysis/fabric/fabric.h"

namespace granular::analysis {

std::optional<Eigen::Vector3d> MajorAxisOfDeviator(const Eigen::Matrix3d& deviator,
                                                   double tolerance) {
  Eigen::Matrix3d symmetric = 0.5 * (deviator + deviator.transpose());
  symmetric -= symmetric.trace() / 3.0 * Eigen::Matrix3d::Identity();
  const double size = symmetric.norm();
  if (!(size > 0.0)) return std::nullopt;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(symmetric);
  const Eigen::Vector3d eigenvalues = solver.eigenvalues();  // ascending
  if (!(eigenvalues[2] - eigenvalues[1] > tolerance * size)) return std::nullopt;
  return Eigen::Vector3d(solver.eigenvectors().col(2).normalized());
}

std::optional<double> CodirectionalityMisalignment(const Eigen::Matrix3d& stress_deviator,
                                                   const Eigen::Matrix3d& strain_rate_deviator,
                                                   double tolerance) {
  const std::optional<Eigen::Vector3d> stress_axis = MajorAxisOfDeviator(stress_deviator, tolerance);
  const std::optional<Eigen::Vector3d> rate_axis =
      MajorAxisOfDeviator(strain_rate_deviator, tolerance);
  if (!stress_axis.has_value() || !rate_axis.has_value()) return std::nullopt;
  return AxisMisalignment(*stress_axis, *rate_axis);
}

}  // namespace granular::analysis
