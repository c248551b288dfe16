// atomic_file.h -- text outputs that are either absent or complete: the text goes to
// `<path>.tmp`, which is renamed to `path` only once fully written (a rename within one
// directory replaces the old file in one step), so a crash or a full disk never leaves a
// half-written table where a reader expects a finished one.
#ifndef GRANULAR_IO_ATOMIC_FILE_H_
#define GRANULAR_IO_ATOMIC_FILE_H_

#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace granular {

// NotFound if `<path>.tmp` cannot be created (missing directory); Internal if writing or the
// rename fails, in which case the .tmp file is removed and any earlier `path` is untouched.
absl::Status WriteFileAtomically(const std::string& path, absl::string_view text);

}  // namespace granular

#endif  // GRANULAR_IO_ATOMIC_FILE_H_
