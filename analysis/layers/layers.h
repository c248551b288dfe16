// layers.h -- flow-regime boundaries from depth profiles (thesis §3.4, Figs. 3.3-3.4, App. C.8).
//
// Depth z [m] increases into the bed (frame z axis pointing down from the free surface).
// Profiles are drum-width averages sampled on the coarse-graining grid; undefined points are
// simply left out of a profile (each profile carries its own depths).
//
// DETECTION RULES
// * Exponential velocity layer and z_th: over the points with z >= z_start and |v| > 0, ln|v|
//   is fitted by two straight-line segments split between consecutive samples (each with at
//   least `min_points_per_segment` points), choosing the split that minimises the total squared
//   residual. The shallower segment is the exponential layer |v| = v_0 exp(−(z − z_start)/λ);
//   z_th is its last sample ("end point of the exponential velocity profile", §3.4).
// * δθ layers: δθ(z) is fitted by four segments — linear, constant, linear, linear — split at
//   sample indices i1 < i2 < i3 (each segment >= min_points_per_segment), minimising the total
//   squared residual subject to the thesis' shape: slope <= 0 in layer 1 (δθ decreases, the
//   collisional layer), constant in layer 2 (the dense-flow plateau, δθ ≈ 10°), slope >= 0 in
//   layer 3 (creep), anything in layer 4 (slow relaxation). The layer-1 constraint is a
//   constraint, not a filter: where δθ does not fall near the surface (a collisional layer
//   thinner than the profile resolves, as in small drums), layer 1 fits as a constant, merges
//   with the plateau, and z_1 is reported at the shallowest sample with decrease_slope = 0. Each breakpoint z_k is where the two
//   adjacent fitted lines intersect, clamped to the gap between the last sample of one segment
//   and the first of the next (so it is exact for a continuous piecewise-linear profile).
//   z_1: end of the decrease (expect I(z_1) ≈ 0.1); z_2: end of the plateau (expect z_2 = z_th);
//   z_3: end of the increase.
// * Free surface z_surf: the shallowest depth at which the volume fraction φ first reaches
//   `surface_fraction_of_max` (default ½) of its maximum over the profile, linearly interpolated
//   between the bracketing samples.
// * h_f = z_2 − z_surf; I_th = I(z_th), interpolated linearly in ln I between samples.
#ifndef ANALYSIS_LAYERS_LAYERS_H_
#define ANALYSIS_LAYERS_LAYERS_H_

#include <optional>
#include <vector>

#include "absl/status/statusor.h"

namespace granular::analysis {

struct DepthProfile {
  std::vector<double> depth;  // [m], strictly increasing
  std::vector<double> value;
};

// Value at `depth` by linear interpolation (in ln value when `logarithmic`, which needs
// positive values). Fails outside the sampled range or on a malformed profile.
absl::StatusOr<double> InterpolateProfile(const DepthProfile& profile, double depth,
                                          bool logarithmic = false);

// Where a positive profile first falls below `level` at or below depth `from` [m]: `from`
// itself when the value there (interpolated in ln value) is already below `level`, else the
// depth between the bracketing samples where it crosses `level`, in ln value. nullopt when it
// stays at or above `level` down to the profile's last sample. Fails when `from` lies outside
// the profile or a value is not positive.
absl::StatusOr<std::optional<double>> DepthFallingBelow(const DepthProfile& profile, double from,
                                                        double level);

struct ExponentialVelocityLayer {
  double z_start = 0.0;         // first depth used [m]
  double z_th = 0.0;            // end point of the exponential layer [m]
  double speed_at_start = 0.0;  // v_0 [m/s], fitted
  double decay_length = 0.0;    // λ [m], fitted
  double decay_length_error = 0.0;  // standard error of λ [m] from the fit scatter
  int point_count = 0;          // samples in the exponential segment
};

// See DETECTION RULES. Fails if fewer than 2·min_points_per_segment usable samples, or if the
// shallow segment does not decay.
absl::StatusOr<ExponentialVelocityLayer> FitExponentialVelocityLayer(
    const DepthProfile& speed, double z_start, int min_points_per_segment = 4);

struct MisalignmentLayers {
  double z_1 = 0.0, z_2 = 0.0, z_3 = 0.0;  // [m]
  double plateau_misalignment = 0.0;       // δθ on the plateau [same unit as the profile]
  double decrease_slope = 0.0;             // layer 1, per metre
  double increase_slope = 0.0;             // layer 3, per metre
  double relaxation_slope = 0.0;           // layer 4, per metre
  double residual_sum_of_squares = 0.0;
};

// See DETECTION RULES. Fails if fewer than 4·min_points_per_segment samples or no split meets
// the shape constraints.
absl::StatusOr<MisalignmentLayers> DetectMisalignmentLayers(const DepthProfile& misalignment,
                                                            int min_points_per_segment = 3);

// See DETECTION RULES. Fails if φ never reaches the threshold after a sample below it (the
// surface then lies outside the profile).
absl::StatusOr<double> FreeSurfaceDepth(const DepthProfile& volume_fraction,
                                        double surface_fraction_of_max = 0.5);

struct LayerProfiles {
  DepthProfile speed;            // |v| [m/s]
  DepthProfile misalignment;     // δθ [rad or deg; results in the same unit]
  DepthProfile inertial_number;  // I, optional (empty: I_1, I_th absent)
  DepthProfile volume_fraction;  // φ, optional (empty: z_surf, h_f absent)
};

struct LayerOptions {
  // Where the exponential velocity fit starts; absent: at z_1 (the top of the dense layer).
  std::optional<double> velocity_fit_start;
  int min_points_per_segment = 3;
  double surface_fraction_of_max = 0.5;
};

struct LayerSummary {
  MisalignmentLayers misalignment;
  ExponentialVelocityLayer velocity;
  std::optional<double> z_surf;                // [m]
  std::optional<double> flow_thickness;        // h_f = z_2 − z_surf [m]
  std::optional<double> inertial_number_at_z1;  // expect ≈ 0.1
  std::optional<double> inertial_number_at_zth;  // I_th where the |v| exponential ends
  // I_th where §3.4 reads it: the thesis takes z_2 = z_th, and the two part in our drums
  // (README), so the δθ reading is kept beside the |v| one.
  std::optional<double> inertial_number_at_z2;
};

absl::StatusOr<LayerSummary> AnalyseLayers(const LayerProfiles& profiles,
                                           const LayerOptions& options = {});

}  // namespace granular::analysis

#endif  // ANALYSIS_LAYERS_LAYERS_H_
