// repeated_flag.h -- every value a flag was given on the command line, in order.
//
// absl keeps only the last value of a flag given twice, so `--set=a=1 --set=b=2` would
// silently drop a=1. A study's `--set` is a list that a user (or a driver script adding its own
// overrides) may well split over several flags; this reads all of them.
#ifndef STUDIES_COMMON_REPEATED_FLAG_H_
#define STUDIES_COMMON_REPEATED_FLAG_H_

#include <string>
#include <vector>

#include "absl/strings/string_view.h"

namespace granular {

// The values of `name` in argv[1..argc), in the forms absl accepts for a non-boolean flag:
// --name=value, -name=value, --name value and -name value. A lone "--" ends the flags, as it
// does for absl. A flag that takes the next argument as its value but is the last argument
// gives no value here (absl reports it as missing).
std::vector<std::string> AllFlagValues(int argc, const char* const* argv, absl::string_view name);

}  // namespace granular

#endif  // STUDIES_COMMON_REPEATED_FLAG_H_
