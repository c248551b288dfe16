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
// A member without layers (layers_found = 0) or without z_surf / z_th / z_3 contributes no
// points of the kind that needs them and is still listed.
#ifndef STUDIES_CH3_ROTATING_DRUM_DRUM_SWEEP_H_
#define STUDIES_CH3_ROTATING_DRUM_DRUM_SWEEP_H_

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"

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
};

struct DrumSweepAnalysis {
  std::map<std::string, double> scalars;
  // One row per member (in the order given): its case index (cases numbered in order of first
  // appearance, as case_labels), speed, layer depths, h_f, I_th (at z_th and at z_2), θ_d.
  std::string members_csv;
  std::vector<std::string> case_labels;  // case_labels[k] is case k
  std::string mu_i_points_csv;   // the pooled μ(I) points (member index, z, I, μ)
  std::string creep_points_csv;  // the pooled creep points (member index, z, δθ, μ)
};

// "drum_periodic_w33.69_ci" -> "drum_periodic_ci": drops the `_w<digits>.<digits>` speed part;
// a stem without one is its own case.
std::string DrumSweepCaseLabel(const std::string& stem);

// The width-averaged rows of a <run>.profiles.csv (columns z_over_d, inertial_number,
// friction_ratio, delta_theta_deg; others ignored). `source` names the text in errors.
absl::StatusOr<std::vector<DrumProfileRow>> ParseDrumProfiles(const std::string& csv_text,
                                                              const std::string& source);

// Reads a run file's /results and the <run without .h5>.profiles.csv beside it. NotFound
// names the missing file; InvalidArgument a run whose results lack paper_speed_deg_per_s.
absl::StatusOr<DrumSweepMember> LoadDrumSweepMember(const std::string& run_path);

// Fails with InvalidArgument for no members, two members with the same label, or a member
// without a finite paper_speed_deg_per_s; the fits' scalars are left out (and mu_i_fit_found /
// creep_fit_found = 0) when too few points exist.
absl::StatusOr<DrumSweepAnalysis> AnalyseDrumSweep(const std::vector<DrumSweepMember>& members);

}  // namespace granular

#endif  // STUDIES_CH3_ROTATING_DRUM_DRUM_SWEEP_H_
