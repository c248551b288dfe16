// Thesis Appendix A: mesh dependency of the LS-DEM contact rules (mesh_dependency.h). Not a
// single DEM run, so this main does not use StudyMain, but takes the same flags: --config,
// --output_dir (CSV tables), --golden / --write_golden + --tolerances, --quiet, --threads
// (accepted for uniformity; every run here is single-threaded).
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "google/protobuf/text_format.h"
#include "granular/common/status_macros.h"
#include "granular/io/atomic_file.h"
#include "granular/io/directories.h"
#include "studies/appA_mesh_dependency/mesh_dependency.h"
#include "studies/common/golden.h"

ABSL_FLAG(std::string, config, "studies/appA_mesh_dependency/configs/mesh_dependency_ci.pbtxt",
          "Study config (text MeshDependencyStudy).");
ABSL_FLAG(std::string, output_dir, "out/appA_mesh_dependency", "Where the CSV tables go.");
ABSL_FLAG(int, threads, 1, "Accepted for uniformity with StudyMain; runs are single-threaded.");
ABSL_FLAG(std::string, golden, "", "Golden file to compare with; exit 1 on a mismatch.");
ABSL_FLAG(std::string, write_golden, "", "Write a golden file (tolerances from --tolerances).");
ABSL_FLAG(std::string, tolerances, "", "Tolerance spec (text ToleranceSpec) for --write_golden.");
ABSL_FLAG(bool, quiet, false, "No per-case lines on stderr.");

namespace granular {
namespace {

absl::Status Run() {
  const std::string config_path = absl::GetFlag(FLAGS_config);
  std::ifstream in(config_path);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot read config ", config_path));
  std::stringstream text;
  text << in.rdbuf();
  proto::MeshDependencyStudy study;
  if (!google::protobuf::TextFormat::ParseFromString(text.str(), &study)) {
    return absl::InvalidArgumentError(absl::StrCat("cannot parse ", config_path));
  }
  ASSIGN_OR_RETURN(MeshDependencyResults results,
                   RunMeshDependencyStudy(study, absl::GetFlag(FLAGS_quiet)));
  const std::string dir = absl::GetFlag(FLAGS_output_dir);
  RETURN_IF_ERROR(MakeDirectories(dir));
  for (const auto& [key, contents] : results.text_files) {
    const std::string path = absl::StrCat(dir, "/", study.name(), ".", key);
    RETURN_IF_ERROR(WriteFileAtomically(path, contents));
    std::printf("  wrote %s\n", path.c_str());
  }
  for (const auto& [name, value] : results.scalars) {
    std::printf("  %-58s %.6g\n", name.c_str(), value);
  }
  if (!absl::GetFlag(FLAGS_write_golden).empty()) {
    ASSIGN_OR_RETURN(proto::ToleranceSpec spec,
                     ReadToleranceSpec(absl::GetFlag(FLAGS_tolerances)));
    ASSIGN_OR_RETURN(proto::GoldenSet golden,
                     MakeGolden(study.name(), config_path, spec, results.scalars));
    RETURN_IF_ERROR(WriteGoldenFile(absl::GetFlag(FLAGS_write_golden), golden));
    std::printf("  wrote golden %s\n", absl::GetFlag(FLAGS_write_golden).c_str());
  }
  if (!absl::GetFlag(FLAGS_golden).empty()) {
    ASSIGN_OR_RETURN(proto::GoldenSet golden, ReadGoldenFile(absl::GetFlag(FLAGS_golden)));
    RETURN_IF_ERROR(CheckGolden(golden, results.scalars));
    std::printf("  golden %s: all %d quantities within tolerance\n",
                absl::GetFlag(FLAGS_golden).c_str(), golden.values_size());
  }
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
