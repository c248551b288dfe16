// slab_profile_observables.h -- what the quasi-2D slab and wedge collapses measure on their final
// pile (studies/sim2real/README.md): the surface profile h(s) a side photograph gives, the flank
// angle fitted to it, pile height, run-out and centre of mass. SI units, angles in degrees.
//
// RULE. s is the horizontal distance from the column's back wall (one-sided slab,
// s = x − origin_x) or from its axis (two-sided wedge, s = |x − origin_x|, both flanks folded).
// The surface is the top z + r − floor_z of the highest free particle in bins of width d̄ along s
// (every y folded in: a side view). With H the highest bin,
//   profile_height_m(s0)        mean surface over the bins whose centres lie within ±d̄ of s0;
//   angle_of_repose_deg         per y strip one grain wide (cells of d̄ × d̄ in (s, y), each the
//                               top of its highest free particle): atan(−slope) of the straight
//                               line through the strip's bins beyond its crest whose surface lies
//                               between 20 % and 80 % of the strip's crest height (drops the
//                               crest and the toe, as ColumnCollapseObservables); the mean over
//                               the strips. Each strip is a meridian profile, what a photograph
//                               of a free pile shows; averaging the strips halves the seed
//                               scatter of these small piles (README, "Angle rule");
//   angle_of_repose_silhouette_deg  the same fit to the side-view envelope (max over all y): the
//                               rule before; biased low here (the max over ~5 strips of the sparse
//                               toe flattens the lower flank);
//   pile_height_m               H;
//   runout_m                    the 98th percentile of s + r over free particles (a robust front:
//                               the farthest single grain is a lone rebounder);
//   center_of_mass_height_m     mean z − floor_z;  center_of_mass_distance_m  mean s.
#ifndef STUDIES_SIM2REAL_SLAB_PROFILE_OBSERVABLES_H_
#define STUDIES_SIM2REAL_SLAB_PROFILE_OBSERVABLES_H_

#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "granular/io/snapshot.h"

namespace granular::sim2real {

struct SlabProfileOptions {
  double floor_z = 0.0;        // [m]
  double origin_x = 0.0;       // back wall (one-sided) or axis (two-sided) [m]
  bool two_sided = false;
  double mean_diameter = 0.0;  // d̄ [m], > 0
};

// Scalar observables (keys as in the RULE above).
absl::StatusOr<std::map<std::string, double>> SlabScalarObservables(
    const Snapshot& final, const SlabProfileOptions& options);

// profile_height_m at each s in `coordinates` [m].
absl::StatusOr<std::vector<double>> SlabProfileHeights(const Snapshot& final,
                                                       const SlabProfileOptions& options,
                                                       const std::vector<double>& coordinates);

}  // namespace granular::sim2real

#endif  // STUDIES_SIM2REAL_SLAB_PROFILE_OBSERVABLES_H_
