#include "studies/common/study_main.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "google/protobuf/text_format.h"
#include "granular/common/status_macros.h"
#include "granular/io/atomic_file.h"
#include "granular/io/directories.h"
#include "granular/io/hdf5_reader.h"
#include "granular/io/xdmf_sidecar.h"
#include "granular/sim/study_config.h"
#include "granular/sim/study_override.h"
#include "studies/common/golden.h"
#include "studies/common/repeated_flag.h"
#include "studies/common/run_file.h"

ABSL_FLAG(std::string, config, "", "Study config (text proto). Default: the study's ci config.");
ABSL_FLAG(std::string, output_dir, "",
          "Where the HDF5 run file goes. Default: <workspace>/out/<study> under `bazel run`, "
          "else ./out/<study>.");
ABSL_FLAG(int, threads, 0, "OpenMP threads (0 = config or machine default). Output does not "
                           "depend on it.");
ABSL_FLAG(std::string, checkpoint, "",
          "Checkpoint file, written every output.checkpoint_interval_steps steps (on the first "
          "neighbour rebuild after each interval; the trajectory does not depend on either). "
          "The frames are spooled beside it to <checkpoint>.frames, which --restart needs too.");
ABSL_FLAG(bool, restart, false,
          "Continue from --checkpoint. The config (with its --set) must be the one the "
          "checkpoint was written for, except output.path and the duration_s of stages the "
          "checkpoint has not finished: a finished run's sampling is lengthened by restarting "
          "it from its last checkpoint with --set=stages[sample].duration_s=<longer>.");
ABSL_FLAG(std::string, golden, "", "Golden file to compare the observables with; exit 1 if any "
                                   "is out of tolerance.");
ABSL_FLAG(std::string, write_golden, "",
          "Write a golden file from this run's observables (tolerances from --tolerances).");
ABSL_FLAG(std::string, tolerances, "", "Tolerance spec (text ToleranceSpec) for --write_golden.");
ABSL_FLAG(std::string, set, "",
          "Overrides of config fields, path=value separated by commas, applied in order before "
          "validation, e.g. --set=seed=2,contact.default_pair.sliding_friction=0.3,"
          "walls[mantle].rotation.angular_speed_deg_per_s=9,analysis_parameters[key]=1 "
          "(granular/sim/study_override.h). May be given several times: the lists join in "
          "order. \\, is a comma inside a value. The run file keeps the overridden config.");
ABSL_FLAG(bool, quiet, false, "No progress or summary on stderr.");
ABSL_FLAG(bool, validate_only, false, "Validate the config and exit.");
ABSL_FLAG(std::string, reanalyse, "",
          "A finished run file (.h5): run this study's analysis on its frames and time series "
          "instead of simulating, print the results (and check --golden); with --output_dir "
          "write its tables there. Analysis settings from the run's own config unless --config "
          "is given. The run file is not modified.");

