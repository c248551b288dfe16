// The blind suite (studies/sim2real/README.md, "Blind verification").
//
//   bazel run //studies/sim2real:blind -- --generate   writes blind/*.csv, their sidecars,
//                                                      blind/suite.pbtxt and blind/answer_key.pbtxt
//   bazel run //studies/sim2real:blind                 diagnoses every case from its measurements
//                                                      and model only, then scores with the key
//
// Truth data: the case's model with one effect at a value drawn from the effect's prior (or no
// effect: a null case), run at seeds the diagnosis never uses, averaged, plus Gaussian noise;
// the declared uncertainty is sqrt(σ_noise² + s²/runs), s the baseline seed-to-seed sd. Only the
// scorer opens the answer key: Diagnose() sees the measurement set and the model.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "google/protobuf/text_format.h"
#include "granular/common/rng.h"
#include "granular/io/directories.h"
#include "studies/sim2real/diagnosis.h"
#include "studies/sim2real/report.h"

ABSL_FLAG(bool, generate, false, "Generate the blind cases (truth runs) instead of scoring.");
ABSL_FLAG(std::string, cases, "", "Comma-separated case names to score (default: all).");
ABSL_FLAG(std::string, cache_dir, "", "Run cache. Default: <workspace>/out/sim2real/cache.");
ABSL_FLAG(int, threads, 1, "OpenMP threads per run.");
ABSL_FLAG(bool, verbose, false, "Per-run lines and each case's full report.");
ABSL_FLAG(std::string, report_dir, "", "Write each case's report and result here.");
ABSL_FLAG(bool, require_pass, false, "Exit 1 unless every scored case is right (for tests): each "
          "effect case named and its validation gap shrunk by >= 70 %, each null case no gap.");
ABSL_FLAG(std::string, blind_dir, "",
          "Where --generate writes the cases and the scorer reads them. Default: the checked-in "
          "studies/sim2real/blind (a test generates its own truths into TEST_TMPDIR).");

