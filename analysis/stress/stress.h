// stress.h -- homogenised (Love-Weber) Cauchy stress of a contact set and its invariants.
// Thesis eq. 2.7 and §3.3 (iii). SI units: forces [N], lengths [m], stress [Pa] (3D) or
// [N/m] (2D, per unit out-of-plane length).
//
// Sign convention (checked in stress_test): Snapshot's contact force f^c acts on `first` and the
// branch vector b^c points from `first` to `second`. A compressive (repulsive) contact pushes
// `first` away from `second`, so f^c · b^c < 0 and sym(f^c ⊗ b^c) has a negative trace: σ is
// tension-positive, and the pressure P = -σ_kk/3 is positive under compression. For a wall
// contact b^c runs from the centroid to the contact point, which is the particle's own share of
// Σ_p Σ_c f ⊗ (x_c - x_p), so the same formula applies. Each pair is stored once in a Snapshot.
#ifndef ANALYSIS_STRESS_STRESS_H_
#define ANALYSIS_STRESS_STRESS_H_

#include <optional>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "analysis/region/region.h"
#include "granular/io/snapshot.h"

namespace granular::analysis {

// sym(f ⊗ b) = (f b^T + b f^T)/2 [N m], one contact's term of eq. 2.7.
inline Eigen::Matrix3d ContactStressMoment(const Eigen::Vector3d& force,
                                           const Eigen::Vector3d& branch) {
  const Eigen::Matrix3d moment = force * branch.transpose();
  return 0.5 * (moment + moment.transpose());
}

// σ = (1/V) Σ_c sym(f^c ⊗ b^c) (eq. 2.7) over the given contact forces and branch vectors.
// Fails if the arrays differ in length, if there are no contacts, or if volume <= 0.
absl::StatusOr<Eigen::Matrix3d> HomogenisedStress(const std::vector<Eigen::Vector3d>& forces,
                                                  const std::vector<Eigen::Vector3d>& branches,
                                                  double volume);

// σ (world frame) over the contacts of `snapshot` whose contact point lies in `region`, with
// V = region.Measure(snapshot.dimension) (an area in 2D). Fails (FailedPrecondition) if no
// contact lies in the region.
absl::StatusOr<Eigen::Matrix3d> HomogenisedStress(const Snapshot& snapshot, const Region& region,
                                                  const ContactFilter& filter = {});

struct StressInvariants {
  // P = -σ_kk/3 in 3D, -(σ_xx + σ_yy)/2 in 2D [Pa]; positive under compression.
  double pressure = 0.0;
  // s = σ + P I (in 2D only the x-y block; the z row and column are zero).
  Eigen::Matrix3d deviator = Eigen::Matrix3d::Zero();
  // τ = sqrt(s:s/2) [Pa] (§3.3 (iii)).
  double shear_stress = 0.0;
  // μ = τ/P; absent when P <= 0 (no compressive load, so bulk friction is undefined).
  std::optional<double> friction_ratio;
};

// Invariants of σ in `dimension` 2 or 3 (InvalidArgument otherwise). Frame-independent.
absl::StatusOr<StressInvariants> ComputeStressInvariants(const Eigen::Matrix3d& sigma,
                                                         int dimension);

}  // namespace granular::analysis

#endif  // ANALYSIS_STRESS_STRESS_H_
