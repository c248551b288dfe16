// `bazel run //studies/sim2real:diagnose -- --measurements=<csv> --model=<model or study config>`
// Diagnoses the gap between a model and measurements (studies/sim2real/README.md).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_cat.h"
#include "google/protobuf/text_format.h"
#include "studies/sim2real/diagnosis.h"
#include "studies/sim2real/report.h"

ABSL_FLAG(std::string, measurements, "", "Measurement CSV (sidecar <stem>.sidecar.pbtxt beside it).");
ABSL_FLAG(std::string, model, "", "Sim2RealModel text proto, or a Study config (then --extractor).");
ABSL_FLAG(std::string, extractor, "", "Observable extractor (overrides the model's).");
ABSL_FLAG(std::string, condition, "default", "Condition label of a plain Study --model.");
ABSL_FLAG(std::string, cache_dir, "", "Run cache. Default: <workspace>/out/sim2real/cache.");
ABSL_FLAG(int, threads, 1, "OpenMP threads per run.");
ABSL_FLAG(std::string, result, "", "Write the DiagnosisResult text proto here.");
ABSL_FLAG(std::string, plot_dir, "", "Write residuals.csv and one PNG per observable here.");
ABSL_FLAG(bool, verify, true, "Validation 'after' from verification runs (else the surrogate).");
ABSL_FLAG(bool, list_effects, false, "Print the effect library (EffectLibrary text proto) and exit.");
ABSL_FLAG(bool, quiet, false, "No per-run lines on stderr.");

namespace {

std::string Resolve(const std::string& path) {
  if (path.empty() || path[0] == '/') return path;
  const char* cwd = std::getenv("BUILD_WORKING_DIRECTORY");
  return cwd ? absl::StrCat(cwd, "/", path) : path;
}

int Fail(const absl::Status& status) {
  std::fprintf(stderr, "error: %s\n", std::string(status.message()).c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "diagnose --measurements=<csv> --model=<model.pbtxt|study.pbtxt> [--result=...] [--plot_dir=...]");
  absl::ParseCommandLine(argc, argv);
  using namespace granular::sim2real;
  if (absl::GetFlag(FLAGS_list_effects)) {
    std::string text;
    google::protobuf::TextFormat::PrintToString(EffectRegistry::Global().Library(), &text);
    std::printf("%s", text.c_str());
    return 0;
  }
  if (absl::GetFlag(FLAGS_measurements).empty() || absl::GetFlag(FLAGS_model).empty()) {
    return Fail(absl::InvalidArgumentError("--measurements and --model are required"));
  }
  auto measurements = LoadMeasurements(Resolve(absl::GetFlag(FLAGS_measurements)));
  if (!measurements.ok()) return Fail(measurements.status());
  auto model = LoadModel(Resolve(absl::GetFlag(FLAGS_model)), absl::GetFlag(FLAGS_extractor),
                         absl::GetFlag(FLAGS_condition));
  if (!model.ok()) return Fail(model.status());
  SimulatorOptions sim_options;
  sim_options.cache_dir = absl::GetFlag(FLAGS_cache_dir);
  if (sim_options.cache_dir.empty()) {
    const char* workspace = std::getenv("BUILD_WORKSPACE_DIRECTORY");
    sim_options.cache_dir = absl::StrCat(workspace ? workspace : ".", "/out/sim2real/cache");
  }
  sim_options.cache_dir = Resolve(sim_options.cache_dir);
  sim_options.threads = absl::GetFlag(FLAGS_threads);
  sim_options.verbose = !absl::GetFlag(FLAGS_quiet);
  Simulator simulator(*model, sim_options);
  DiagnosisOptions options;
  options.verify = absl::GetFlag(FLAGS_verify);
  auto result = Diagnose(*measurements, simulator, options);
  if (!result.ok()) return Fail(result.status());
  result->set_measurements(absl::GetFlag(FLAGS_measurements));
  const auto& sidecar = measurements->sidecar;
  std::printf("measurements: %s (%s)\n  citation: %s\nmodel: %s (extractor %s)\n\n",
              absl::GetFlag(FLAGS_measurements).c_str(), sidecar.source().c_str(),
              sidecar.citation().c_str(), model->path.c_str(), model->spec.extractor().c_str());
  std::printf("%s", FormatReport(*result).c_str());
  if (!absl::GetFlag(FLAGS_result).empty()) {
    std::string text;
    google::protobuf::TextFormat::PrintToString(*result, &text);
    if (auto s = WriteText(Resolve(absl::GetFlag(FLAGS_result)), text); !s.ok()) return Fail(s);
  }
  if (!absl::GetFlag(FLAGS_plot_dir).empty()) {
    const std::string dir = Resolve(absl::GetFlag(FLAGS_plot_dir));
    std::system(absl::StrCat("mkdir -p '", dir, "'").c_str());
    const std::string csv = dir + "/residuals.csv";
    if (auto s = WriteText(csv, ResidualCsv(*result)); !s.ok()) return Fail(s);
    const char* src = std::getenv("BUILD_WORKSPACE_DIRECTORY");
    const std::string script = absl::StrCat(src ? src : ".", "/studies/sim2real/plot_residuals.py");
    if (std::system(absl::StrCat("/usr/bin/python3 '", script, "' '", csv, "' '", dir, "'").c_str()) != 0) {
      std::fprintf(stderr, "warning: plotting failed (needs /usr/bin/python3 with matplotlib)\n");
    }
  }
  return 0;
}
