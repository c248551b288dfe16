// version.h -- the project version recorded in every run file.
#ifndef STUDIES_COMMON_VERSION_H_
#define STUDIES_COMMON_VERSION_H_

namespace granular {

// Bumped by hand on releases; run files record it so results can be traced to code.
inline constexpr char kProjectVersion[] = "granular 0.1.0";

}  // namespace granular

#endif  // STUDIES_COMMON_VERSION_H_
