// directories.h -- `mkdir -p` for output and cache folders, reporting the first component
// that cannot be created instead of leaving the failure to a later, vaguer write error.
#ifndef GRANULAR_IO_DIRECTORIES_H_
#define GRANULAR_IO_DIRECTORIES_H_

#include <string>

#include "absl/status/status.h"

namespace granular {

// Creates `path` and its missing parents (mode 0755); existing folders are fine. Unavailable,
// naming the component, when one cannot be created (for instance a file of that name).
absl::Status MakeDirectories(const std::string& path);

}  // namespace granular

#endif  // GRANULAR_IO_DIRECTORIES_H_
