// atomic_file.h -- text outputs that are either absent or complete: the text goes to
// `<path>.tmp`, which is renamed to `path` only once fully written (a rename within one
// directory replaces the old file in one step), so a crash or a full disk never leaves a
// half-written table where a reader expects a finished one.
#ifndef GRANULAR_IO_ATOMIC_FILE_H_
#define GRANULAR_IO_ATOMIC_FILE_H_

#include <initializer_list>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"

namespace granular {

// NotFound if `<path>.tmp` cannot be created (missing directory); Internal if writing or the
// rename fails, in which case the .tmp file is removed and any earlier `path` is untouched.
absl::Status WriteFileAtomically(const std::string& path, absl::string_view text);

// The same for a file made of several pieces written one after the other, so that a large
// payload (a checkpoint's gigabytes of frames) is not copied into one string first.
absl::Status WriteFileAtomically(const std::string& path,
                                 std::initializer_list<absl::string_view> pieces);

}  // namespace granular

#endif  // GRANULAR_IO_ATOMIC_FILE_H_
