// mass_properties.h -- volume, surface area, centroid and inertia of a level-set solid.
//
// Integrals over the solid use a smoothed Heaviside of φ on the grid nodes (Osher & Fedkiw,
// "Level Set Methods", §1.5; the same quadrature YADE's LS-DEM uses):
//   χ(φ) = 1 − H_ε(φ),  H_ε(φ) = 0 (φ < −ε), 1 (φ > ε), ½(1 + φ/ε + sin(πφ/ε)/π) otherwise,
//   V = Σ χ(φ_n) h^d,   c = Σ χ x_n h^d / V,   I = Σ χ (|r|² 1 − r rᵀ) h^d,  r = x_n − c,
// and the surface measure uses the matching smoothed delta δ_ε = dH_ε/dφ:
//   A = Σ δ_ε(φ_n) |∇φ_n| h^d.
// With ε = 1.5 h all of these converge at second order in h for smooth shapes (measured in
// mass_properties_test). Quantities are per unit density (multiply by ρ for mass and inertia).
// 2D: "volume" is the area [m²] and "surface area" the perimeter [m] (per unit thickness);
// the inertia is that of a unit-thickness plate, with I_zz the polar moment.
#ifndef GRANULAR_GEOMETRY_MASS_PROPERTIES_H_
#define GRANULAR_GEOMETRY_MASS_PROPERTIES_H_

#include "Eigen/Core"
#include "granular/geometry/level_set.h"

namespace granular {

struct MassPropertiesOptions {
  // Half-width ε of the smoothed Heaviside, in grid cells.
  double smoothing_width_cells = 1.5;
};

struct MassProperties {
  double volume = 0.0;        // [m³] (2D: [m²])
  double surface_area = 0.0;  // [m²] (2D: perimeter [m])
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // level-set frame [m]
  // Inertia per unit density about the centroid, level-set frame axes [m⁵] (2D: [m⁴]).
  Eigen::Matrix3d inertia_per_density = Eigen::Matrix3d::Zero();
  // Principal moments per unit density, ascending, and the principal axes as the columns of a
  // proper rotation R (det = +1): inertia_per_density = R diag(moments) Rᵀ. When moments are
  // degenerate (relative gap < kDegenerateMomentTolerance) the level-set axes are kept within
  // the degenerate subspace, so symmetric shapes are not rotated by rounding noise. In 2D the
  // third axis is z and the in-plane pair is the 2×2 eigenbasis.
  Eigen::Vector3d principal_moments_per_density = Eigen::Vector3d::Zero();
  Eigen::Matrix3d principal_axes = Eigen::Matrix3d::Identity();
};

// Moments whose relative difference is below this are treated as equal (cubic / axial symmetry);
// grid sums of a symmetric shape agree to rounding (~1e-14), discretisation asymmetry of a
// rotated shape is ~(h/L)² >> this, so real anisotropy is never discarded.
inline constexpr double kDegenerateMomentTolerance = 1e-9;

// Requires a level set whose solid is non-empty (CHECK).
MassProperties ComputeMassProperties(const LevelSet& level_set,
                                     const MassPropertiesOptions& options = {});

// The smoothed Heaviside and delta above, exposed for surface_nodes' area weights.
double SmoothedHeaviside(double phi, double epsilon);
double SmoothedDelta(double phi, double epsilon);

// Principal decomposition of a symmetric inertia tensor with the tie-breaking rule above.
// `dimension` 2 keeps z as the third axis. Writes ascending moments and a proper rotation.
void PrincipalFrame(const Eigen::Matrix3d& inertia, int dimension, Eigen::Vector3d* moments,
                    Eigen::Matrix3d* axes);

}  // namespace granular

#endif  // GRANULAR_GEOMETRY_MASS_PROPERTIES_H_
