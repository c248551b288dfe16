#include "analysis/polar/polar.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"
#include "granular/common/constants.h"

namespace granular::analysis {
namespace {

// In-plane length below which a unit normal is treated as perpendicular to the plane.
constexpr double kMinInPlaneLength = 1e-9;

}  // namespace

absl::StatusOr<std::vector<PolarBin>> ComputePolarDiagram(const std::vector<PolarContact>& contacts,
                                                          const Eigen::Vector3d& axis_u,
                                                          const Eigen::Vector3d& axis_v,
                                                          int bin_count) {
  if (bin_count < 1) {
    return absl::InvalidArgumentError(absl::StrCat("bin_count must be >= 1, got ", bin_count));
  }
  if (axis_u.norm() == 0.0 || axis_v.norm() == 0.0) {
    return absl::InvalidArgumentError("polar diagram plane axes must be non-zero");
  }
  const Eigen::Vector3d u = axis_u.normalized(), v = axis_v.normalized();
  const double width = 2.0 * kPi / bin_count;
  std::vector<PolarBin> bins(bin_count);
  std::vector<double> force_sum(bin_count, 0.0), mobilisation_sum(bin_count, 0.0);
  std::vector<int> mobilisation_count(bin_count, 0);
  int entries = 0;
  for (const PolarContact& contact : contacts) {
    const double nu = contact.normal.dot(u), nv = contact.normal.dot(v);
    if (std::hypot(nu, nv) < kMinInPlaneLength * std::max(1.0, contact.normal.norm())) continue;
    const double force = std::hypot(contact.normal_force, contact.tangential_force);
    for (const double sign : {1.0, -1.0}) {
      double angle = std::atan2(sign * nv, sign * nu);
      if (angle < 0.0) angle += 2.0 * kPi;
      const int bin = std::min(bin_count - 1, static_cast<int>(angle / width));
      ++bins[bin].contact_count;
      force_sum[bin] += force;
      if (contact.normal_force > 0.0) {
        mobilisation_sum[bin] += contact.tangential_force / contact.normal_force;
        ++mobilisation_count[bin];
      }
      ++entries;
    }
  }
  if (entries == 0) {
    return absl::FailedPreconditionError("polar diagram: no contact has an in-plane normal");
  }
  for (int b = 0; b < bin_count; ++b) {
    PolarBin& bin = bins[b];
    bin.angle_begin = b * width;
    bin.angle_end = (b + 1) * width;
    bin.probability_density = bin.contact_count / (entries * width);
    if (bin.contact_count > 0) bin.mean_force_magnitude = force_sum[b] / bin.contact_count;
    if (mobilisation_count[b] > 0) {
      bin.mean_friction_mobilisation = mobilisation_sum[b] / mobilisation_count[b];
    }
  }
  return bins;
}

absl::StatusOr<std::vector<PolarBin>> ComputePolarDiagram(const Snapshot& snapshot,
                                                          const Region& region,
                                                          const Eigen::Vector3d& axis_u,
                                                          const Eigen::Vector3d& axis_v,
                                                          int bin_count,
                                                          const ContactFilter& filter) {
  absl::Status status = ValidateSnapshotArrays(snapshot);
  if (!status.ok()) return status;
  status = ValidateRegion(region, snapshot.dimension);
  if (!status.ok()) return status;
  absl::StatusOr<std::vector<int>> selected = ContactsInRegion(snapshot, region, filter);
  if (!selected.ok()) return selected.status();
  std::vector<PolarContact> contacts;
  contacts.reserve(selected->size());
  for (const int c : *selected) {
    contacts.push_back(PolarContact{snapshot.contacts.normals[c],
                                    snapshot.contacts.normal_forces[c].norm(),
                                    snapshot.contacts.tangential_forces[c].norm()});
  }
  return ComputePolarDiagram(contacts, axis_u, axis_v, bin_count);
}

}  // namespace granular::analysis
