// drum_observables.h -- what the rotating-drum study measures on its sampling window (thesis
// §3.3-3.4, Figs. 3.3-3.5, App. C.2-C.3): the free-surface angle and its stationarity, the
// coarse-grained flow field at the drum centre, the layer depths of the δθ(z) profile, and μ(I)
// fits. SI units inside; scalars named with their unit (depths in mean diameters d̄, angles in
// degrees, as the thesis plots them).
//
// PROCEDURE (every step is a library function under analysis/):
//  1. Sampling frames: those from the sampling start on (granular/sim:study_runner
//     SamplingStartTime: when the stage "sample" began, the spin-up before it ending once steady
//     or after its longest duration; analysis_parameters["sample_start_time_s"] overrides it, as in
//     configs written before the steady stop). The configs keep frames from that stage on
//     (output.frames_start_stage).
//  2. Free surface per frame (analysis/repose:drum_surface) over |h| <= surface_half_span about
//     the drum axis; θ_d = mean over frames. The whole surface (App. C, Fig. C.4, the "S-shape"):
//     the same columns over |h| <= kSurfaceProfileReach R, a line fitted per frame to each end
//     segment kSurfaceEndStart R <= |h| <= kSurfaceProfileReach R, their angles averaged over
//     frames; surface_s_shape_deg = θ_d − the mean of the two end angles (> 0: both ends
//     flatter than the centre).
//  3. STATIONARITY: the window is split in halves; the run counts as stationary when the mean
//     surface angle of the halves differs by <= kMaxAngleDriftDeg and the mean kinetic energy by
//     <= kMaxKineticEnergyDrift (relative). Both drifts are reported; `stationary` is 1 or 0 (a
//     non-stationary run is still analysed, and its golden would catch the change).
//  4. Frame F (analysis/region): origin on the axis at analysis_origin_x_m, y downstream along
//     the mean surface, z into the bed, rotating with the drum (velocities relative to it).
//  5. Coarse-grained fields on the §3.3 grid (analysis/coarse_grain): x from grid_x_first to
//     grid_x_last, z from −grid_depth_above_axis to grid_max_depth (all in d̄, step d̄), boxes
//     L_xz × box_length_y × L_xz with L_xz = box_length_xz_diameters (optional, default 2 d̄ as
//     §3.3; allowed 0.5-5 d̄); drum-width averages. φ from radical Voronoi cells in the domain
//     box with each non-periodic face moved in to a flat wall along it (VoronoiContainerInWalls).
//     δθ RULE: in each box and sampling frame, the angle between the 3D major principal axes of
//     that frame's χ^c and χ^f (analysis/fabric: MajorAxisMisalignment), averaged over the frames.
//     This is the thesis's text read literally: θ_c, θ_f are "the major principle direction" of
//     each tensor (§3.4, no plane named; δθ in [0°, 90°]) and "the values of all fields ... are
//     the temporal average of instantaneous ones computed via spatial coarse-graining within each
//     box" (§3.3). It carries each frame's scatter of the axes, so it depends on the contacts per
//     box and frame (README: box-length check). Reported beside it (profiles and plateau means
//     over the same z_1..z_2): the flow-plane angles of the time-averaged tensors, of each frame's,
//     and the 3D axes of the time-averaged tensors.
//  6. Layers (analysis/layers: AnalyseLayers) on the profiles below z_surf (φ = ½ max φ):
//     z_surf, z_1, z_2, z_3, δθ plateau, z_th, λ (the |v| fit starts at z_surf, not z_1),
//     h_f, I(z_1), I_th (at z_th, and at z_2 where §3.4 reads it), the mean μ and φ over
//     z_th < z <= z_th + kCreepReadingDepthDiameters d̄, and the steady-creep layer: |γ̇^d|/2Ω
//     at z_th and how far below z_th it falls through 1 (§3.4, Fig. 3.3: 3-5 d̄ at 33.69 °/s).
//  7. μ(I) (analysis/fit:model_fits) on the width-averaged points with z_surf <= z <= z_th and
//     0 < I <= kDiluteInertialNumber (the thesis's dilute-gas limit): linear μ_s + bI and
//     non-linear with I_0 = 0.279 fixed.
#ifndef STUDIES_CH3_ROTATING_DRUM_DRUM_OBSERVABLES_H_
#define STUDIES_CH3_ROTATING_DRUM_DRUM_OBSERVABLES_H_

#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "analysis/coarse_grain/coarse_grain.h"
#include "analysis/repose/drum_surface.h"
#include "granular/io/snapshot.h"
#include "granular/sim/study_runner.h"
#include "proto/study.pb.h"