namespace granular {
namespace {

std::string DirectoryOf(const std::string& path) {
  const size_t slash = path.rfind('/');
  return slash == std::string::npos ? "." : path.substr(0, slash);
}

// The run file must describe the run that was made, and re-analysis parses it: with overrides
// that is the overridden proto, printed, under a comment naming the file and the overrides.
std::string OverriddenConfigText(const std::string& config_path, const std::string& override_note,
                                 const proto::Study& study) {
  std::string text;
  google::protobuf::TextFormat::PrintToString(study, &text);
  return absl::StrCat("# ", config_path, override_note, "\n", text);
}

absl::StatusOr<StudyResults> ExtractResults(const StudyDefinition& definition,
                                            const proto::Study& study, const RunRecord& record) {
  if (definition.extract_results) return definition.extract_results(study, record);
  StudyResults results;
  ASSIGN_OR_RETURN(results.scalars, definition.extract(study, record));
  return results;
}

absl::Status CheckGoldenFlag(const std::map<std::string, double>& observables) {
  if (absl::GetFlag(FLAGS_golden).empty()) return absl::OkStatus();
  ASSIGN_OR_RETURN(proto::GoldenSet golden, ReadGoldenFile(absl::GetFlag(FLAGS_golden)));
  RETURN_IF_ERROR(CheckGolden(golden, observables));
  std::printf("  golden %s: all %d quantities within tolerance\n",
              absl::GetFlag(FLAGS_golden).c_str(), golden.values_size());
  return absl::OkStatus();
}

// --reanalyse: the study's analysis on a finished run file, nothing simulated and the run
// file untouched. The analysis settings are the run's own unless --config names others.
absl::Status Reanalyse(const StudyDefinition& definition,
                       const std::vector<std::string>& overrides) {
  const std::string run_path = absl::GetFlag(FLAGS_reanalyse);
  for (const auto& [flag, given] : std::vector<std::pair<std::string, bool>>{
           {"--set", !overrides.empty()},
           {"--checkpoint", !absl::GetFlag(FLAGS_checkpoint).empty()},
           {"--restart", absl::GetFlag(FLAGS_restart)},
           {"--write_golden", !absl::GetFlag(FLAGS_write_golden).empty()}}) {
    if (given) {
      return absl::InvalidArgumentError(absl::StrCat(
          "--reanalyse takes no ", flag, ": it re-reads a finished run, it does not make one"));
    }
  }
  ASSIGN_OR_RETURN(RunReader reader, RunReader::Open(run_path));
  ASSIGN_OR_RETURN(const proto::Study study, StudyForRun(reader, absl::GetFlag(FLAGS_config)));
  const std::string output_dir = absl::GetFlag(FLAGS_output_dir);
  const std::string stem = RunFileStem(run_path).value_or(run_path);
  const std::string table_stem =
      absl::StrCat(output_dir, "/", std::filesystem::path(stem).filename().string());
  // Compared as resolved paths, so "dir/", "./dir" or a symlink to it are caught too.
  std::error_code ignored;
  if (!output_dir.empty() &&
      std::filesystem::weakly_canonical(output_dir, ignored) ==
          std::filesystem::weakly_canonical(std::filesystem::path(run_path).parent_path(),
                                            ignored)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--output_dir = '", output_dir, "' is the run file's own directory: its tables would be "
        "overwritten; give another"));
  }
  ASSIGN_OR_RETURN(const RunRecord record, ReadRunRecord(reader, study));
  ASSIGN_OR_RETURN(const StudyResults results, ExtractResults(definition, study, record));
  std::printf("study %s re-analysed from %s (seed %llu, %d frames)\n", study.name().c_str(),
              run_path.c_str(), static_cast<unsigned long long>(reader.metadata().seed),
              reader.frame_count());
  for (const auto& [name, value] : results.scalars) {
    std::printf("  %-40s %.6g\n", name.c_str(), value);
  }
  if (!output_dir.empty()) {
    RETURN_IF_ERROR(MakeDirectories(output_dir));
    for (const auto& [key, text] : results.text_files) {
      const std::string path = absl::StrCat(table_stem, ".", key);
      RETURN_IF_ERROR(WriteFileAtomically(path, text));
      std::printf("  wrote %s\n", path.c_str());
    }
  }
  return CheckGoldenFlag(results.scalars);
}

// Every --set on the command line, joined in order. absl keeps only the last one, which is
// still the one to read when --set came from elsewhere (a --flagfile).
absl::StatusOr<std::vector<std::string>> OverridesGiven(int argc, char** argv) {
  std::vector<std::string> lists = AllFlagValues(argc, argv, "set");
  if (lists.empty() && !absl::GetFlag(FLAGS_set).empty()) lists = {absl::GetFlag(FLAGS_set)};
  std::vector<std::string> overrides;
  for (const std::string& list : lists) {
    ASSIGN_OR_RETURN(const std::vector<std::string> assignments, SplitOverrideList(list));
    overrides.insert(overrides.end(), assignments.begin(), assignments.end());
  }
  return overrides;
}

