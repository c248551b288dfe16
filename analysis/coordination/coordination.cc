#include "analysis/coordination/coordination.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace granular::analysis {

absl::StatusOr<std::vector<int>> ContactCountPerParticle(const Snapshot& snapshot,
                                                         const ContactFilter& filter) {
  const absl::Status status = ValidateSnapshotArrays(snapshot);
  if (!status.ok()) return status;
  Region everywhere;
  everywhere.size_F = Eigen::Vector3d::Constant(HUGE_VAL);
  absl::StatusOr<std::vector<int>> selected = ContactsInRegion(snapshot, everywhere, filter);
  if (!selected.ok()) return selected.status();
  const std::unordered_map<int64_t, int> index_by_id = ParticleIndexById(snapshot.particles);
  std::vector<int> counts(snapshot.particles.size(), 0);
  for (const int c : *selected) {
    for (const int64_t id : {snapshot.contacts.first_ids[c], snapshot.contacts.second_ids[c]}) {
      if (id < 0) continue;  // wall
      const auto it = index_by_id.find(id);
      if (it == index_by_id.end()) {
        return absl::NotFoundError(
            absl::StrCat("contact ", c, " refers to particle id ", id, " not in the snapshot"));
      }
      ++counts[it->second];
    }
  }
  return counts;
}

absl::StatusOr<double> MeanCoordinationNumber(const Snapshot& snapshot,
                                              const CoordinationOptions& options) {
  absl::StatusOr<std::vector<int>> counts = ContactCountPerParticle(snapshot, options.filter);
  if (!counts.ok()) return counts.status();
  std::vector<int> particles;
  if (options.region.has_value()) {
    particles = ParticlesInRegion(snapshot, *options.region, options.include_fixed_particles);
  } else {
    for (size_t i = 0; i < snapshot.particles.size(); ++i) {
      const bool fixed =
          !snapshot.particles.is_fixed.empty() && snapshot.particles.is_fixed[i] != 0;
      if (!fixed || options.include_fixed_particles) particles.push_back(static_cast<int>(i));
    }
  }
  if (particles.empty()) {
    return absl::FailedPreconditionError("MeanCoordinationNumber: no particles selected");
  }
  double total = 0.0;
  for (const int i : particles) total += (*counts)[i];
  return total / particles.size();
}

}  // namespace granular::analysis