namespace granular {

inline constexpr double kMaxAngleDriftDeg = 1.0;
inline constexpr double kMaxKineticEnergyDrift = 0.2;
inline constexpr double kDiluteInertialNumber = 0.3;  // §3.4: above it, no μ(I)
inline constexpr double kThesisI0 = 0.279;            // Fig. 3.5(a), held fixed
// Depth below z_th over which creep_friction_ratio and creep_volume_fraction average.
inline constexpr double kCreepReadingDepthDiameters = 10.0;
// The half-filled bed's surface meets the mantle near |h| = R cos θ_d ≈ 0.89 R (θ_d ≈ 27°); the
// profile stops short of it so that no column reaches the glued layer.
inline constexpr double kSurfaceProfileReach = 0.8;
inline constexpr double kSurfaceEndStart = 0.5;

struct DrumAnalysis {
  std::map<std::string, double> scalars;
  // CSV text by file suffix, written beside the run file as <stem>.<suffix>:
  //   profiles.csv          width-averaged profiles against z/d̄
  //   boxes.csv             every grid box: the μ(I), φ(I), δθ(I) point clouds and the α map
  //   surface.csv           surface angle and height per sampling frame
  //   surface_profile.csv   the time-averaged whole surface (Fig. C.4) and its departure from
  //                         the central line
  std::map<std::string, std::string> tables;
};

// The μ(I) fits of step 7 on (I, μ) points, as scalars: mu_s, mu_i_slope_b (linear), mu_1, mu_2
// (non-linear, I_0 = kThesisI0 fixed), each with "_error", and mu_i_fit_found (1 when both
// fits succeed; a failed fit leaves its scalars out).
void AddMuIFitScalars(const std::vector<double>& inertial_number,
                      const std::vector<double>& friction_ratio,
                      std::map<std::string, double>* scalars);

// Step 6's creep-layer reading (§3.4: there μ follows δθ, and φ(I) fails where the walls are
// close): the means of the width-averaged μ and φ over z_th < z <= z_th +
// kCreepReadingDepthDiameters · d (depths [m]) as creep_friction_ratio and creep_volume_fraction;
// a scalar is left out when no depth in the range has a value.
void AddCreepLayerMeans(const std::vector<analysis::WidthAverage>& friction_ratio,
                        const std::vector<analysis::WidthAverage>& volume_fraction, double z_th,
                        double d, std::map<std::string, double>* scalars);

// Step 6's steady-creep layer (§3.4: "a layer (with thickness 3d̄ ~ 5d̄) right after entering the
// creep regime where the local deformation is larger than one"): from the width-averaged
// |γ̇^d|/2Ω, its value at z_th as local_deformation_at_zth and the distance below z_th [d̄] where
// it falls below 1 as steady_creep_thickness_diameters (0 when it is below 1 at z_th already;
// left out when it stays above 1 to the grid's depth). ln-linear between grid rows.
// The threshold's clock is the drum's half-turn π/ω; a lite or ci drum turns faster than the
// thesis's at the same Froude number (ω/ω_paper = √(R_paper/R)), so the same shear rate gives it
// less deformation per half-turn. steady_creep_thickness_paper_clock_diameters reads the layer on
// the thesis drum's half-turn instead: where |γ̇^d|·π/ω_paper = (ω/ω_paper)·|γ̇^d|/2Ω falls
// below 1 (`drum_to_paper_speed` = ω/ω_paper; 1 at paper scale, where both readings agree).
// The thesis enters the creep regime at z_2 = z_th; in walled lite drums z_2 (end of the δθ
// plateau) lies above z_th (velocity), so the same readings are made from z_2 too:
// local_deformation_at_z2, steady_creep_thickness_from_z2_diameters and
// steady_creep_thickness_from_z2_paper_clock_diameters (thickness below z_2).
void AddSteadyCreepLayer(const std::vector<analysis::WidthAverage>& local_deformation,
                         double z_th, double z_2, double d, double drum_to_paper_speed,
                         std::map<std::string, double>* scalars);

// The scalars AddSteadyCreepLayer writes from one start depth, named once for it and for the
// sweep that copies them (drum_sweep's members table).
struct SteadyCreepKeys {
  const char* deformation_at_start;
  const char* thickness_own_clock;
  const char* thickness_paper_clock;
};
inline constexpr SteadyCreepKeys kSteadyCreepFromZth = {
    "local_deformation_at_zth", "steady_creep_thickness_diameters",
    "steady_creep_thickness_paper_clock_diameters"};
inline constexpr SteadyCreepKeys kSteadyCreepFromZ2 = {
    "local_deformation_at_z2", "steady_creep_thickness_from_z2_diameters",
    "steady_creep_thickness_from_z2_paper_clock_diameters"};

// Step 2's whole surface (Fig. C.4), exposed for its test: per frame the surface columns over
// |h| <= kSurfaceProfileReach · drum_radius and a line per end segment; adds
// surface_angle_upper_end_deg / _lower_end_deg (the upper end is the one the central line of
// angle `angle_deg` rises towards) and surface_s_shape_deg to out->scalars when both ends were
// fitted, and the time-averaged columns with their departure from the central line (angle_deg,
// `height_at_axis` [m]) as out->tables["surface_profile.csv"], over frames first_frame on.
// Fails on bad options.
absl::Status AddWholeSurface(const FrameStore& frames, int64_t first_frame,
                             analysis::DrumSurfaceOptions options, double drum_radius,
                             double angle_deg, double height_at_axis, double d,
                             DrumAnalysis* out);

// Step 5's Voronoi container: the study's domain box, each non-periodic face moved in to the
// plane wall whose normal lies along that axis and points into the box (the drum's rear plane
// and front glass), when the wall stays put (granular/sim:stationary_walls; the faces moved by
// analysis/voronoi:ContainerOnWallPlanes, as granular_analyze coarse_grain does by default). Beads
// against a flat wall then get cells clipped by it; with the domain box alone the front-glass
// beads' cells reached 2.5 mm past the glass, which read φ ≈ 0.25 in the narrow drum's front
// column and lowered its width-averaged φ by 0.04 (README "φ(I)").
analysis::VoronoiContainer VoronoiContainerInWalls(const proto::Study& study);

// Fails when a required analysis parameter is missing, there are fewer than 4 sampling frames,
// or the surface cannot be found; layer or fit failures only leave their scalars out (and set
// layers_found / mu_i_fit_found to 0).
absl::StatusOr<DrumAnalysis> AnalyseDrumRun(const proto::Study& study, const RunRecord& record);

}  // namespace granular

#endif  // STUDIES_CH3_ROTATING_DRUM_DRUM_OBSERVABLES_H_