absl::Status Run(const StudyDefinition& definition, int argc, char** argv) {
  ASSIGN_OR_RETURN(const std::vector<std::string> overrides, OverridesGiven(argc, argv));
  if (!absl::GetFlag(FLAGS_reanalyse).empty()) return Reanalyse(definition, overrides);
  const std::string config_path =
      absl::GetFlag(FLAGS_config).empty() ? definition.default_config : absl::GetFlag(FLAGS_config);
  // Read once: the run file stores this text, so it must be the text that was parsed.
  ASSIGN_OR_RETURN(const std::string file_text, ReadStudyText(config_path));
  ASSIGN_OR_RETURN(proto::Study study, ParseStudy(file_text, config_path));
  RETURN_IF_ERROR(ApplyOverrides(overrides, study));
  const std::string override_note =
      overrides.empty() ? "" : absl::StrCat(" with --set=", JoinOverrideList(overrides));
  RETURN_IF_ERROR(ValidateStudy(study));
  if (!overrides.empty() && !absl::GetFlag(FLAGS_write_golden).empty()) {
    // A golden names the config file it came from; an overridden run has no such file.
    return absl::InvalidArgumentError(
        "--write_golden takes no --set: write the overridden config to a file and pass --config");
  }
  if (absl::GetFlag(FLAGS_validate_only)) {
    std::printf("%s%s: config is valid\n", config_path.c_str(), override_note.c_str());
    return absl::OkStatus();
  }
  const std::string config_text = overrides.empty()
                                      ? file_text
                                      : OverriddenConfigText(config_path, override_note, study);

  std::string output_dir = absl::GetFlag(FLAGS_output_dir);
  if (output_dir.empty()) {
    const char* workspace = std::getenv("BUILD_WORKSPACE_DIRECTORY");
    output_dir = absl::StrCat(workspace != nullptr ? workspace : ".", "/out/", definition.name);
  }
  RETURN_IF_ERROR(MakeDirectories(output_dir));

  RunOptions options;
  options.base_dir = DirectoryOf(config_path);
  options.threads = absl::GetFlag(FLAGS_threads);
  options.checkpoint_path = absl::GetFlag(FLAGS_checkpoint);
  options.restart = absl::GetFlag(FLAGS_restart);
  options.quiet = absl::GetFlag(FLAGS_quiet);
  const std::string run_path = absl::StrCat(output_dir, "/", study.output().path());
  // Frames go to disk as they are made, so memory does not grow with them (an unlinked file:
  // nothing is left behind, whatever happens to the run).
  options.frame_spool_path = absl::StrCat(run_path, ".frames.spool");
  ASSIGN_OR_RETURN(RunRecord record, RunStudy(study, options));
  ASSIGN_OR_RETURN(const StudyResults results, ExtractResults(definition, study, record));
  const std::map<std::string, double>& observables = results.scalars;

  RETURN_IF_ERROR(WriteRunFile(run_path, study, config_text, record, observables));
  std::vector<std::string> table_paths;
  const std::string stem = RunFileStem(run_path).value_or(run_path);
  for (const auto& [key, text] : results.text_files) {
    const std::string path = absl::StrCat(stem, ".", key);
    RETURN_IF_ERROR(WriteFileAtomically(path, text));
    table_paths.push_back(path);
  }

  std::printf("study %s (config %s%s, seed %llu)\n", study.name().c_str(), config_path.c_str(),
              override_note.c_str(), static_cast<unsigned long long>(study.seed()));
  std::printf("  %d free + %d fixed particles, d_mean = %.4g m, k_n = %.6g N/m, dt = %.6g s "
              "(t_c/%.3g)\n",
              record.info.free_particles, record.info.fixed_particles, record.info.mean_diameter,
              record.info.normal_stiffness, record.info.time_step,
              record.info.collision_time / record.info.time_step);
  std::printf("  %lld steps, %.3g particle-steps in %.1f s (%.3g particle-steps/s)\n",
              static_cast<long long>(record.steps), static_cast<double>(record.particle_steps),
              record.wall_seconds, record.particle_steps / std::max(record.wall_seconds, 1e-9));
  for (const auto& [name, value] : observables) std::printf("  %-40s %.6g\n", name.c_str(), value);
  std::printf("  wrote %s\n  wrote %s\n", run_path.c_str(),
              XdmfPathForRunFile(run_path).c_str());
  for (const std::string& path : table_paths) std::printf("  wrote %s\n", path.c_str());

  if (!absl::GetFlag(FLAGS_write_golden).empty()) {
    ASSIGN_OR_RETURN(proto::ToleranceSpec spec, ReadToleranceSpec(absl::GetFlag(FLAGS_tolerances)));
    ASSIGN_OR_RETURN(proto::GoldenSet golden,
                     MakeGolden(study.name(), config_path, spec, observables));
    RETURN_IF_ERROR(WriteGoldenFile(absl::GetFlag(FLAGS_write_golden), golden));
    std::printf("  wrote golden %s\n", absl::GetFlag(FLAGS_write_golden).c_str());
  }
  return CheckGoldenFlag(observables);
}

}  // namespace

int StudyMain(int argc, char** argv, const StudyDefinition& definition) {
  absl::SetProgramUsageMessage(absl::StrCat(
      "Runs the ", definition.name, " study: bazel run //studies/...:", definition.name,
      " -- [--config=<file.pbtxt>] [--set=path=value,...] [--output_dir=<dir>] [--threads=N] "
      "[--golden=<file>] [--reanalyse=<run.h5>]"));
  absl::ParseCommandLine(argc, argv);
  const absl::Status status = Run(definition, argc, argv);
  if (!status.ok()) {
    std::fprintf(stderr, "error: %s\n", std::string(status.message()).c_str());
    return 1;
  }
  return 0;
}

}  // namespace granular
