// codirectionality.h -- the misalignment α between the principal directions of the stress
// deviator s and the strain-rate deviator γ̇^d (thesis App. C.5, Fig. C.5; §3.3 defines both).
//
// Why the major axes: σ is tension-positive (stress.h), so a material whose deviatoric stress
// follows the strain rate (s = 2η γ̇^d with η > 0, the "co-directionality" that μ(I) rheology in
// its tensorial form assumes) has its most tensile stress axis along the most extensional
// strain-rate axis. α is the angle between those two axes, in [0, π/2]: 0 for co-directional
// tensors. In simple shear both axes lie in the shear plane, 45° from the flow direction.
//
// A deviator has zero trace, so degeneracy is judged against its size: the major axis is
// undefined when (λ3 − λ2) <= tolerance · |T| (Frobenius norm), e.g. an axisymmetric extension
// diag(−1, −1, 2)·k has one, diag(1, 1, −2)·k has none.
#ifndef ANALYSIS_STRESS_CODIRECTIONALITY_H_
#define ANALYSIS_STRESS_CODIRECTIONALITY_H_

#include <optional>

#include "Eigen/Core"

namespace granular::analysis {

inline constexpr double kDefaultDeviatorDegeneracyTolerance = 1e-6;

// Unit eigenvector of the largest eigenvalue of the symmetric part of `deviator`; absent when the
// top two eigenvalues are within tolerance · |deviator| (a zero tensor has none).
std::optional<Eigen::Vector3d> MajorAxisOfDeviator(
    const Eigen::Matrix3d& deviator, double tolerance = kDefaultDeviatorDegeneracyTolerance);

// α [rad] in [0, π/2] between the major axes of s and γ̇^d (either may carry a trace: it is
// removed first); absent when either major axis is undefined.
std::optional<double> CodirectionalityMisalignment(
    const Eigen::Matrix3d& stress_deviator, const Eigen::Matrix3d& strain_rate_deviator,
    double tolerance = kDefaultDeviatorDegeneracyTolerance);

}  // namespace granular::analysis

#endif  // ANALYSIS_STRESS_CODIRECTIONALITY_H_
