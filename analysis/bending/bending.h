// bending.h -- three-point bending of jammed granular sheets (thesis ch. 4, Figs. 4.2-4.4).
//
//   K    = dF/dδ in the small-strain limit: slope of a straight line F = F_0 + K δ fitted to the
//          force-deflection points with |δ| <= max_deflection (the initial linear-elastic regime
//          before frictional yielding; the intercept absorbs a preload or zero offset)
//   E_f  = K L³ / (4 b h³)                                      (eq. 4.1, beam theory)
//
// L, b, h: length (support span), width and height of the jammed sheet right after confinement,
// before bending. The mean contact number ⟨Z⟩ is analysis/coordination's
// MeanCoordinationNumber; the E_f = A⟨Z⟩^α fit is analysis/fit's FitFlexuralModulusPowerLaw.
// SI units: N, m, Pa.
#ifndef ANALYSIS_BENDING_BENDING_H_
#define ANALYSIS_BENDING_BENDING_H_

#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"
#include "analysis/fit/model_fits.h"
#include "granular/io/snapshot.h"

namespace granular::analysis {

struct BendingStiffness {
  ValueWithError stiffness;  // K [N/m]
  double force_offset = 0.0;  // F_0 [N]
  int points_used = 0;
};

// Fails if fewer than 3 points have |δ| <= max_deflection, or on size mismatch.
absl::StatusOr<BendingStiffness> SmallStrainBendingStiffness(const std::vector<double>& deflection,
                                                             const std::vector<double>& force,
                                                             double max_deflection);

struct SheetDimensions {
  double length = 0.0;  // L [m]
  double width = 0.0;   // b [m]
  double height = 0.0;  // h [m]
};

// E_f = K L³/(4 b h³) (eq. 4.1) with its standard error from that of K. Fails unless K, L, b,
// h > 0.
absl::StatusOr<ValueWithError> FlexuralModulus(const ValueWithError& bending_stiffness,
                                               const SheetDimensions& sheet);

// L, b, h as the extents of the non-fixed particles' bounding spheres (centroid ± radius) along
// the given (orthogonal) axes. The bounding radius over-estimates a level-set particle's reach,
// so prefer measured dimensions when the shapes are far from spherical.
absl::StatusOr<SheetDimensions> SheetDimensionsFromParticles(const Snapshot& snapshot,
                                                             const Eigen::Vector3d& length_axis,
                                                             const Eigen::Vector3d& width_axis,
                                                             const Eigen::Vector3d& height_axis);

}  // namespace granular::analysis

#endif  // ANALYSIS_BENDING_BENDING_H_
