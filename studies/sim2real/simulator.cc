#include "studies/sim2real/simulator.h"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "google/protobuf/text_format.h"
#include "granular/common/status_macros.h"
#include "granular/io/atomic_file.h"
#include "granular/io/directories.h"
#include "granular/sim/study_config.h"
#include "granular/sim/study_runner.h"

namespace granular::sim2real {
namespace {

std::string DirectoryOf(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

absl::StatusOr<std::string> ReadText(const std::string& path) {
  std::ifstream file(path);
  if (!file) return absl::NotFoundError(absl::StrCat("cannot read '", path, "'"));
  std::stringstream buffer;
  buffer << file.rdbuf();
  return buffer.str();
}

// Version 1 held the final particle state only (positions, radii, fixed flags): enough for the
// collapse studies, which measure the pile at rest. Version 2 holds every recorded frame with
// velocities and the time step, because a drum's observables are averages over a sampling window
// of moving grains. Version 1 files are still read (the collapse runs cached before version 2);
// only version 2 is written.
constexpr const char* kCacheMagicV1 = "granular-sim2real-run 1";
constexpr const char* kCacheMagicV2 = "granular-sim2real-run 2";

bool ReadFrame(std::istream& in, int64_t count, bool with_velocities, Snapshot* snapshot) {
  ParticleFrame& p = snapshot->particles;
  for (int64_t i = 0; i < count; ++i) {
    double x, y, z, r, vx = 0.0, vy = 0.0, vz = 0.0;
    int fixed;
    in >> x >> y >> z >> r >> fixed;
    if (with_velocities) in >> vx >> vy >> vz;
    if (!in) return false;
    p.ids.push_back(i);
    p.positions.emplace_back(x, y, z);
    p.radii.push_back(r);
    p.is_fixed.push_back(static_cast<uint8_t>(fixed));
    if (with_velocities) p.velocities.emplace_back(vx, vy, vz);
  }
  return true;
}

bool ReadCache(const std::string& path, RunRecord* record) {
  std::ifstream in(path);
  if (!in) return false;
  std::string magic;
  std::getline(in, magic);
  std::string key;
  if (magic == kCacheMagicV1) {
    int64_t count = 0;
    double time = 0.0;
    in >> key >> record->info.mean_diameter >> key >> record->steps >> key >>
        record->particle_steps >> key >> record->wall_seconds >> key >> time >> key >> count;
    if (!in || count <= 0) return false;
    Snapshot snapshot;
    snapshot.time = time;
    if (!ReadFrame(in, count, false, &snapshot)) return false;
    record->frames = FrameStore();
    return record->frames.Append(std::move(snapshot)).ok();
  }
  if (magic != kCacheMagicV2) return false;
  int64_t frames = 0;
  in >> key >> record->info.mean_diameter >> key >> record->info.time_step >> key >>
      record->steps >> key >> record->particle_steps >> key >> record->wall_seconds >> key >> frames;
  if (!in || frames <= 0) return false;
  record->frames = FrameStore();
  for (int64_t f = 0; f < frames; ++f) {
    Snapshot snapshot;
    int64_t count = 0;
    in >> key >> snapshot.time >> key >> count;
    if (!in || key != "particles" || count <= 0) return false;
    if (!ReadFrame(in, count, true, &snapshot)) return false;
    if (!record->frames.Append(std::move(snapshot)).ok()) return false;
  }
  return true;
}

absl::Status WriteCache(const std::string& path, const RunRecord& record) {
  std::ostringstream out;
  out << kCacheMagicV2 << "\n";
  out << absl::StrFormat("mean_diameter %.17g\ntime_step %.17g\nsteps %d\nparticle_steps %d\n"
                         "wall_seconds %.6g\nframes %d\n",
                         record.info.mean_diameter, record.info.time_step, record.steps,
                         record.particle_steps, record.wall_seconds, record.frames.size());
  RETURN_IF_ERROR(record.frames.ForEachFrom(0, [&out](const Snapshot& s) {
    const ParticleFrame& p = s.particles;
    out << absl::StrFormat("time %.17g particles %d\n", s.time, p.size());
    for (size_t i = 0; i < p.size(); ++i) {
      const Eigen::Vector3d& x = p.positions[i];
      const Eigen::Vector3d v = p.velocities.empty() ? Eigen::Vector3d::Zero() : p.velocities[i];
      out << absl::StrFormat("%.10e %.10e %.10e %.10e %d %.7e %.7e %.7e\n", x.x(), x.y(), x.z(),
                             p.radii[i], p.is_fixed[i] ? 1 : 0, v.x(), v.y(), v.z());
    }
    return absl::OkStatus();
  }));
  return WriteFileAtomically(path, out.str());
}

}  // namespace

uint64_t Fnv1a64(const std::string& text) {
  uint64_t hash = 1469598103934665603ULL;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ULL;
  }
  return hash;
}

absl::StatusOr<Model> LoadModel(const std::string& path, const std::string& extractor_override,
                                const std::string& single_condition_label) {
  auto text = ReadText(path);
  if (!text.ok()) return text.status();
  Model model;
  model.path = path;
  const std::string dir = DirectoryOf(path);
  google::protobuf::TextFormat::Parser quiet_parser;
  quiet_parser.RecordErrorsTo(nullptr);
  if (quiet_parser.ParseFromString(*text, &model.spec) && model.spec.conditions_size() > 0) {
    for (const auto& c : model.spec.conditions()) {
      std::string config = c.study_config();
      if (!config.empty() && config[0] != '/') config = dir + "/" + config;
      auto study = LoadStudy(config);
      if (!study.ok()) return study.status();
      if (auto s = ValidateStudy(*study); !s.ok()) return s;
      model.conditions[c.label()] = *study;
      model.base_dirs[c.label()] = DirectoryOf(config);
    }
  } else {
    auto study = LoadStudy(path);
    if (!study.ok()) {
      return absl::InvalidArgumentError(absl::StrCat(
          path, ": neither a Sim2RealModel with conditions nor a Study: ", study.status().message()));
    }
    if (extractor_override.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat(path, " is a plain Study config: name its extractor with --extractor"));
    }
    model.spec.set_name(study->name());
    model.conditions[single_condition_label] = *study;
    model.base_dirs[single_condition_label] = dir;
  }
  const std::string extractor_name =
      extractor_override.empty() ? model.spec.extractor() : extractor_override;
  model.spec.set_extractor(extractor_name);
  auto extractor = FindExtractor(extractor_name);
  if (!extractor.ok()) return extractor.status();
  model.extractor = *extractor;
  if (model.spec.baseline_seeds() > 0) model.baseline_seeds = model.spec.baseline_seeds();
  if (model.spec.design_seeds() > 0) model.design_seeds = model.spec.design_seeds();
  if (model.spec.first_seed() > 0) model.first_seed = model.spec.first_seed();
  if (model.baseline_seeds < 2)
    return absl::InvalidArgumentError("baseline_seeds must be >= 2 to measure seed noise");
  return model;
}

