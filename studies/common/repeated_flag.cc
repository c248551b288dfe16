#include "studies/common/repeated_flag.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/strip.h"

namespace granular {

std::vector<std::string> AllFlagValues(int argc, const char* const* argv,
                                       absl::string_view name) {
  std::vector<std::string> values;
  const std::string bare = absl::StrCat(name);
  const std::string with_equals = absl::StrCat(name, "=");
  for (int i = 1; i < argc; ++i) {
    absl::string_view argument = argv[i];
    if (argument == "--") break;
    if (!absl::ConsumePrefix(&argument, "--") && !absl::ConsumePrefix(&argument, "-")) continue;
    if (absl::ConsumePrefix(&argument, with_equals)) {
      values.emplace_back(argument);
    } else if (argument == bare && i + 1 < argc) {
      values.emplace_back(argv[++i]);
    }
  }
  return values;
}

}  // namespace granular