namespace granular::sim2real {
namespace {

constexpr const char* kBlindDir = "studies/sim2real/blind";
constexpr int kTruthRuns = 2;
constexpr uint64_t kTruthFirstSeed = 1001;    // the diagnosis uses seeds from 1
constexpr double kNoiseFractionOfSeedSd = 0.5;
constexpr double kSigmaFloorInDiameters = 0.02;  // for rows with no seed scatter (bare floor)
constexpr double kRecoverySigmas = 2.0;
constexpr double kGoalValidationShrink = 0.7;

struct Recipe {
  const char* name;
  const char* model;
  const char* effect;  // "" = null
  uint64_t draw_seed;
};

// Effects whose prior ranges the three geometries can resolve (README: which are not).
constexpr Recipe kRecipes[] = {
    {"slab_a", "studies/sim2real/models/slab_collapse.pbtxt", "rolling_resistance", 11},
    {"slab_b", "studies/sim2real/models/slab_collapse.pbtxt", "side_wall_friction", 12},
    {"slab_c", "studies/sim2real/models/slab_collapse.pbtxt", "base_friction_and_damping", 13},
    {"slab_d", "studies/sim2real/models/slab_collapse.pbtxt", "", 14},
    {"slab_e", "studies/sim2real/models/slab_collapse.pbtxt", "polydispersity", 15},
    {"heap_a", "studies/sim2real/models/heap.pbtxt", "restitution", 21},
    {"heap_b", "studies/sim2real/models/heap.pbtxt", "", 22},
    {"heap_c", "studies/sim2real/models/heap.pbtxt", "rolling_resistance", 23},
    {"heap_d", "studies/sim2real/models/heap.pbtxt", "base_friction_and_damping", 24},
    {"heap_e", "studies/sim2real/models/heap.pbtxt", "particle_friction", 25},
    {"drum_a", "studies/sim2real/models/drum.pbtxt", "side_wall_friction", 31},
    {"drum_b", "studies/sim2real/models/drum.pbtxt", "rolling_resistance", 32},
    {"drum_c", "studies/sim2real/models/drum.pbtxt", "", 33},
};

std::string Workspace() {
  const char* w = std::getenv("BUILD_WORKSPACE_DIRECTORY");
  return w ? w : ".";
}

// Measured rows of a model, by its extractor. The last condition is the validation split, the
// others calibration (a model with two conditions calibrates on the first).
//
// slab_profile: per condition five scalars and the profile h(s) every 3 mm (the ±d̄ windows of
// neighbouring points do not share a bin) from s = 2 mm out to 2 d̄ inside the condition's mean
// baseline run-out `runout[label]` (the pile an experimenter photographs; beyond the toe the
// baseline is bare floor with no seed scatter, and a single stray grain there is not a profile
// measurement). Without `runout` (the first pass, which only needs the scalars) no profile rows.
//
// drum_front: per condition θ_d and v_yw(z) every 2 d̄ from the axis (z = 0) to 10 d̄ deep: the
// calibration's bands are 2 d̄ deep, so rows 2 d̄ apart share no grain; the baseline's flowing
// layer decays with λ_w ≈ 1.5 d̄, so 10 d̄ reaches the bed turning with the drum (v_yw ~ 1e-4
// of the surface speed's 0.07 m/s), where a creeping layer (rolling resistance, wall friction)
// would show. The surface lies ~0.5 d̄ above the axis in every baseline run, so no band is empty.
constexpr double kProfileStep = 0.003;
constexpr double kProfileFirst = 0.002;
constexpr double kProfileInsideRunoutInDiameters = 2.0;
constexpr double kMeanDiameter = 1.125e-3;  // d̄ of every blind model's configs
constexpr int kDrumVelocityRows = 6;        // z = 0, 2, ..., 10 d̄
constexpr double kDrumVelocityStepInDiameters = 2.0;

bool IsDrum(const Model& model) { return model.spec.extractor() == "drum_front"; }

std::vector<Measurement> Layout(const Model& model, const std::map<std::string, double>& runout) {
  std::vector<Measurement> rows;
  const int conditions = model.spec.conditions_size();
  int index = 0;
  for (const auto& c : model.spec.conditions()) {
    const Split split = index++ < conditions - 1 ? Split::kCalibration : Split::kValidation;
    if (IsDrum(model)) {
      Measurement angle;
      angle.observable = "theta_d_deg";
      angle.condition = c.label();
      angle.split = split;
      rows.push_back(angle);
      for (int k = 0; k < kDrumVelocityRows; ++k) {
        Measurement m;
        m.observable = "front_velocity_m_per_s";
        m.condition = c.label();
        m.has_coordinate = true;
        m.coordinate = k * kDrumVelocityStepInDiameters * kMeanDiameter;
        m.split = split;
        rows.push_back(m);
      }
      continue;
    }
    for (const char* name : {"angle_of_repose_deg", "pile_height_m", "runout_m",
                             "center_of_mass_height_m", "center_of_mass_distance_m"}) {
      Measurement m;
      m.observable = name;
      m.condition = c.label();
      m.split = split;
      rows.push_back(m);
    }
    const auto it = runout.find(c.label());
    if (it == runout.end()) continue;
    const double last = it->second - kProfileInsideRunoutInDiameters * kMeanDiameter;
    for (double s = kProfileFirst; s <= last + 1e-9; s += kProfileStep) {
      Measurement m;
      m.observable = "profile_height_m";
      m.condition = c.label();
      m.has_coordinate = true;
      m.coordinate = s;
      m.split = split;
      rows.push_back(m);
    }
  }
  return rows;
}

// Smallest seed sd a row's uncertainty is built on, for rows with no seed scatter (the bare
// floor beyond a pile's toe, the bed turning rigidly with a drum): an instrument's resolution.
// Angles 0.05°; lengths 0.02 d̄; velocities 1e-3 sqrt(g d̄) ≈ 1e-4 m/s (a camera resolving
// 0.02 d̄ between frames 0.2 s apart).
double SigmaFloor(const std::string& observable) {
  if (absl::EndsWith(observable, "_deg")) return 0.05;
  if (absl::EndsWith(observable, "_m_per_s")) return 1e-3 * std::sqrt(9.81 * kMeanDiameter);
  return kSigmaFloorInDiameters * kMeanDiameter;
}

absl::StatusOr<std::vector<std::vector<double>>> RunAll(Simulator& sim,
                                                        const std::vector<Measurement>& rows,
                                                        const EffectSetting& setting,
                                                        uint64_t first_seed, int seeds) {
  std::vector<std::vector<double>> out(seeds, std::vector<double>(rows.size()));
  std::map<std::string, std::vector<int>> by_condition;
  for (size_t i = 0; i < rows.size(); ++i) by_condition[rows[i].condition].push_back(i);
  for (int k = 0; k < seeds; ++k) {
    for (const auto& [condition, idx] : by_condition) {
      std::vector<ObservableRequest> requests;
      for (int i : idx) requests.push_back({rows[i].observable, rows[i].has_coordinate, rows[i].coordinate});
      auto v = sim.Run(condition, setting, first_seed + k, requests);
      if (!v.ok()) return v.status();
      for (size_t j = 0; j < idx.size(); ++j) out[k][idx[j]] = (*v)[j];
    }
  }
  return out;
}

std::string Sidecar(const std::string& name, const std::string& model, bool drum) {
  const std::string header = absl::StrCat(
      "name: \"", name, "\"\n",
      "citation: \"synthetic blind case generated by //studies/sim2real:blind --generate\"\n",
      "source: \"granular DEM truth model (effect and value in answer_key.pbtxt, scorer only)\"\n",
      "description: \"model ", model, "; the last condition = validation, the others calibration\"\n");
  if (drum) {
    return header +
           "observables { name: \"theta_d_deg\" unit: \"deg\" description: \"dynamic angle from the front-glass image (thesis App. C.2)\" }\n"
           "observables { name: \"front_velocity_m_per_s\" unit: \"m/s\" coordinate_unit: \"m\" description: \"downstream velocity v_yw within 2 d of the front glass at depth z below the drum axis, in the frame turning with the drum\" }\n";
  }
  return header +
         "observables { name: \"angle_of_repose_deg\" unit: \"deg\" description: \"flank angle, 20-80% of the height\" }\n"
         "observables { name: \"pile_height_m\" unit: \"m\" }\n"
         "observables { name: \"runout_m\" unit: \"m\" description: \"98th percentile of s + r\" }\n"
         "observables { name: \"center_of_mass_height_m\" unit: \"m\" }\n"
         "observables { name: \"center_of_mass_distance_m\" unit: \"m\" }\n"
         "observables { name: \"profile_height_m\" unit: \"m\" coordinate_unit: \"m\" description: \"surface height at distance s from the back wall/axis\" }\n";
}

// Directory of the cases for writing (generate) and reading (score).
std::string BlindDirForWriting() {
  const std::string dir = absl::GetFlag(FLAGS_blind_dir);
  return dir.empty() ? absl::StrCat(Workspace(), "/", kBlindDir) : dir;
}
std::string BlindDirForReading() {
  const std::string dir = absl::GetFlag(FLAGS_blind_dir);
  return dir.empty() ? kBlindDir : dir;
}

std::set<std::string> WantedCases() {
  std::set<std::string> wanted;
  for (absl::string_view c : absl::StrSplit(absl::GetFlag(FLAGS_cases), ',', absl::SkipEmpty()))
    wanted.insert(std::string(c));
  return wanted;
}

absl::Status Generate(const SimulatorOptions& sim_options) {
  proto::BlindSuite suite;
  proto::BlindAnswerKey key;
  const std::set<std::string> wanted = WantedCases();
  if (!wanted.empty() && absl::GetFlag(FLAGS_blind_dir).empty()) {
    return absl::InvalidArgumentError(
        "--generate --cases would drop the other cases from the checked-in suite; give --blind_dir");
  }
  const std::string out_dir = BlindDirForWriting();
  if (auto s = MakeDirectories(out_dir); !s.ok()) return s;
  for (const Recipe& recipe : kRecipes) {
    if (!wanted.empty() && wanted.count(recipe.name) == 0) continue;
    auto model = LoadModel(recipe.model);
    if (!model.ok()) return model.status();
    Simulator sim(*model, sim_options);
    // The profile positions follow the baseline's pile (the model, never the truth): its mean
    // run-out per condition, from the same baseline runs (cached) as the rows below.
    std::map<std::string, double> runout;
    {
      const std::vector<Measurement> scalars = Layout(*model, {});
      auto first = RunAll(sim, scalars, {}, model->first_seed, model->baseline_seeds);
      if (!first.ok()) return first.status();
      for (size_t i = 0; i < scalars.size(); ++i) {
        if (scalars[i].observable != "runout_m") continue;
        double mean = 0.0;
        for (const auto& r : *first) mean += r[i] / first->size();
        runout[scalars[i].condition] = mean;
      }
    }
    std::vector<Measurement> rows = Layout(*model, runout);
    auto baseline = RunAll(sim, rows, {}, model->first_seed, model->baseline_seeds);
    if (!baseline.ok()) return baseline.status();
    EffectSetting setting;
    Rng rng(recipe.draw_seed);
    proto::BlindAnswer* answer = key.add_answers();
    answer->set_name(recipe.name);
    answer->set_model(recipe.model);
    answer->set_effect(recipe.effect);
    if (*recipe.effect) {
      setting.effect = EffectRegistry::Global().Find(recipe.effect);
      if (setting.effect == nullptr) return absl::NotFoundError(recipe.effect);
      for (const EffectParameter& p : setting.effect->parameters) {
        setting.values.push_back(rng.Uniform(p.PresentMin(), p.PresentMax()));
        answer->add_parameters(setting.values.back());
      }
    }
    answer->set_truth_seed(kTruthFirstSeed);
    answer->set_truth_runs(kTruthRuns);
    answer->set_noise_fraction_of_seed_sd(kNoiseFractionOfSeedSd);
    auto truth = RunAll(sim, rows, setting, kTruthFirstSeed, kTruthRuns);
    if (!truth.ok()) return truth.status();
    for (size_t i = 0; i < rows.size(); ++i) {
      double mean = 0, sd = 0, t = 0;
      for (const auto& r : *baseline) mean += r[i] / baseline->size();
      for (const auto& r : *baseline) sd += (r[i] - mean) * (r[i] - mean);
      sd = std::sqrt(sd / (baseline->size() - 1));
      for (const auto& r : *truth) t += r[i] / truth->size();
      sd = std::max(sd, SigmaFloor(rows[i].observable));
      const double noise = kNoiseFractionOfSeedSd * sd;
      rows[i].value = t + noise * rng.Normal();
      rows[i].uncertainty = std::sqrt(noise * noise + sd * sd / kTruthRuns);
    }
    const std::string stem = absl::StrCat(BlindDirForReading(), "/", recipe.name);
    const std::string out_stem = absl::StrCat(out_dir, "/", recipe.name);
    if (auto s = WriteText(absl::StrCat(out_stem, ".csv"),
                           absl::StrCat("# blind case ", recipe.name, " (generated; do not edit)\n",
                                        FormatMeasurementCsv(rows)));
        !s.ok())
      return s;
    if (auto s = WriteText(absl::StrCat(out_stem, ".sidecar.pbtxt"),
                           Sidecar(recipe.name, recipe.model, IsDrum(*model)));
        !s.ok())
      return s;
    proto::BlindCase* c = suite.add_cases();
    c->set_name(recipe.name);
    c->set_model(recipe.model);
    c->set_measurements(stem + ".csv");
    std::fprintf(stderr, "generated %s\n", recipe.name);
  }
  std::string text;
  google::protobuf::TextFormat::PrintToString(suite, &text);
  if (auto s = WriteText(absl::StrCat(out_dir, "/suite.pbtxt"),
                         "# Blind cases: model + measurements only. Answers: answer_key.pbtxt (scorer only).\n" + text);
      !s.ok())
    return s;
  google::protobuf::TextFormat::PrintToString(key, &text);
  return WriteText(absl::StrCat(out_dir, "/answer_key.pbtxt"),
                   "# Answer key of the blind suite: read only by the scorer.\n" + text);
}

template <typename Message>
absl::StatusOr<Message> ReadProto(const std::string& path) {
  std::ifstream in(path);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read ", path));
  std::stringstream buffer;
  buffer << in.rdbuf();
  Message m;
  if (!google::protobuf::TextFormat::ParseFromString(buffer.str(), &m))
    return absl::InvalidArgumentError(absl::StrCat(path, ": parse error"));
  return m;
}

absl::StatusOr<int> Score(const SimulatorOptions& sim_options) {
  auto suite = ReadProto<proto::BlindSuite>(absl::StrCat(BlindDirForReading(), "/suite.pbtxt"));
  if (!suite.ok()) return suite.status();
  const std::set<std::string> wanted = WantedCases();
  // Diagnose every case first; the key is opened only afterwards.
  std::vector<std::pair<proto::BlindCase, proto::DiagnosisResult>> results;
  proto::CostSummary total;
  for (const proto::BlindCase& c : suite->cases()) {
    if (!wanted.empty() && wanted.count(c.name()) == 0) continue;
    auto measurements = LoadMeasurements(c.measurements());
    if (!measurements.ok()) return measurements.status();
    auto model = LoadModel(c.model());
    if (!model.ok()) return model.status();
    Simulator sim(*model, sim_options);
    auto result = Diagnose(*measurements, sim);
    if (!result.ok()) return result.status();
    result->set_measurements(c.measurements());
    if (absl::GetFlag(FLAGS_verbose)) std::printf("---- %s\n%s\n", c.name().c_str(), FormatReport(*result).c_str());
    if (!absl::GetFlag(FLAGS_report_dir).empty()) {
      std::string text;
      google::protobuf::TextFormat::PrintToString(*result, &text);
      (void)WriteText(absl::StrCat(absl::GetFlag(FLAGS_report_dir), "/", c.name(), ".result.pbtxt"), text);
      (void)WriteText(absl::StrCat(absl::GetFlag(FLAGS_report_dir), "/", c.name(), ".txt"), FormatReport(*result));
    }
    const auto& k = result->cost();
    total.set_runs_simulated(total.runs_simulated() + k.runs_simulated());
    total.set_runs_from_cache(total.runs_from_cache() + k.runs_from_cache());
    total.set_particle_steps_simulated(total.particle_steps_simulated() + k.particle_steps_simulated());
    total.set_particle_steps_total(total.particle_steps_total() + k.particle_steps_total());
    total.set_wall_seconds(total.wall_seconds() + k.wall_seconds());
    results.emplace_back(c, *result);
  }
  auto key = ReadProto<proto::BlindAnswerKey>(absl::StrCat(BlindDirForReading(), "/answer_key.pbtxt"));
  if (!key.ok()) return key.status();
  std::map<std::string, proto::BlindAnswer> answers;
  for (const auto& a : key->answers()) answers[a.name()] = a;
  int top1 = 0, effect_cases = 0, null_ok = 0, null_cases = 0, recovered = 0;
  double min_shrink = 1e300;
  bool all_right = true;
  std::printf("%-8s %-26s %-26s %-44s %-9s %8s %8s\n", "case", "truth", "named", "parameters (truth | fit ± s)",
              "recovered", "val_ratio", "shrink");
  for (const auto& [c, r] : results) {
    const proto::BlindAnswer& a = answers.at(c.name());
    std::string named = r.verdict() == proto::DiagnosisResult::ONE_EFFECT ? r.verdict_effect()
                        : r.verdict() == proto::DiagnosisResult::NO_SIGNIFICANT_GAP ? "no significant gap"
                                                                                    : "not explained";
    std::string params = "-", rec = "-";
    if (a.effect().empty()) {
      ++null_cases;
      const bool ok = r.verdict() == proto::DiagnosisResult::NO_SIGNIFICANT_GAP;
      null_ok += ok;
      all_right &= ok;
    } else {
      ++effect_cases;
      const bool ok = r.verdict() == proto::DiagnosisResult::ONE_EFFECT && r.verdict_effect() == a.effect();
      top1 += ok;
      all_right &= ok;
      if (ok) {
        // The goal: a correctly named case also shrinks the validation gap by >= 70 %.
        all_right &= r.validation_shrink() >= kGoalValidationShrink;
        min_shrink = std::min(min_shrink, r.validation_shrink());
        for (const auto& cand : r.candidates()) {
          if (cand.effect() != a.effect()) continue;
          bool within = true;
          params.clear();
          for (int j = 0; j < a.parameters_size(); ++j) {
            within &= std::abs(cand.parameters(j) - a.parameters(j)) <= kRecoverySigmas * cand.parameter_sigmas(j);
            absl::StrAppend(&params, absl::StrFormat("%s%.3g|%.3g±%.2g", j ? " " : "", a.parameters(j),
                                                     cand.parameters(j), cand.parameter_sigmas(j)));
          }
          recovered += within;
          rec = within ? "yes" : "no";
        }
      }
    }
    std::printf("%-8s %-26s %-26s %-44s %-9s %8.3f %7.1f%%\n", c.name().c_str(),
                a.effect().empty() ? "(null)" : a.effect().c_str(), named.c_str(), params.c_str(),
                rec.c_str(), r.validation_chi_squared_ratio(), 100.0 * r.validation_shrink());
  }
  std::printf("parameters recovered within %.0f reported sd: %d/%d correctly named\n", kRecoverySigmas,
              recovered, top1);
  std::printf("cost: %d runs simulated (%.3g particle-steps, %.0f s), %d from cache; %.3g particle-steps behind the results\n",
              total.runs_simulated(), static_cast<double>(total.particle_steps_simulated()), total.wall_seconds(),
              total.runs_from_cache(), static_cast<double>(total.particle_steps_total()));
  std::printf("blind top1=%d/%d null_ok=%d/%d min_validation_shrink=%.3f\n", top1, effect_cases,
              null_ok, null_cases, min_shrink > 1e299 ? 0.0 : min_shrink);
  return all_right ? 0 : 1;
}

}  // namespace
}  // namespace granular::sim2real

int main(int argc, char** argv) {
  absl::ParseCommandLine(argc, argv);
  using namespace granular::sim2real;
  SimulatorOptions options;
  options.cache_dir = absl::GetFlag(FLAGS_cache_dir);
  if (options.cache_dir.empty()) {
    const char* tmp = std::getenv("TEST_TMPDIR");
    options.cache_dir = tmp ? absl::StrCat(tmp, "/cache") : absl::StrCat(Workspace(), "/out/sim2real/cache");
  }
  options.threads = absl::GetFlag(FLAGS_threads);
  options.verbose = absl::GetFlag(FLAGS_verbose);
  if (absl::GetFlag(FLAGS_generate)) {
    const absl::Status s = Generate(options);
    if (!s.ok()) {
      std::fprintf(stderr, "error: %s\n", std::string(s.message()).c_str());
      return 1;
    }
    return 0;
  }
  auto rc = Score(options);
  if (!rc.ok()) {
    std::fprintf(stderr, "error: %s\n", std::string(rc.status().message()).c_str());
    return 1;
  }
  return absl::GetFlag(FLAGS_require_pass) ? *rc : 0;
}
