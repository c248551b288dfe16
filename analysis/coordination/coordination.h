// coordination.h -- contacts per particle and the mean contact (coordination) number ⟨Z⟩
// (thesis §3.3 coarse-grained Z, Fig. C.7(a); ch. 4 "mean contact number per particle").
//
// A particle-particle contact counts once for each partner; a wall contact counts for its
// particle. ⟨Z⟩ = Σ_p Z_p / N over the selected particles (so for a closed set of N particles
// with C internal contacts, ⟨Z⟩ = 2C/N).
#ifndef ANALYSIS_COORDINATION_COORDINATION_H_
#define ANALYSIS_COORDINATION_COORDINATION_H_

#include <optional>
#include <vector>

#include "absl/status/statusor.h"
#include "analysis/region/region.h"
#include "granular/io/snapshot.h"

namespace granular::analysis {

// Z_p for every particle index of the snapshot, over contacts passing `filter` (wall and
// fixed-particle contacts included by default). Fails if a contact names an unknown id.
absl::StatusOr<std::vector<int>> ContactCountPerParticle(const Snapshot& snapshot,
                                                         const ContactFilter& filter = {});

struct CoordinationOptions {
  ContactFilter filter;
  // Only particles with centroid in this region (all particles when absent).
  std::optional<Region> region;
  bool include_fixed_particles = false;
};

// ⟨Z⟩ over the selected particles. Fails (FailedPrecondition) if none is selected.
absl::StatusOr<double> MeanCoordinationNumber(const Snapshot& snapshot,
                                              const CoordinationOptions& options = {});

}  // namespace granular::analysis

#endif  // ANALYSIS_COORDINATION_COORDINATION_H_
