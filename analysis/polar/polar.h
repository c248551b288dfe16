// polar.h -- polar diagrams of contacts (thesis ch. 2, Figs. 2.10-2.11): per angular bin of the
// contact orientation, the contact-normal histogram, the mean contact-force magnitude |f^c| and
// the mean friction mobilisation η = |f_t|/|f_n|.
//
// The orientation of a contact is the direction of its normal projected into the plane spanned
// by `axis_u`, `axis_v` (for 2D runs, x and y), measured from u towards v in [0, 2π). A contact
// normal is an axis (n and −n describe the same contact), so each contact is entered twice, at
// φ and φ + π; the diagram is centrally symmetric, as in Figs. 2.10-2.11, and the histogram
// integrates to 1 over the full circle. Contacts whose normal is (nearly) perpendicular to the
// plane (in-plane length < 1e-9) are skipped.
#ifndef ANALYSIS_POLAR_POLAR_H_
#define ANALYSIS_POLAR_POLAR_H_

#include <optional>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "analysis/region/region.h"
#include "granular/io/snapshot.h"

namespace granular::analysis {

struct PolarBin {
  double angle_begin = 0.0;  // [rad]
  double angle_end = 0.0;    // [rad]
  int contact_count = 0;     // entries in this bin (each contact enters two opposite bins)
  double probability_density = 0.0;  // contact_count / (total entries · bin width) [1/rad]
  std::optional<double> mean_force_magnitude;       // ⟨|f|⟩ [N]; absent for an empty bin
  std::optional<double> mean_friction_mobilisation;  // ⟨|f_t|/|f_n|⟩; absent if no |f_n| > 0
};

struct PolarContact {
  Eigen::Vector3d normal;
  double normal_force = 0.0;      // |f_n| [N]
  double tangential_force = 0.0;  // |f_t| [N]
};

// `bin_count` >= 1 bins of equal width over [0, 2π). Fails if no contact has an in-plane normal.
absl::StatusOr<std::vector<PolarBin>> ComputePolarDiagram(const std::vector<PolarContact>& contacts,
                                                          const Eigen::Vector3d& axis_u,
                                                          const Eigen::Vector3d& axis_v,
                                                          int bin_count);

// Over the contacts of `snapshot` with contact point in `region`.
absl::StatusOr<std::vector<PolarBin>> ComputePolarDiagram(const Snapshot& snapshot,
                                                          const Region& region,
                                                          const Eigen::Vector3d& axis_u,
                                                          const Eigen::Vector3d& axis_v,
                                                          int bin_count,
                                                          const ContactFilter& filter = {});

}  // namespace granular::analysis

#endif  // ANALYSIS_POLAR_POLAR_H_
