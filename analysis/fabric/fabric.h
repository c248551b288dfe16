// fabric.h -- contact fabric χ^c and force-transmission tensor χ^f, their principal directions,
// anisotropies and the misalignment δθ = |θ_c − θ_f| (thesis eq. 3.1, §3.4; Appendix C.4).
//
//   χ^c_ij = ⟨n_i n_j⟩,   χ^f_ij = ⟨|f| n_i n_j⟩ / ⟨|f|⟩,   |f| = sqrt(f_n² + f_t²)
//
// averages over contacts; n is the unit contact normal (Snapshot: from `second` towards
// `first`; n ⊗ n is blind to its sign). Both tensors have unit trace.
//
// A principal direction is an axis, not a vector: θ and θ + 180° are the same direction, which
// is why δθ is folded into [0°, 90°]. When the largest eigenvalues are (nearly) equal, e.g. an
// isotropic fabric χ^c = I/3, there is no major direction; the functions below return
// std::nullopt then rather than an arbitrary eigenvector.
#ifndef ANALYSIS_FABRIC_FABRIC_H_
#define ANALYSIS_FABRIC_FABRIC_H_

#include <optional>
#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "analysis/region/region.h"
#include "granular/io/snapshot.h"

namespace granular::analysis {

// Relative eigenvalue gap (λ_major − λ_next)/trace below which the major direction is called
// undefined. 1e-6 is far above round-off of an exactly isotropic set (~1e-16) and far below the
// anisotropies of sheared packings (~1e-2 and up); callers with noisy data may pass a larger one.
inline constexpr double kDefaultDegeneracyTolerance = 1e-6;

struct FabricTensors {
  Eigen::Matrix3d chi_c = Eigen::Matrix3d::Zero();  // ⟨n⊗n⟩ (eq. 3.1)
  Eigen::Matrix3d chi_f = Eigen::Matrix3d::Zero();  // ⟨|f| n⊗n⟩/⟨|f|⟩ (eq. 3.1)
  int contact_count = 0;
  double mean_force_magnitude = 0.0;  // ⟨|f|⟩ [N]
};

// Sums from which FabricTensors follow; they add across snapshots (pooled time average).
struct FabricAccumulator {
  Eigen::Matrix3d sum_nn = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d sum_f_nn = Eigen::Matrix3d::Zero();
  double sum_f = 0.0;
  int contact_count = 0;

  // `normal` need not be unit (it is normalised); a zero normal is ignored.
  void Add(const Eigen::Vector3d& normal, double force_magnitude);
  void Merge(const FabricAccumulator& other);
  // Fails if no contacts were added, or if χ^f is requested with ⟨|f|⟩ = 0 (all forces zero).
  absl::StatusOr<FabricTensors> Finish() const;
};

// χ^c and χ^f from normals and force magnitudes |f| [N] (same length, non-empty).
absl::StatusOr<FabricTensors> ComputeFabric(const std::vector<Eigen::Vector3d>& normals,
                                            const std::vector<double>& force_magnitudes);

// Over the contacts of `snapshot` whose contact point lies in `region` (world frame tensors).
absl::StatusOr<FabricTensors> ComputeFabric(const Snapshot& snapshot, const Region& region,
                                            const ContactFilter& filter = {});

struct PrincipalAxes {
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();  // ascending: λ1 <= λ2 <= λ3
  Eigen::Matrix3d eigenvectors = Eigen::Matrix3d::Identity();  // column k for eigenvalues[k]
  // Unit major eigenvector (for λ3); absent when (λ3 − λ2)/trace < tolerance.
  std::optional<Eigen::Vector3d> major_direction;
};

// Eigen-decomposition of the symmetric part of `tensor`.
PrincipalAxes ComputePrincipalAxes(const Eigen::Matrix3d& tensor,
                                   double degeneracy_tolerance = kDefaultDegeneracyTolerance);

// Angle [rad] in [0, π) of the major principal axis of the tensor restricted to the plane
// spanned by unit vectors `axis_u`, `axis_v` (e.g. the flow plane), measured from `axis_u`
// towards `axis_v`: with T_uu = u·Tu etc., θ = ½ atan2(2 T_uv, T_uu − T_vv). Absent when the
// in-plane eigenvalue gap sqrt(((T_uu − T_vv)/2)² + T_uv²)·2 is below
// degeneracy_tolerance·trace(T).
std::optional<double> MajorAngleInPlane(const Eigen::Matrix3d& tensor,
                                        const Eigen::Vector3d& axis_u,
                                        const Eigen::Vector3d& axis_v,
                                        double degeneracy_tolerance = kDefaultDegeneracyTolerance);

// δθ = |θ_c − θ_f| folded into [0, π/2] [rad]: axes are defined modulo π, so the difference is
// reduced modulo π and then d -> π − d when d > π/2.
double FoldedMisalignment(double theta_c, double theta_f);

// Misalignment [rad] between two 3D axes (unit or not): acos(|a·b|/(|a||b|)) in [0, π/2].
double AxisMisalignment(const Eigen::Vector3d& axis_a, const Eigen::Vector3d& axis_b);

// δθ read in 3D: the misalignment [rad] in [0, π/2] between the major principal axes of χ^c and
// χ^f themselves, not of their flow-plane restrictions. §3.4 calls θ_c, θ_f "the major principle
// direction" of each tensor without naming a plane; an axis that leaves the flow plane adds to
// this angle and not to the in-plane one. Absent when either tensor has no major direction.
std::optional<double> MajorAxisMisalignment(const FabricTensors& fabric,
                                            double degeneracy_tolerance = kDefaultDegeneracyTolerance);

// Anisotropy a = (λ3 − λ1)/(λ3 + λ1) from the extreme eigenvalues (Appendix C.4), in [0, 1].
// Fails if λ3 + λ1 <= 0.
absl::StatusOr<double> EigenvalueAnisotropy(const Eigen::Matrix3d& tensor);

// Scalar deviatoric anisotropy of a fabric-like tensor T, normalised by its trace (T' is the
// deviator of T/tr T). It is the coefficient of the usual second-order Fourier fits:
//   2D: P(θ) = (1 + a cos 2(θ − θ0))/2π          ->  a = 4 sqrt(T':T'/2) = 2(λmax − λmin)/tr T
//   3D: P(n) = (1 + a_ij n_i n_j)/4π, a_ij = (15/2) T'_ij,  a = sqrt(3/2 a:a)
// (for the axisymmetric a_ij = a (e_i e_j − δ_ij/3) the 3D scalar equals a).
// Fails if trace(T) <= 0 or `dimension` is not 2 or 3.
absl::StatusOr<double> DeviatoricAnisotropy(const Eigen::Matrix3d& tensor, int dimension);

}  // namespace granular::analysis

#endif  // ANALYSIS_FABRIC_FABRIC_H_
