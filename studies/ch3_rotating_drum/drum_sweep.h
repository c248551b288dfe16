// drum_sweep.h -- what a sweep of drum flow fields shows together (thesis §3.4, Fig. 3.5): μ(I)
// fitted over the points of every flow field where the μ(I) law holds, μ against δθ in the creep
// layers, and the flow thickness h_f and the threshold I_th against the rotation speed.
//
// A member is one finished run of //studies/ch3_rotating_drum:rotating_drum: its /results
// scalars and its width-averaged profile table (<run>.profiles.csv), so a sweep re-uses each
// run's own layer depths rather than re-deriving them.
//
// POOLING RULES (the per-run rules of drum_observables.h, applied to every member):
//  * μ(I) points: z_surf <= z <= z_th and 0 < I <= kDiluteInertialNumber (§3.4: "as long as
//    I > I_th, all μ−I data can be described by the μ−I frictional law"); fitted linear
//    μ = μ_s + bI and non-linear with I_0 = 0.279 fixed, as Fig. 3.5(a).
//  * Creep points: z_th < z <= z_3 with μ and δθ defined (§3.4: "the creep flow regime where μ
//    has a one-to-one relation with δθ instead of I ... μ is inversely proportional to δθ");
//    a straight line μ = a + c δθ and the correlation coefficient summarise the relation (the
//    thesis gives no fitted values).
//  * Both ranges' ends are compared with a margin of 10⁻⁶ d̄, so a row a few ulps off a layer
//    depth (rounding through metres and text) stays on its side of the boundary.
//  * Against speed, per case (the member's config stem without its `_w<speed>` part): h_f, z_th
//    and log10 I_th as straight lines in log10 of the thesis speed (Figs. 3.5(b)-(c); the thesis:
//    h_f and I_th rise with ω). z_th is there because h_f = z_2 − z_surf inherits the noise of
//    z_2 from the δθ profile, while z_th (= z_2 in the thesis) comes from the smooth |v| profile.
//    I_th is fitted as read at z_th and as read at z_2 (members without inertial_number_at_z2,
//    analysed before it existed, give no point to the second).
//  * Against wall friction, per family and thesis speed: h_f, z_th, log10 I_th and θ_d as
//    straight lines in μ_w (§3.4 on Figs. 3.5(b)-(c): the drum width changes h_f more than the
//    wall friction does, and a weaker boundary effect, smaller μ_w, gives a smaller I_th). A
//    family is a case label without its `_mu<digits>.<digits>` part, so the W ≈ 21 d̄ drum's four
//    wall frictions are one family while its μ_r variants (`_mur...`) and the other widths are
//    others. μ_w is read from the member's own config (DrumWallFriction), not from its name.
// A line is fitted from 3 points with a spread in x (seeds of one field count as points), so a
// "trend" over two speeds or two frictions rests on the seed spread of one end.
// A member without layers (layers_found = 0) or without z_surf / z_th / z_3 contributes no
// points of the kind that needs them and is still listed.
//
// SEEDS: members with the same case and thesis speed are seeds of one flow field (a seed copy
// of a config is named <stem>_seed<N>, which the case label drops). Per field the sweep gives
// the mean and the sample standard deviation (n − 1) over its members of each of
// kDrumSweepFieldQuantities, so a comparison between fields can be set against how far one
// field's seeds scatter. Two members of one field with the same seed are the same run twice
// (the engine is deterministic) and are refused: pooling them would shrink the spread.
#ifndef STUDIES_CH3_ROTATING_DRUM_DRUM_SWEEP_H_
#define STUDIES_CH3_ROTATING_DRUM_DRUM_SWEEP_H_

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "proto/study.pb.h"

