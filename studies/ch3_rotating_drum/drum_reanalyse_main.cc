// Re-runs the drum analysis (drum_observables.h) on a finished run file, without simulating:
// (one command line; a trailing backslash would continue the comment, -Wcomment):
//   bazel run //studies/ch3_rotating_drum:drum_reanalyse -- --run=/abs/out/run.h5
//       [--config=/abs/other_analysis.pbtxt] [--tables_prefix=/abs/out/run]
//       [--output_run=/abs/out/new.h5] [--sampling_block=k/n]
// The study (and its analysis_parameters) come from the run file's embedded config unless
// --config is given, so analysis settings can be changed after the fact. --output_run writes
// a frame-less run file (the source's metadata, the new /results) with the tables beside it,
// which drum_sweep takes as a member like a simulated run; the source file is never modified.
#include <cstdio>
#include <optional>
#include <string>
#include <utility>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/strings/str_cat.h"
#include "granular/common/status_macros.h"
#include "granular/io/atomic_file.h"
#include "granular/io/hdf5_reader.h"
#include "granular/io/hdf5_writer.h"
#include "granular/io/xdmf_sidecar.h"
#include "studies/ch3_rotating_drum/drum_observables.h"
#include "studies/common/run_file.h"
#include "studies/common/sampling_block.h"

ABSL_FLAG(std::string, run, "", "Run file (.h5) written by //studies/ch3_rotating_drum:rotating_drum.");
ABSL_FLAG(std::string, config, "", "Study config to take the analysis parameters from; default: "
                                   "the config embedded in the run file.");
ABSL_FLAG(std::string, tables_prefix, "", "Write <prefix>.profiles.csv, .boxes.csv, .surface.csv.");
ABSL_FLAG(std::string, sampling_block, "",
          "k/n: analyse only block k of the sampling window cut into n consecutive parts (to "
          "tell a field's own fluctuation from seed-to-seed scatter); default: the whole window.");
ABSL_FLAG(std::string, output_run, "",
          "Write a frame-less run file (.h5, absolute; not the --run file) with the source's "
          "metadata and the new /results; the tables go beside it unless --tables_prefix is set.");

namespace granular {
namespace {

absl::Status Reanalyse() {
  const std::string output_run = absl::GetFlag(FLAGS_output_run);
  const std::optional<std::string> output_stem = RunFileStem(output_run);
  if (!output_run.empty() && (!output_stem.has_value() || output_run == absl::GetFlag(FLAGS_run))) {
    return absl::InvalidArgumentError(absl::StrCat(
        "--output_run = '", output_run, "': must end in .h5 and differ from --run"));
  }
  ASSIGN_OR_RETURN(RunReader reader, RunReader::Open(absl::GetFlag(FLAGS_run)));
  ASSIGN_OR_RETURN(const proto::Study study, StudyForRun(reader, absl::GetFlag(FLAGS_config)));
  ASSIGN_OR_RETURN(RunRecord whole_record, ReadRunRecord(reader, study));
  const std::string block_text = absl::GetFlag(FLAGS_sampling_block);
  SamplingBlockSpec block;
  if (!block_text.empty()) {
    ASSIGN_OR_RETURN(block, ParseSamplingBlock(block_text, "--sampling_block"));
  }
  ASSIGN_OR_RETURN(const RunRecord record, SamplingBlock(std::move(whole_record), study, block));
  ASSIGN_OR_RETURN(DrumAnalysis analysis, AnalyseDrumRun(study, record));
  for (const auto& [name, value] : analysis.scalars) {
    std::printf("  %-40s %.6g\n", name.c_str(), value);
  }
  std::string prefix = absl::GetFlag(FLAGS_tables_prefix);
  if (prefix.empty() && output_stem.has_value()) prefix = *output_stem;
  if (!prefix.empty()) {
    for (const auto& [suffix, text] : analysis.tables) {
      RETURN_IF_ERROR(WriteFileAtomically(absl::StrCat(prefix, ".", suffix), text));
    }
  }
  if (!output_run.empty()) {
    RunMetadata metadata = reader.metadata();
    metadata.extra["reanalysed_from"] = absl::GetFlag(FLAGS_run);
    if (!absl::GetFlag(FLAGS_config).empty()) {
      metadata.extra["analysis_config"] = absl::GetFlag(FLAGS_config);
    }
    if (!block_text.empty()) metadata.extra["sampling_block"] = block_text;
    ASSIGN_OR_RETURN(RunWriter writer, RunWriter::Create(output_run, metadata));
    RETURN_IF_ERROR(writer.WriteScalarResults(analysis.scalars));
    RETURN_IF_ERROR(writer.Finish());
    std::printf("wrote %s\n", output_run.c_str());
  }
  return absl::OkStatus();
}

}  // namespace
}  // namespace granular

int main(int argc, char** argv) {
  absl::ParseCommandLine(argc, argv);
  const absl::Status status = granular::Reanalyse();
  if (!status.ok()) {
    std::fprintf(stderr, "error: %s\n", std::string(status.message()).c_str());
    return 1;
  }
  return 0;
}