absl::StatusOr<proto::Study> Simulator::Configure(const std::string& condition,
                                                  const EffectSetting& setting,
                                                  uint64_t seed) const {
  const auto it = model_.conditions.find(condition);
  if (it == model_.conditions.end()) {
    return absl::NotFoundError(absl::StrCat("condition '", condition, "' is not in model ",
                                            model_.path));
  }
  proto::Study study = it->second;
  if (setting.effect != nullptr) {
    if (auto s = setting.effect->apply(setting.values, &study); !s.ok()) return s;
  }
  study.set_seed(seed);
  study.mutable_output()->set_write_contacts(false);
  if (auto s = ValidateStudy(study); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(
        setting.effect ? setting.effect->name : "baseline", " made an invalid study: ", s.message()));
  }
  return study;
}

absl::StatusOr<std::vector<double>> Simulator::Run(const std::string& condition,
                                                   const EffectSetting& setting, uint64_t seed,
                                                   const std::vector<ObservableRequest>& requests) {
  auto study = Configure(condition, setting, seed);
  if (!study.ok()) return study.status();
  std::string text;
  google::protobuf::TextFormat::Printer printer;
  printer.PrintToString(*study, &text);
  const std::string hash = absl::StrFormat("%016x", Fnv1a64(text));
  const std::string cache_path =
      options_.cache_dir.empty() ? "" : absl::StrCat(options_.cache_dir, "/", hash, ".run");
  RunRecord record;
  const std::string label = absl::StrCat(condition, " ",
                                         setting.effect ? setting.effect->name : "baseline");
  std::string values;
  for (double v : setting.values) absl::StrAppend(&values, values.empty() ? "" : ",", absl::StrFormat("%.4g", v));
  if (!cache_path.empty() && ReadCache(cache_path, &record)) {
    cost_.set_runs_from_cache(cost_.runs_from_cache() + 1);
  } else {
    RunOptions options;
    options.base_dir = model_.base_dirs.at(condition);
    options.threads = options_.threads;
    options.quiet = true;
    const auto start = std::chrono::steady_clock::now();
    auto run = RunStudy(*study, options);
    if (!run.ok()) {
      return absl::Status(run.status().code(), absl::StrCat(label, " (", values, ") seed ", seed,
                                                            ": ", run.status().message()));
    }
    record = std::move(*run);
    record.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    cost_.set_runs_simulated(cost_.runs_simulated() + 1);
    cost_.set_particle_steps_simulated(cost_.particle_steps_simulated() + record.particle_steps);
    cost_.set_wall_seconds(cost_.wall_seconds() + record.wall_seconds);
    if (options_.verbose) {
      std::fprintf(stderr, "  sim %-40s %-18s seed %3llu: %.2e particle-steps, %.1f s\n",
                   label.c_str(), values.c_str(), static_cast<unsigned long long>(seed),
                   static_cast<double>(record.particle_steps), record.wall_seconds);
    }
    if (!cache_path.empty()) {
      if (auto s = MakeDirectories(options_.cache_dir); !s.ok()) return s;
      if (auto s = WriteCache(cache_path, record); !s.ok()) return s;
      // Reload so that a fresh and a cached run are extracted from identical data.
      if (!ReadCache(cache_path, &record)) return absl::DataLossError("cache re-read failed");
    }
  }
  cost_.set_particle_steps_total(cost_.particle_steps_total() + record.particle_steps);
  auto out = model_.extractor(*study, record, requests);
  if (!out.ok()) {
    return absl::Status(out.status().code(), absl::StrCat(label, " (", values, ") seed ", seed,
                                                          ": ", out.status().message()));
  }
  return out;
}

}  // namespace granular::sim2real
