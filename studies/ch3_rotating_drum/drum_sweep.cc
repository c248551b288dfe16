#include "studies/ch3_rotating_drum/drum_sweep.h"

#include <cmath>
#include <fstream>
#include <iterator>
#include <optional>
#include <set>

#include "absl/strings/str_cat.h"
#include "analysis/fit/least_squares.h"
#include "analysis/table/table.h"
#include "granular/io/hdf5_reader.h"
#include "granular/io/xdmf_sidecar.h"
#include "granular/sim/study_config.h"
#include "granular/sim/study_materials.h"
#include "studies/ch3_rotating_drum/drum_observables.h"

namespace granular {
namespace {

std::optional<double> Scalar(const DrumSweepMember& member, const std::string& name) {
  const auto it = member.scalars.find(name);
  if (it == member.scalars.end() || !std::isfinite(it->second)) return std::nullopt;
  return it->second;
}

bool HasLayers(const DrumSweepMember& member) {
  const std::optional<double> found = Scalar(member, "layers_found");
  return found.has_value() && *found == 1.0;
}

// Pearson correlation of two equally long samples; nullopt when either has no spread.
std::optional<double> Correlation(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double mx = 0.0, my = 0.0;
  for (size_t k = 0; k < x.size(); ++k) {
    mx += x[k] / n;
    my += y[k] / n;
  }
  double sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (size_t k = 0; k < x.size(); ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    syy += (y[k] - my) * (y[k] - my);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  if (!(sxx > 0.0) || !(syy > 0.0)) return std::nullopt;
  return sxy / std::sqrt(sxx * syy);
}

// Straight line y = a + c x with the slope's standard error into `scalars` under `name`
// ("<name>", "<name>_error"); nothing when fewer than 3 points or no spread in x.
void AddSlope(const std::vector<double>& x, const std::vector<double>& y, const std::string& name,
              std::map<std::string, double>* scalars) {
  if (x.size() < 3) return;
  const absl::StatusOr<analysis::FitResult> line = analysis::FitStraightLine(x, y);
  if (!line.ok()) return;
  (*scalars)[name] = line->parameters(1);
  (*scalars)[name + "_error"] = line->standard_errors(1);
}

// A field quantity of one member; the log10_ ones from the plain inertial numbers when positive.
std::optional<double> FieldQuantity(const DrumSweepMember& member,
                                    const std::optional<double>& creep_slope,
                                    const std::string& name) {
  if (name == "creep_mu_per_delta_theta_deg") return creep_slope;
  const std::string log_prefix = "log10_";
  if (name.rfind(log_prefix, 0) == 0) {
    const std::optional<double> value = Scalar(member, name.substr(log_prefix.size()));
    if (!value.has_value() || !(*value > 0.0)) return std::nullopt;
    return std::log10(*value);
  }
  return Scalar(member, name);
}

// Mean and sample standard deviation of each field quantity over each field's members, and
// the fields table.
void AddFieldSpreads(const std::vector<DrumSweepMember>& members,
                     const std::vector<std::optional<double>>& creep_slopes,
                     DrumSweepAnalysis* out) {
  std::vector<std::string> columns = {"field", "case", "paper_speed_deg_per_s", "members"};
  for (const char* name : kDrumSweepFieldQuantities) {
    for (const char* suffix : {"_members", "_mean", "_sd"}) {
      columns.push_back(absl::StrCat(name, suffix));
    }
  }
  analysis::Table table(columns);
  for (size_t f = 0; f < out->fields.size(); ++f) {
    DrumSweepField& field = out->fields[f];
    std::vector<std::optional<double>> row = {static_cast<double>(f),
                                              static_cast<double>(field.case_index),
                                              field.paper_speed_deg_per_s,
                                              static_cast<double>(field.members.size())};
    for (const char* name : kDrumSweepFieldQuantities) {
      std::vector<double> values;
      for (int m : field.members) {
        if (const std::optional<double> v = FieldQuantity(members[m], creep_slopes[m], name);
            v.has_value()) {
          values.push_back(*v);
        }
      }
      if (values.empty()) {
        row.insert(row.end(), {0.0, std::nullopt, std::nullopt});
        continue;
      }
      DrumSweepSpread spread;
      spread.members = static_cast<int>(values.size());
      for (double v : values) spread.mean += v / values.size();
      if (values.size() >= 2) {
        double squares = 0.0;
        for (double v : values) squares += (v - spread.mean) * (v - spread.mean);
        spread.sd = std::sqrt(squares / (values.size() - 1));
      }
      field.spread[name] = spread;
      row.insert(row.end(), {static_cast<double>(spread.members), spread.mean, spread.sd});
    }
    table.AddRow(row);
  }
  int with_seeds = 0;
  for (const DrumSweepField& field : out->fields) with_seeds += field.members.size() >= 2 ? 1 : 0;
  out->scalars["fields"] = static_cast<double>(out->fields.size());
  out->scalars["fields_with_several_members"] = static_cast<double>(with_seeds);
  out->fields_csv = table.ToCsv();
}

// One series per (family, thesis speed) whose members have at least two distinct wall
// frictions; each quantity's straight line in μ_w over the members with layers.
void AddFrictionSeries(const std::vector<DrumSweepMember>& members, DrumSweepAnalysis* out) {
  std::map<std::pair<std::string, double>, std::vector<int>> by_key;
  std::vector<std::pair<std::string, double>> order;
  for (size_t m = 0; m < members.size(); ++m) {
    if (!members[m].wall_friction.has_value()) continue;
    const std::pair<std::string, double> key = {DrumSweepFamilyLabel(members[m].case_label),
                                                *Scalar(members[m], "paper_speed_deg_per_s")};
    if (by_key.find(key) == by_key.end()) order.push_back(key);
    by_key[key].push_back(static_cast<int>(m));
  }
  for (const auto& key : order) {
    const std::vector<int>& series_members = by_key[key];
    std::set<double> frictions;
    for (int m : series_members) frictions.insert(*members[m].wall_friction);
    if (frictions.size() < 2) continue;
    const std::string prefix = absl::StrCat("friction_series", out->friction_series.size(), "_");
    out->friction_series.push_back(
        {key.first, key.second, series_members, *frictions.begin(), *frictions.rbegin()});
    out->scalars[prefix + "members"] = static_cast<double>(series_members.size());
    out->scalars[prefix + "min_wall_friction"] = *frictions.begin();
    out->scalars[prefix + "max_wall_friction"] = *frictions.rbegin();
    for (const DrumSweepFrictionQuantity& quantity : kDrumSweepFrictionQuantities) {
      std::vector<double> x, y;
      for (int m : series_members) {
        if (!HasLayers(members[m])) continue;
        if (const std::optional<double> v =
                FieldQuantity(members[m], std::nullopt, quantity.scalar);
            v.has_value()) {
          x.push_back(*members[m].wall_friction);
          y.push_back(*v);
        }
      }
      AddSlope(x, y, absl::StrCat(prefix, quantity.scalar, "_per_wall_friction"), &out->scalars);
    }
  }
}

// The layer depths are grid depths k·d̄ computed in metres and divided by d̄, and the CSV's
// depths went through text: the same row can differ from a layer depth in the last bits. A
// margin far below the grid step keeps that rounding from moving a row across a layer boundary.
constexpr double kDepthMarginDiameters = 1e-6;

}  // namespace

std::string DrumSweepCaseLabel(const std::string& stem) {
  auto end_of_digits = [](const std::string& text, size_t k) {
    while (k < text.size() && std::isdigit(static_cast<unsigned char>(text[k]))) ++k;
    return k;
  };
  auto ends_part = [](const std::string& text, size_t k) {
    return k == text.size() || text[k] == '_';
  };
  // The speed part: "_w" + digits + "." + digits, followed by "_" or the end.
  std::string label = stem;
  for (size_t at = label.find("_w"); at != std::string::npos; at = label.find("_w", at + 1)) {
    const size_t point = end_of_digits(label, at + 2);
    if (point == at + 2 || point >= label.size() || label[point] != '.') continue;
    const size_t end = end_of_digits(label, point + 1);
    if (end == point + 1 || !ends_part(label, end)) continue;
    label = label.substr(0, at) + label.substr(end);
    break;
  }
  // The seed part: "_seed" or "_fill" (lite_field --seed / --fill_seed: another realisation of
  // the same case) + digits, followed by "_" or the end; the first one in the stem.
  size_t seed_at = std::string::npos, seed_end = 0;
  for (const std::string seed : {"_seed", "_fill"}) {
    for (size_t at = label.find(seed); at != std::string::npos; at = label.find(seed, at + 1)) {
      const size_t end = end_of_digits(label, at + seed.size());
      if (end == at + seed.size() || !ends_part(label, end)) continue;
      if (at < seed_at) {
        seed_at = at;
        seed_end = end;
      }
      break;
    }
  }
  if (seed_at == std::string::npos) return label;
  return label.substr(0, seed_at) + label.substr(seed_end);
}

std::string DrumSweepFamilyLabel(const std::string& case_label) {
  const std::string mu = "_mu";
  for (size_t at = case_label.find(mu); at != std::string::npos;
       at = case_label.find(mu, at + 1)) {
    size_t k = at + mu.size();
    const size_t integer_start = k;
    while (k < case_label.size() && std::isdigit(static_cast<unsigned char>(case_label[k]))) ++k;
    if (k == integer_start || k >= case_label.size() || case_label[k] != '.') continue;
    const size_t fraction_start = ++k;
    while (k < case_label.size() && std::isdigit(static_cast<unsigned char>(case_label[k]))) ++k;
    if (k == fraction_start || (k != case_label.size() && case_label[k] != '_')) continue;
    return case_label.substr(0, at) + case_label.substr(k);
  }
  return case_label;
}

std::optional<double> DrumWallFriction(const proto::Study& study) {
  const proto::ParticleSource* fill = nullptr;
  for (const proto::ParticleSource& source : study.particles()) {
    if (!source.has_glued_layer()) {
      fill = &source;
      break;
    }
  }
  if (fill == nullptr) return std::nullopt;
  for (const proto::Wall& wall : study.walls()) {
    if (wall.has_cylinder()) {
      return MaterialPairCoefficients(study, fill->material(), wall.material()).sliding_friction();
    }
  }
  return std::nullopt;
}

absl::StatusOr<std::vector<DrumProfileRow>> ParseDrumProfiles(const std::string& csv_text,
                                                              const std::string& source) {
  absl::StatusOr<analysis::Table> table = analysis::Table::FromCsv(csv_text, source);
  if (!table.ok()) return table.status();
  std::map<std::string, std::vector<std::optional<double>>> columns;
  for (const char* name : {"z_over_d", "inertial_number", "friction_ratio", "delta_theta_deg"}) {
    absl::StatusOr<std::vector<std::optional<double>>> column = table->Column(name);
    if (!column.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(source, ": ", column.status().message()));
    }
    columns[name] = *std::move(column);
  }
  std::vector<DrumProfileRow> rows;
  for (size_t k = 0; k < table->row_count(); ++k) {
    if (!columns["z_over_d"][k].has_value()) {
      return absl::InvalidArgumentError(
          absl::StrCat(source, ":", k + 2, ": z_over_d is empty (every row needs its depth)"));
    }
    DrumProfileRow row;
    row.z_over_d = *columns["z_over_d"][k];
    row.inertial_number = columns["inertial_number"][k];
    row.friction_ratio = columns["friction_ratio"][k];
    row.delta_theta_deg = columns["delta_theta_deg"][k];
    if (!rows.empty() && !(row.z_over_d > rows.back().z_over_d)) {
      return absl::InvalidArgumentError(absl::StrCat(
          source, ":", k + 2, ": z_over_d = ", row.z_over_d, " does not increase"));
    }
    rows.push_back(row);
  }
  return rows;
}

absl::StatusOr<DrumSweepMember> LoadDrumSweepMember(const std::string& run_path) {
  const std::optional<std::string> stem = RunFileStem(run_path);
  if (!stem.has_value()) {
    return absl::InvalidArgumentError(
        absl::StrCat("sweep member '", run_path, "': expected a run file ending in .h5"));
  }
  absl::StatusOr<RunReader> reader = RunReader::Open(run_path);
  if (!reader.ok()) return reader.status();
  DrumSweepMember member;
  absl::StatusOr<std::map<std::string, double>> results = reader->ReadResults();
  if (!results.ok()) return results.status();
  member.scalars = *std::move(results);
  member.seed = reader->metadata().seed;
  if (const std::string& config_text = reader->metadata().config_text; !config_text.empty()) {
    absl::StatusOr<proto::Study> study = ParseStudy(config_text, run_path + " /metadata config");
    if (!study.ok()) return study.status();
    member.wall_friction = DrumWallFriction(*study);
  }
  if (!member.scalars.count("paper_speed_deg_per_s")) {
    return absl::InvalidArgumentError(absl::StrCat(
        run_path, ": /results lacks paper_speed_deg_per_s (not a rotating_drum run?)"));
  }
  const std::string& stem_path = *stem;
  const size_t slash = stem_path.find_last_of('/');
  member.label = slash == std::string::npos ? stem_path : stem_path.substr(slash + 1);
  member.case_label = DrumSweepCaseLabel(member.label);
  const std::string profiles_path = stem_path + ".profiles.csv";
  std::ifstream file(profiles_path);
  if (!file) {
    return absl::NotFoundError(absl::StrCat("sweep member '", run_path, "': no profile table '",
                                            profiles_path, "' beside it"));
  }
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  absl::StatusOr<std::vector<DrumProfileRow>> profile = ParseDrumProfiles(text, profiles_path);
  if (!profile.ok()) return profile.status();
  member.profile = *std::move(profile);
  return member;
}

absl::StatusOr<DrumSweepAnalysis> AnalyseDrumSweep(const std::vector<DrumSweepMember>& members) {
  if (members.empty()) return absl::InvalidArgumentError("drum sweep: no members");
  std::set<std::string> labels;
  for (const DrumSweepMember& member : members) {
    if (!labels.insert(member.label).second) {
      return absl::InvalidArgumentError(
          absl::StrCat("drum sweep: member '", member.label, "' given twice"));
    }
    if (!Scalar(member, "paper_speed_deg_per_s").has_value()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "drum sweep: member '", member.label, "' lacks the scalar paper_speed_deg_per_s"));
    }
  }
  DrumSweepAnalysis out;
  std::map<std::string, double>& s = out.scalars;
  s["sweep_members"] = static_cast<double>(members.size());

  // The members table ends with the run's steady-creep scalars, copied as they are.
  std::vector<std::string> steady_creep_columns;
  for (const SteadyCreepKeys& keys : {kSteadyCreepFromZth, kSteadyCreepFromZ2}) {
    steady_creep_columns.insert(steady_creep_columns.end(),
                                {keys.deformation_at_start, keys.thickness_own_clock,
                                 keys.thickness_paper_clock});
  }
  std::vector<std::string> member_columns = {
      "member", "case", "paper_speed_deg_per_s", "drum_speed_deg_per_s", "froude_number",
      "surface_angle_deg", "z_surf_diameters", "z_2_diameters", "z_th_diameters",
      "z_3_diameters", "h_f_diameters", "inertial_number_at_zth", "inertial_number_at_z2",
      "delta_theta_plateau_deg",
      "stationary", "mu_i_points", "creep_points", "creep_mu_per_delta_theta_deg"};
  member_columns.insert(member_columns.end(), steady_creep_columns.begin(),
                        steady_creep_columns.end());
  member_columns.push_back("wall_friction");
  analysis::Table members_table(std::move(member_columns));
  analysis::Table mu_i_table({"member", "z_over_d", "inertial_number", "friction_ratio"});
  analysis::Table creep_table({"member", "z_over_d", "delta_theta_deg", "friction_ratio"});
  std::vector<double> pooled_i, pooled_mu, creep_delta_theta, creep_mu;
  std::vector<std::optional<double>> creep_slopes;  // per member, from its own creep points
  // Per case: (log10 thesis speed, value) for h_f, z_th and log10 I_th (at z_th and at z_2).
  std::map<std::string, std::vector<std::pair<double, double>>> h_f_by_case, z_th_by_case,
      i_th_by_case, i_z2_by_case;
  std::map<std::string, int> index_of_case;
  // Fields keyed by (case, thesis speed); the index is the field's order of first appearance.
  std::map<std::pair<std::string, double>, int> index_of_field;
  int layered = 0;
  for (size_t m = 0; m < members.size(); ++m) {
    const DrumSweepMember& member = members[m];
    const std::optional<double> z_surf = Scalar(member, "z_surf_diameters");
    const std::optional<double> z_th = Scalar(member, "z_th_diameters");
    const std::optional<double> z_3 = Scalar(member, "z_3_diameters");
    const bool layers = HasLayers(member);
    layered += layers ? 1 : 0;
    int mu_i_points = 0, creep_points = 0;
    std::vector<double> member_creep_delta_theta, member_creep_mu;
    for (const DrumProfileRow& row : member.profile) {
      if (!layers || !row.friction_ratio.has_value()) continue;
      const double z = row.z_over_d;
      if (z_surf.has_value() && z_th.has_value() && z >= *z_surf - kDepthMarginDiameters &&
          z <= *z_th + kDepthMarginDiameters &&
          row.inertial_number.has_value() && *row.inertial_number > 0.0 &&
          *row.inertial_number <= kDiluteInertialNumber) {
        pooled_i.push_back(*row.inertial_number);
        pooled_mu.push_back(*row.friction_ratio);
        mu_i_table.AddRow({static_cast<double>(m), z, row.inertial_number, row.friction_ratio});
        ++mu_i_points;
      }
      if (z_th.has_value() && z_3.has_value() && z > *z_th + kDepthMarginDiameters &&
          z <= *z_3 + kDepthMarginDiameters &&
          row.delta_theta_deg.has_value()) {
        creep_delta_theta.push_back(*row.delta_theta_deg);
        creep_mu.push_back(*row.friction_ratio);
        creep_table.AddRow({static_cast<double>(m), z, row.delta_theta_deg, row.friction_ratio});
        member_creep_delta_theta.push_back(*row.delta_theta_deg);
        member_creep_mu.push_back(*row.friction_ratio);
        ++creep_points;
      }
    }
    std::map<std::string, double> member_fit;
    AddSlope(member_creep_delta_theta, member_creep_mu, "slope", &member_fit);
    creep_slopes.push_back(member_fit.count("slope") ? std::optional<double>(member_fit["slope"])
                                                     : std::nullopt);
    const double speed = *Scalar(member, "paper_speed_deg_per_s");
    const std::optional<double> h_f = Scalar(member, "h_f_diameters");
    const std::optional<double> i_th = Scalar(member, "inertial_number_at_zth");
    const std::optional<double> i_z2 = Scalar(member, "inertial_number_at_z2");
    if (layers && speed > 0.0) {
      if (h_f.has_value()) h_f_by_case[member.case_label].push_back({std::log10(speed), *h_f});
      if (z_th.has_value()) z_th_by_case[member.case_label].push_back({std::log10(speed), *z_th});
      if (i_th.has_value() && *i_th > 0.0) {
        i_th_by_case[member.case_label].push_back({std::log10(speed), std::log10(*i_th)});
      }
      if (i_z2.has_value() && *i_z2 > 0.0) {
        i_z2_by_case[member.case_label].push_back({std::log10(speed), std::log10(*i_z2)});
      }
    }
    const int case_index =
        index_of_case.emplace(member.case_label, static_cast<int>(index_of_case.size()))
            .first->second;
    const auto [field_it, new_field] = index_of_field.emplace(
        std::make_pair(member.case_label, speed), static_cast<int>(index_of_field.size()));
    if (new_field) {
      out.fields.push_back({member.case_label, case_index, speed, {}, {}});
    }
    DrumSweepField& field = out.fields[field_it->second];
    for (int other : field.members) {
      if (member.seed.has_value() && members[other].seed == member.seed) {
        return absl::InvalidArgumentError(absl::StrCat(
            "drum sweep: members '", members[other].label, "' and '", member.label,
            "' are the same flow field (", member.case_label, " at ", speed,
            " deg/s) with the same seed ", *member.seed,
            ": the same run twice would understate the seed spread"));
      }
    }
    field.members.push_back(static_cast<int>(m));
    std::vector<std::optional<double>> row = {
        static_cast<double>(m), static_cast<double>(case_index), speed,
        Scalar(member, "drum_speed_deg_per_s"), Scalar(member, "froude_number"),
        Scalar(member, "surface_angle_deg"), z_surf,
        Scalar(member, "z_2_diameters"), z_th, z_3, h_f, i_th, i_z2,
        Scalar(member, "delta_theta_plateau_deg"), Scalar(member, "stationary"),
        static_cast<double>(mu_i_points), static_cast<double>(creep_points),
        creep_slopes.back()};
    for (const std::string& name : steady_creep_columns) row.push_back(Scalar(member, name));
    row.push_back(member.wall_friction);
    members_table.AddRow(std::move(row));
  }
  s["members_with_layers"] = layered;
  s["mu_i_points"] = static_cast<double>(pooled_i.size());
  s["creep_points"] = static_cast<double>(creep_mu.size());

  AddMuIFitScalars(pooled_i, pooled_mu, &s);
  if (!pooled_i.empty()) {
    double i_min = pooled_i.front(), i_max = pooled_i.front();
    for (double i : pooled_i) {
      i_min = std::min(i_min, i);
      i_max = std::max(i_max, i);
    }
    s["mu_i_points_min_inertial_number"] = i_min;
    s["mu_i_points_max_inertial_number"] = i_max;
  }

  const size_t creep_before = s.size();
  AddSlope(creep_delta_theta, creep_mu, "creep_mu_per_delta_theta_deg", &s);
  s["creep_fit_found"] = s.size() > creep_before ? 1.0 : 0.0;
  if (const std::optional<double> r = Correlation(creep_delta_theta, creep_mu); r.has_value())
    s["creep_mu_delta_theta_correlation"] = *r;

  // Against speed: one slope per case and per decade of the thesis speed. Scalar names carry
  // the case's index in order of first appearance (HDF5 names stay short and fixed); the members
  // table maps members to cases.
  for (const auto& [label, index] : index_of_case) {
    for (const auto& [by_case, name] :
         {std::pair<const decltype(h_f_by_case)*, const char*>{&h_f_by_case,
                                                              "h_f_diameters_per_speed_decade"},
          {&z_th_by_case, "z_th_diameters_per_speed_decade"},
          {&i_th_by_case, "log10_i_th_per_speed_decade"},
          {&i_z2_by_case, "log10_i_z2_per_speed_decade"}}) {
      std::vector<double> x, y;
      const auto it = by_case->find(label);
      if (it == by_case->end()) continue;
      for (const auto& [log_speed, value] : it->second) {
        x.push_back(log_speed);
        y.push_back(value);
      }
      AddSlope(x, y, absl::StrCat("case", index, "_", name), &s);
    }
  }
  AddFieldSpreads(members, creep_slopes, &out);
  AddFrictionSeries(members, &out);
  out.case_labels.resize(index_of_case.size());
  for (const auto& [label, index] : index_of_case) out.case_labels[index] = label;
  out.members_csv = members_table.ToCsv();
  out.mu_i_points_csv = mu_i_table.ToCsv();
  out.creep_points_csv = creep_table.ToCsv();
  return out;
}

}  // namespace granular
