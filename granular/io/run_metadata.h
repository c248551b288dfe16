// run_metadata.h -- what a run records about itself next to its frames (HDF5 group /metadata).
//
// Plain data, no HDF5: the writer stores it, the reader returns it, analysis/ may inspect it.
#ifndef GRANULAR_IO_RUN_METADATA_H_
#define GRANULAR_IO_RUN_METADATA_H_

#include <cstdint>
#include <map>
#include <string>

namespace granular {

struct RunMetadata {
  std::string study_name;
  // The study config exactly as run, in protobuf text format.
  std::string config_text;
  uint64_t seed = 0;
  // Version (or commit) of the code that produced the run.
  std::string project_version;
  int dimension = 3;  // 2 or 3
  // Anything else worth keeping (host, command line, ...). Keys must be usable as HDF5 link
  // names: non-empty, no '/', not ".". Strings must not contain NUL characters (each is stored
  // as a fixed-length, NUL-padded HDF5 string).
  std::map<std::string, std::string> extra;
};

inline bool operator==(const RunMetadata& a, const RunMetadata& b) {
  return a.study_name == b.study_name && a.config_text == b.config_text && a.seed == b.seed &&
         a.project_version == b.project_version && a.dimension == b.dimension && a.extra == b.extra;
}

inline bool operator!=(const RunMetadata& a, const RunMetadata& b) { return !(a == b); }

}  // namespace granular

#endif  // GRANULAR_IO_RUN_METADATA_H_
