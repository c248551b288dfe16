// Command-line overrides of a study config: `path=value` assignments applied to the parsed
// proto, so a sweep or a seed copy changes one field without rewriting the config's text.
//
// A path is dot-separated field names. A repeated message field takes a selector in brackets:
// an index (`stages[2]`) or, where the message has a string field `name`, that name
// (`walls[mantle]`, `stages[spin_up]`). A map with string keys takes the key
// (`analysis_parameters[drum_radius_m]`); assigning a key that is absent adds it. The value is
// written as in text format: a number, `true`/`false`, an enum name, or a string (quotes
// optional). Assigning a repeated scalar field replaces its list by the one value.
#ifndef GRANULAR_SIM_STUDY_OVERRIDE_H_
#define GRANULAR_SIM_STUDY_OVERRIDE_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "google/protobuf/message.h"

namespace granular {

// Applies one `path=value`; on error the message is unchanged and the error names the path,
// the part of it that failed and what is allowed there.
absl::Status ApplyOverride(const std::string& assignment, google::protobuf::Message& message);

// Applies each in order (a later one wins on the same field). Stops at the first error, which
// leaves the earlier ones applied: callers discard the message on error.
absl::Status ApplyOverrides(const std::vector<std::string>& assignments,
                            google::protobuf::Message& message);

// A `--set` list: assignments separated by commas. `\,` is a comma inside a value and `\\` a
// backslash, so that a string value may hold a comma. An empty list gives no assignments; an
// empty assignment ("a=1,,b=2", a trailing comma) or a lone trailing backslash is refused with
// its position, since it is a typing slip rather than an intent.
absl::StatusOr<std::vector<std::string>> SplitOverrideList(absl::string_view list);

// The inverse of SplitOverrideList: SplitOverrideList(JoinOverrideList(a)) == a.
std::string JoinOverrideList(const std::vector<std::string>& assignments);

}  // namespace granular

#endif  // GRANULAR_SIM_STUDY_OVERRIDE_H_
