#include "analysis/fabric/fabric.h"

#include <algorithm>
#include <cmath>

#include "Eigen/Eigenvalues"
#include "absl/strings/str_cat.h"
#include "granular/common/constants.h"

namespace granular::analysis {

void FabricAccumulator::Add(const Eigen::Vector3d& normal, double force_magnitude) {
  const double length = normal.norm();
  if (length == 0.0) return;
  const Eigen::Vector3d n = normal / length;
  const Eigen::Matrix3d nn = n * n.transpose();
  sum_nn += nn;
  sum_f_nn += force_magnitude * nn;
  sum_f += force_magnitude;
  ++contact_count;
}

void FabricAccumulator::Merge(const FabricAccumulator& other) {
  sum_nn += other.sum_nn;
  sum_f_nn += other.sum_f_nn;
  sum_f += other.sum_f;
  contact_count += other.contact_count;
}

absl::StatusOr<FabricTensors> FabricAccumulator::Finish() const {
  if (contact_count == 0) {
    return absl::FailedPreconditionError("fabric: no contacts to average over");
  }
  if (!(sum_f > 0.0)) {
    return absl::FailedPreconditionError(
        absl::StrCat("fabric: all ", contact_count, " contact forces are zero; χ^f is undefined"));
  }
  FabricTensors result;
  result.contact_count = contact_count;
  result.chi_c = sum_nn / contact_count;
  // ⟨|f| n n⟩/⟨|f|⟩: the contact counts cancel.
  result.chi_f = sum_f_nn / sum_f;
  result.mean_force_magnitude = sum_f / contact_count;
  return result;
}

absl::StatusOr<FabricTensors> ComputeFabric(const std::vector<Eigen::Vector3d>& normals,
                                            const std::vector<double>& force_magnitudes) {
  if (normals.size() != force_magnitudes.size()) {
    return absl::InvalidArgumentError(absl::StrCat("ComputeFabric: ", normals.size(),
                                                   " normals but ", force_magnitudes.size(),
                                                   " force magnitudes"));
  }
  FabricAccumulator accumulator;
  for (size_t c = 0; c < normals.size(); ++c) accumulator.Add(normals[c], force_magnitudes[c]);
  return accumulator.Finish();
}

absl::StatusOr<FabricTensors> ComputeFabric(const Snapshot& snapshot, const Region& region,
                                            const ContactFilter& filter) {
  absl::Status status = ValidateSnapshotArrays(snapshot);
  if (!status.ok()) return status;
  status = ValidateRegion(region, snapshot.dimension);
  if (!status.ok()) return status;
  absl::StatusOr<std::vector<int>> selected = ContactsInRegion(snapshot, region, filter);
  if (!selected.ok()) return selected.status();
  FabricAccumulator accumulator;
  for (const int c : *selected) {
    // |f| = sqrt(f_n² + f_t²) (eq. 3.1); the two parts are orthogonal, so this is |f_n + f_t|.
    const double force_magnitude = std::hypot(snapshot.contacts.normal_forces[c].norm(),
                                              snapshot.contacts.tangential_forces[c].norm());
    accumulator.Add(snapshot.contacts.normals[c], force_magnitude);
  }
  return accumulator.Finish();
}

PrincipalAxes ComputePrincipalAxes(const Eigen::Matrix3d& tensor, double degeneracy_tolerance) {
  const Eigen::Matrix3d symmetric = 0.5 * (tensor + tensor.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(symmetric);
  PrincipalAxes axes;
  axes.eigenvalues = solver.eigenvalues();
  axes.eigenvectors = solver.eigenvectors();
  const double trace = std::abs(symmetric.trace());
  if (axes.eigenvalues[2] - axes.eigenvalues[1] > degeneracy_tolerance * trace) {
    axes.major_direction = axes.eigenvectors.col(2).normalized();
  }
  return axes;
}

std::optional<double> MajorAngleInPlane(const Eigen::Matrix3d& tensor,
                                        const Eigen::Vector3d& axis_u,
                                        const Eigen::Vector3d& axis_v,
                                        double degeneracy_tolerance) {
  const Eigen::Vector3d u = axis_u.normalized();
  const Eigen::Vector3d v = axis_v.normalized();
  const Eigen::Matrix3d symmetric = 0.5 * (tensor + tensor.transpose());
  const double t_uu = u.dot(symmetric * u);
  const double t_vv = v.dot(symmetric * v);
  const double t_uv = u.dot(symmetric * v);
  // λ_major − λ_minor of the 2x2 restriction.
  const double gap = 2.0 * std::hypot(0.5 * (t_uu - t_vv), t_uv);
  if (!(gap > degeneracy_tolerance * std::abs(symmetric.trace()))) return std::nullopt;
  double angle = 0.5 * std::atan2(2.0 * t_uv, t_uu - t_vv);  // in (−π/2, π/2]
  if (angle < 0.0) angle += kPi;
  return angle;
}

double FoldedMisalignment(double theta_c, double theta_f) {
  double difference = std::fmod(std::abs(theta_c - theta_f), kPi);
  if (difference > 0.5 * kPi) difference = kPi - difference;
  return difference;
}

double AxisMisalignment(const Eigen::Vector3d& axis_a, const Eigen::Vector3d& axis_b) {
  const double cosine = std::abs(axis_a.dot(axis_b)) / (axis_a.norm() * axis_b.norm());
  return std::acos(std::min(1.0, cosine));
}

std::optional<double> MajorAxisMisalignment(const FabricTensors& fabric,
                                            double degeneracy_tolerance) {
  const PrincipalAxes contact_axes = ComputePrincipalAxes(fabric.chi_c, degeneracy_tolerance);
  const PrincipalAxes force_axes = ComputePrincipalAxes(fabric.chi_f, degeneracy_tolerance);
  if (!contact_axes.major_direction.has_value() || !force_axes.major_direction.has_value()) {
    return std::nullopt;
  }
  return AxisMisalignment(*contact_axes.major_direction, *force_axes.major_direction);
}

absl::StatusOr<double> EigenvalueAnisotropy(const Eigen::Matrix3d& tensor) {
  const PrincipalAxes axes = ComputePrincipalAxes(tensor);
  const double sum = axes.eigenvalues[2] + axes.eigenvalues[0];
  if (!(sum > 0.0)) {
    return absl::FailedPreconditionError(
        absl::StrCat("EigenvalueAnisotropy: λ3 + λ1 must be > 0, got ", sum));
  }
  return (axes.eigenvalues[2] - axes.eigenvalues[0]) / sum;
}

absl::StatusOr<double> DeviatoricAnisotropy(const Eigen::Matrix3d& tensor, int dimension) {
  if (dimension != 2 && dimension != 3) {
    return absl::InvalidArgumentError(absl::StrCat("dimension must be 2 or 3, got ", dimension));
  }
  const Eigen::Matrix3d symmetric = 0.5 * (tensor + tensor.transpose());
  const double trace = symmetric.trace();
  if (!(trace > 0.0)) {
    return absl::FailedPreconditionError(
        absl::StrCat("DeviatoricAnisotropy: trace must be > 0, got ", trace));
  }
  Eigen::Matrix3d deviator = symmetric / trace;
  if (dimension == 2) {
    deviator.topLeftCorner<2, 2>() -= 0.5 * Eigen::Matrix2d::Identity();
    return 4.0 * std::sqrt(0.5 * deviator.squaredNorm());
  }
  deviator -= Eigen::Matrix3d::Identity() / 3.0;
  const Eigen::Matrix3d a = 7.5 * deviator;
  return std::sqrt(1.5 * a.squaredNorm());
}

}  // namespace granular::analysis
