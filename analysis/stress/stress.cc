#include "analysis/stress/stress.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace granular::analysis {

absl::StatusOr<Eigen::Matrix3d> HomogenisedStress(const std::vector<Eigen::Vector3d>& forces,
                                                  const std::vector<Eigen::Vector3d>& branches,
                                                  double volume) {
  if (forces.size() != branches.size()) {
    return absl::InvalidArgumentError(absl::StrCat("HomogenisedStress: ", forces.size(),
                                                   " forces but ", branches.size(),
                                                   " branch vectors"));
  }
  if (forces.empty()) {
    return absl::FailedPreconditionError("HomogenisedStress: no contacts in the region");
  }
  if (!(volume > 0.0)) {
    return absl::InvalidArgumentError(
        absl::StrCat("HomogenisedStress: volume must be > 0, got ", volume));
  }
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (size_t c = 0; c < forces.size(); ++c) sum += ContactStressMoment(forces[c], branches[c]);
  return Eigen::Matrix3d(sum / volume);
}

absl::StatusOr<Eigen::Matrix3d> HomogenisedStress(const Snapshot& snapshot, const Region& region,
                                                  const ContactFilter& filter) {
  absl::Status status = ValidateSnapshotArrays(snapshot);
  if (!status.ok()) return status;
  status = ValidateRegion(region, snapshot.dimension);
  if (!status.ok()) return status;
  absl::StatusOr<std::vector<int>> selected = ContactsInRegion(snapshot, region, filter);
  if (!selected.ok()) return selected.status();
  std::vector<Eigen::Vector3d> forces, branches;
  forces.reserve(selected->size());
  branches.reserve(selected->size());
  for (const int c : *selected) {
    forces.push_back(ContactForce(snapshot.contacts, c));
    branches.push_back(snapshot.contacts.branch_vectors[c]);
  }
  return HomogenisedStress(forces, branches, region.Measure(snapshot.dimension));
}

absl::StatusOr<StressInvariants> ComputeStressInvariants(const Eigen::Matrix3d& sigma,
                                                         int dimension) {
  if (dimension != 2 && dimension != 3) {
    return absl::InvalidArgumentError(absl::StrCat("dimension must be 2 or 3, got ", dimension));
  }
  StressInvariants result;
  const Eigen::Matrix3d symmetric = 0.5 * (sigma + sigma.transpose());
  if (dimension == 3) {
    result.pressure = -symmetric.trace() / 3.0;
    result.deviator = symmetric + result.pressure * Eigen::Matrix3d::Identity();
  } else {
    result.pressure = -(symmetric(0, 0) + symmetric(1, 1)) / 2.0;
    result.deviator.topLeftCorner<2, 2>() =
        symmetric.topLeftCorner<2, 2>() + result.pressure * Eigen::Matrix2d::Identity();
  }
  result.shear_stress = std::sqrt(0.5 * result.deviator.squaredNorm());
  if (result.pressure > 0.0) result.friction_ratio = result.shear_stress / result.pressure;
  return result;
}

}  // namespace granular::analysis
