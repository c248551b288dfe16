// Pools finished rotating-drum runs into the sweep-level results of thesis Fig. 3.5
// (drum_sweep.h): μ(I) over every flow field, μ against δθ in the creep layers, h_f and I_th
// against the rotation speed (one command line; a trailing backslash would continue the comment):
//   bazel run //studies/ch3_rotating_drum:drum_sweep --
//       --runs=$PWD/out/sweep/drum_periodic_w02.59_ci.h5,<the other run files, comma-separated>
//       --output_prefix=$PWD/out/sweep/periodic_ci_sweep
// Writes <prefix>.h5 (/results: the pooled fits; /metadata: the member runs),
// <prefix>.members.csv, <prefix>.mu_i_points.csv, <prefix>.creep_points.csv,
// <prefix>.fields.csv (per flow field: the spread over its seeds), and prints the comparison
// with the thesis's Fig. 3.5 values (against speed and against wall friction) and the seed
// spread of each field run more than once.
#include <cstdio>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "granular/common/status_macros.h"
#include "granular/io/atomic_file.h"
#include "granular/io/hdf5_writer.h"
#include "studies/ch3_rotating_drum/drum_sweep.h"
#include "studies/common/version.h"

ABSL_FLAG(std::string, runs, "", "Comma-separated run files (.h5) of rotating_drum, each with "
                                 "its <run>.profiles.csv beside it.");
ABSL_FLAG(std::string, output_prefix, "",
          "Output path prefix (absolute; its directory must exist).");

