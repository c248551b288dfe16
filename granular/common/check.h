// check.h -- fail-fast invariant checks for states that cannot arise from user input.
//
// User mistakes (configs, files) are reported with absl::Status; a CHECK failure means the
// program itself is wrong or the physics blew up, so it prints where and aborts.
#ifndef GRANULAR_COMMON_CHECK_H_
#define GRANULAR_COMMON_CHECK_H_

#include <cstdio>
#include <cstdlib>

namespace granular::internal {

[[noreturn]] inline void CheckFailed(const char* file, int line, const char* condition,
                                     const char* message) {
  std::fprintf(stderr, "%s:%d: CHECK failed: %s %s\n", file, line, condition, message);
  std::abort();
}

}  // namespace granular::internal

// GRANULAR_CHECK(condition) or GRANULAR_CHECK(condition, "message")
#define GRANULAR_CHECK(condition, ...)                                                    \
  do {                                                                                    \
    if (!(condition)) {                                                                   \
      ::granular::internal::CheckFailed(__FILE__, __LINE__, #condition, "" __VA_ARGS__); \
    }                                                                                     \
  } while (false)

#ifdef NDEBUG
#define GRANULAR_DCHECK(condition, ...) \
  do {                                  \
  } while (false)
#else
#define GRANULAR_DCHECK(condition, ...) GRANULAR_CHECK(condition, __VA_ARGS__)
#endif

#endif  // GRANULAR_COMMON_CHECK_H_
