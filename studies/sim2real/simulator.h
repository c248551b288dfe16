// simulator.h -- runs a diagnosis model (Sim2RealModel: a study config per condition and one
// extractor) with an effect applied, and caches every run's recorded frames by config hash so the
// blind suite's truth data, the baselines and the sensitivities are simulated once.
//
// Cache: <cache_dir>/<16 hex digits of FNV-1a-64 of the effective Study text>.run, a text file
// holding every recorded frame (x y z r fixed vx vy vz; a collapse records only its final state,
// a drum its sampling window), d̄, Δt, steps and particle-steps (version 2; version 1 files, the
// final state without velocities, are still read). Extraction runs on the cached frames, so a
// new set of measured observables reuses old runs.
#ifndef STUDIES_SIM2REAL_SIMULATOR_H_
#define STUDIES_SIM2REAL_SIMULATOR_H_

#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "proto/sim2real.pb.h"
#include "proto/study.pb.h"
#include "studies/sim2real/effects.h"
#include "studies/sim2real/extractors.h"

namespace granular::sim2real {

struct Model {
  proto::Sim2RealModel spec;
  std::string path;
  std::map<std::string, proto::Study> conditions;  // label -> study
  std::map<std::string, std::string> base_dirs;    // label -> dir of the study config
  Extractor extractor;
  int baseline_seeds = 4;
  int design_seeds = 2;
  uint64_t first_seed = 1;
};

// `path` is a Sim2RealModel text proto, or a plain Study config: then one condition labelled
// `single_condition_label` read by `extractor_override` (required for a plain Study). A
// non-empty `extractor_override` replaces the model's extractor.
absl::StatusOr<Model> LoadModel(const std::string& path, const std::string& extractor_override = "",
                                const std::string& single_condition_label = "default");

struct SimulatorOptions {
  std::string cache_dir;  // empty = no cache
  int threads = 1;
  bool verbose = true;    // one line per run on stderr
};

struct EffectSetting {
  const EffectDefinition* effect = nullptr;  // nullptr = baseline
  std::vector<double> values;
};

class Simulator {
 public:
  Simulator(const Model& model, SimulatorOptions options) : model_(model), options_(options) {}

  // The model study of `condition` with `setting` applied and `seed`.
  absl::StatusOr<proto::Study> Configure(const std::string& condition, const EffectSetting& setting,
                                         uint64_t seed) const;
  // Runs (or reads from the cache) and extracts `requests`.
  absl::StatusOr<std::vector<double>> Run(const std::string& condition, const EffectSetting& setting,
                                          uint64_t seed, const std::vector<ObservableRequest>& requests);

  const proto::CostSummary& cost() const { return cost_; }
  const Model& model() const { return model_; }

 private:
  const Model& model_;
  SimulatorOptions options_;
  proto::CostSummary cost_;
};

uint64_t Fnv1a64(const std::string& text);

}  // namespace granular::sim2real

#endif  // STUDIES_SIM2REAL_SIMULATOR_H_