namespace granular {
namespace {

struct ThesisValue {
  const char* name;
  const char* scalar;
  double value;
  double error;
};

// Fig. 3.5(a) caption (30 flow fields at paper scale).
constexpr ThesisValue kThesisFits[] = {{"mu_s", "mu_s", 0.4148, 0.0017},
                                      {"b", "mu_i_slope_b", 0.8628, 0.0216},
                                      {"mu_1 (I_0 = 0.279)", "mu_1", 0.4089, 0.0023},
                                      {"mu_2 (I_0 = 0.279)", "mu_2", 0.7643, 0.0107}};

void PrintComparison(const DrumSweepAnalysis& sweep) {
  const auto& s = sweep.scalars;
  auto get = [&](const std::string& name) { return s.count(name) ? s.at(name) : std::nan(""); };
  std::printf(
      "\nthesis Fig. 3.5 against this sweep (%g members, %g mu(I) points, I = %.3g..%.3g)\n",
      get("sweep_members"), get("mu_i_points"), get("mu_i_points_min_inertial_number"),
      get("mu_i_points_max_inertial_number"));
  std::printf("  %-22s %-20s %-20s\n", "quantity", "thesis", "sweep");
  for (const ThesisValue& t : kThesisFits) {
    std::printf("  %-22s %.4f +- %-11.4f %.4f +- %.4f\n", t.name, t.value, t.error,
                get(t.scalar), get(absl::StrCat(t.scalar, "_error")));
  }
  std::printf("  %-22s %-20s %.4g +- %.2g per deg (r = %.2f, %g points)\n", "creep d(mu)/d(dtheta)",
              "negative", get("creep_mu_per_delta_theta_deg"),
              get("creep_mu_per_delta_theta_deg_error"), get("creep_mu_delta_theta_correlation"),
              get("creep_points"));
  // A slope needs three speeds of the case (AddSlope); with fewer it is absent, and saying so
  // reads better than "nan +- nan".
  auto print_slope = [&](const std::string& quantity, const char* thesis, const std::string& key,
                         const char* unit) {
    if (!s.count(key)) {
      std::printf("  %-22s %-20s not fitted (needs >= 3 members at >= 2 speeds)\n",
                  quantity.c_str(), thesis);
      return;
    }
    std::printf("  %-22s %-20s %.3g +- %.2g %s per decade of speed\n", quantity.c_str(), thesis,
                get(key), get(absl::StrCat(key, "_error")), unit);
  };
  for (size_t k = 0; k < sweep.case_labels.size(); ++k) {
    const std::string& label = sweep.case_labels[k];
    print_slope(absl::StrCat("h_f, ", label), "rises with speed",
                absl::StrCat("case", k, "_h_f_diameters_per_speed_decade"), "d");
    print_slope(absl::StrCat("z_th, ", label), "(z_2 = z_th)",
                absl::StrCat("case", k, "_z_th_diameters_per_speed_decade"), "d");
    print_slope(absl::StrCat("log10 I_th, ", label), "rises with speed",
                absl::StrCat("case", k, "_log10_i_th_per_speed_decade"), "decades");
    print_slope(absl::StrCat("log10 I at z_2, ", label), "rises with speed",
                absl::StrCat("case", k, "_log10_i_z2_per_speed_decade"), "decades");
  }
  for (size_t k = 0; k < sweep.friction_series.size(); ++k) {
    const DrumSweepFrictionSeries& series = sweep.friction_series[k];
    std::printf("  against wall friction, %s at %g deg/s (%zu members, mu_w %g..%g):\n",
                series.family_label.c_str(), series.paper_speed_deg_per_s, series.members.size(),
                series.min_wall_friction, series.max_wall_friction);
    for (const DrumSweepFrictionQuantity& line : kDrumSweepFrictionQuantities) {
      const std::string key =
          absl::StrCat("friction_series", k, "_", line.scalar, "_per_wall_friction");
      if (!s.count(key)) {
        std::printf("    %-30s %-22s not fitted (needs >= 3 members with layers)\n",
                    line.scalar, line.thesis);
        continue;
      }
      std::printf("    %-30s %-22s %.3g +- %.2g %s per unit mu_w\n", line.scalar, line.thesis,
                  get(key), get(absl::StrCat(key, "_error")), line.unit);
    }
  }
}

// Only fields run with several seeds: their spread is what a difference between two fields
// has to beat.
void PrintSeedSpread(const DrumSweepAnalysis& sweep, const std::vector<DrumSweepMember>& members) {
  for (const DrumSweepField& field : sweep.fields) {
    if (field.members.size() < 2) continue;
    std::printf("\nseed spread of %s at %g deg/s over %zu members (", field.case_label.c_str(),
                field.paper_speed_deg_per_s, field.members.size());
    for (size_t k = 0; k < field.members.size(); ++k) {
      const DrumSweepMember& member = members[field.members[k]];
      std::printf("%s%s", k ? ", " : "", member.label.c_str());
      if (member.seed.has_value()) {
        std::printf(" seed %llu", static_cast<unsigned long long>(*member.seed));
      }
    }
    std::printf("): mean, sample sd (n - 1)\n");
    for (const char* name : kDrumSweepFieldQuantities) {
      const auto it = field.spread.find(name);
      if (it == field.spread.end()) continue;
      const DrumSweepSpread& spread = it->second;
      if (spread.sd.has_value()) {
        std::printf("  %-34s %-12.5g +- %-10.3g (%d members)\n", name, spread.mean, *spread.sd,
                    spread.members);
      } else {
        std::printf("  %-34s %-12.5g (1 member)\n", name, spread.mean);
      }
    }
  }
}

absl::Status Run() {
  const std::string prefix = absl::GetFlag(FLAGS_output_prefix);
  if (prefix.empty()) return absl::InvalidArgumentError("--output_prefix is required");
  std::vector<std::string> paths =
      absl::StrSplit(absl::GetFlag(FLAGS_runs), ',', absl::SkipEmpty());
  if (paths.empty()) return absl::InvalidArgumentError("--runs: give at least one run file");
  std::vector<DrumSweepMember> members;
  for (const std::string& path : paths) {
    ASSIGN_OR_RETURN(DrumSweepMember member, LoadDrumSweepMember(path));
    members.push_back(std::move(member));
  }
  ASSIGN_OR_RETURN(DrumSweepAnalysis sweep, AnalyseDrumSweep(members));

  RunMetadata metadata;
  metadata.study_name = "ch3_drum_sweep";
  metadata.config_text = absl::StrCat("# member runs of the sweep, one per line\n",
                                      absl::StrJoin(paths, "\n"), "\n");
  metadata.project_version = kProjectVersion;
  for (size_t m = 0; m < members.size(); ++m) {
    metadata.extra[absl::StrCat("member_", m)] = members[m].label;
  }
  for (size_t k = 0; k < sweep.case_labels.size(); ++k) {
    metadata.extra[absl::StrCat("case_", k)] = sweep.case_labels[k];
  }
  for (size_t k = 0; k < sweep.friction_series.size(); ++k) {
    metadata.extra[absl::StrCat("friction_series_", k)] =
        absl::StrCat(sweep.friction_series[k].family_label, " at ",
                     sweep.friction_series[k].paper_speed_deg_per_s, " deg/s");
  }
  for (size_t f = 0; f < sweep.fields.size(); ++f) {
    metadata.extra[absl::StrCat("field_", f)] = absl::StrCat(
        sweep.fields[f].case_label, " at ", sweep.fields[f].paper_speed_deg_per_s, " deg/s");
  }
  // Tables first, the .h5 last: a complete .h5 means the whole sweep output is there.
  for (const auto& [suffix, text] :
       {std::pair<const char*, const std::string*>{"members.csv", &sweep.members_csv},
        {"mu_i_points.csv", &sweep.mu_i_points_csv},
        {"creep_points.csv", &sweep.creep_points_csv},
        {"fields.csv", &sweep.fields_csv}}) {
    RETURN_IF_ERROR(WriteFileAtomically(absl::StrCat(prefix, ".", suffix), *text));
  }
  ASSIGN_OR_RETURN(RunWriter writer, RunWriter::Create(prefix + ".h5", metadata));
  RETURN_IF_ERROR(writer.WriteScalarResults(sweep.scalars));
  RETURN_IF_ERROR(writer.Finish());

  std::printf("drum sweep of %zu runs\n", members.size());
  for (size_t m = 0; m < members.size(); ++m) {
    std::printf("  member %zu: %s (case %s)\n", m, members[m].label.c_str(),
                members[m].case_label.c_str());
  }
  for (const auto& [name, value] : sweep.scalars) {
    std::printf("  %-48s %.6g\n", name.c_str(), value);
  }
  PrintComparison(sweep);
  PrintSeedSpread(sweep, members);
  std::printf("\n  wrote %s.h5 and %s.{members,mu_i_points,creep_points,fields}.csv\n",
              prefix.c_str(), prefix.c_str());
  return absl::OkStatus();
}

}  // namespace
}  // namespace granular

int main(int argc, char** argv) {
  absl::ParseCommandLine(argc, argv);
  const absl::Status status = granular::Run();
  if (!status.ok()) {
    std::fprintf(stderr, "error: %s\n", std::string(status.message()).c_str());
    return 1;
  }
  return 0;
}