namespace granular {

struct DrumProfileRow {
  double z_over_d = 0.0;
  std::optional<double> inertial_number;
  std::optional<double> friction_ratio;
  std::optional<double> delta_theta_deg;
};

struct DrumSweepMember {
  std::string label;       // the run's stem, e.g. drum_periodic_w33.69_ci
  std::string case_label;  // the stem without the speed, e.g. drum_periodic_ci
  std::map<std::string, double> scalars;  // the run's /results
  std::vector<DrumProfileRow> profile;    // width-averaged rows, z/d̄ increasing into the bed
  std::optional<uint64_t> seed;           // the run's /metadata seed; nullopt if unknown
  std::optional<double> wall_friction;    // DrumWallFriction of the run's config; nullopt if the
                                          // run file keeps no config or it has no mantle
};

// The per-run scalars summarised over a field's seeds. The two log10_ ones are taken from
// inertial_number_at_zth / _at_z2 (runs analysed before the log10_ scalars existed have those);
// creep_mu_per_delta_theta_deg is the straight line through the member's own creep points
// (the pooling rule above, at least 3 points), as the members table lists it.
inline constexpr const char* kDrumSweepFieldQuantities[] = {
    "surface_angle_deg",      "surface_s_shape_deg",          "z_th_diameters",
    "z_2_diameters",          "h_f_diameters",                "log10_inertial_number_at_zth",
    "log10_inertial_number_at_z2", "delta_theta_plateau_deg", "velocity_decay_length_diameters",
    "mu_s",                   "mu_i_slope_b",                 "creep_friction_ratio",
    "creep_mu_per_delta_theta_deg", "local_deformation_at_zth",
    "steady_creep_thickness_diameters", "steady_creep_thickness_paper_clock_diameters",
    "local_deformation_at_z2",    "steady_creep_thickness_from_z2_diameters",
    "steady_creep_thickness_from_z2_paper_clock_diameters"};

struct DrumSweepSpread {
  int members = 0;            // members that have the quantity
  double mean = 0.0;
  std::optional<double> sd;   // sample standard deviation; nullopt for fewer than 2 members
};

// One flow field: a case at one thesis speed, with the members (indices) that ran it.
struct DrumSweepField {
  std::string case_label;
  int case_index = 0;  // the case's index in DrumSweepAnalysis::case_labels
  double paper_speed_deg_per_s = 0.0;
  std::vector<int> members;
  std::map<std::string, DrumSweepSpread> spread;  // by quantity; absent if no member has it
};

// The members of one family at one thesis speed with at least two distinct wall frictions.
struct DrumSweepFrictionSeries {
  std::string family_label;
  double paper_speed_deg_per_s = 0.0;
  std::vector<int> members;
  double min_wall_friction = 0.0, max_wall_friction = 0.0;
};

struct DrumSweepAnalysis {
  std::map<std::string, double> scalars;
  // One row per member (in the order given): its case index (cases numbered in order of first
  // appearance, as case_labels), speed, layer depths, h_f, I_th (at z_th and at z_2), θ_d, its
  // own creep slope, and its steady-creep layer (|γ̇^d|/2Ω at z_th and the layer's thickness on
  // the drum's and on the thesis drum's clock, drum_observables.h; empty for runs analysed
  // before they existed).
  std::string members_csv;
  std::vector<std::string> case_labels;  // case_labels[k] is case k
  std::string mu_i_points_csv;   // the pooled μ(I) points (member index, z, I, μ)
  std::string creep_points_csv;  // the pooled creep points (member index, z, δθ, μ)
  // Flow fields in order of first appearance; fields_csv has one row per field: its index, case
  // index, speed, member count, then <quantity>_members, _mean, _sd per field quantity.
  std::vector<DrumSweepField> fields;
  std::string fields_csv;
  // In order of first appearance; series k's lines are the scalars
  // friction_series<k>_<scalar>_per_wall_friction (and _error), scalar one of
  // kDrumSweepFrictionQuantities, per unit of μ_w.
  std::vector<DrumSweepFrictionSeries> friction_series;
};

// A per-run scalar set against μ_w (log10_inertial_number_at_zth as in the field spreads), with
// §3.4's reading of it on Figs. 3.5(b)-(c) ("-" where the thesis says nothing) and its unit,
// for the printed comparison.
struct DrumSweepFrictionQuantity {
  const char* scalar;
  const char* thesis;
  const char* unit;
};
inline constexpr DrumSweepFrictionQuantity kDrumSweepFrictionQuantities[] = {
    {"h_f_diameters", "weak (W matters more)", "d"},
    {"z_th_diameters", "-", "d"},
    {"log10_inertial_number_at_zth", "rises with mu_w", "decades"},
    {"surface_angle_deg", "-", "deg"}};

// "drum_periodic_w33.69_ci" -> "drum_periodic_ci": drops the `_w<digits>.<digits>` speed part
// and a `_seed<digits>` or `_fill<digits>` part (the first; another seed or fill of the case);
// a stem without either is its own case.
std::string DrumSweepCaseLabel(const std::string& stem);

// "drum_w21_mu0.2_lite" -> "drum_w21_lite": drops a `_mu<digits>.<digits>` part followed by "_"
// or the end (not `_mur<...>`); a label without one is its own family.
std::string DrumSweepFamilyLabel(const std::string& case_label);

// Table 3.1's wall friction of a drum config: the sliding friction of the fill (the first
// material of a source that is not a glued layer) against the material of the cylinder wall
// (the first wall with a cylinder shape), as the engine resolves the pair. The drum configs
// give the glued beads and the front glass this value too (make_configs.py). nullopt without a
// free source or a cylinder wall.
std::optional<double> DrumWallFriction(const proto::Study& study);

// The width-averaged rows of a <run>.profiles.csv (columns z_over_d, inertial_number,
// friction_ratio, delta_theta_deg; others ignored). `source` names the text in errors.
absl::StatusOr<std::vector<DrumProfileRow>> ParseDrumProfiles(const std::string& csv_text,
                                                              const std::string& source);

// Reads a run file's /results, its /metadata seed and config (for the wall friction; a run file
// with an empty config text gives none) and the <run without .h5>.profiles.csv beside it.
// NotFound names the missing file; InvalidArgument a run whose results lack
// paper_speed_deg_per_s or whose config text does not parse as a study.
absl::StatusOr<DrumSweepMember> LoadDrumSweepMember(const std::string& run_path);

// Fails with InvalidArgument for no members, two members with the same label, a member
// without a finite paper_speed_deg_per_s, or two members of one field with the same seed;
// the fits' scalars are left out (and mu_i_fit_found / creep_fit_found = 0) when too few
// points exist.
absl::StatusOr<DrumSweepAnalysis> AnalyseDrumSweep(const std::vector<DrumSweepMember>& members);

}  // namespace granular

#endif  // STUDIES_CH3_ROTATING_DRUM_DRUM_SWEEP_H_
