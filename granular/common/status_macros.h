// status_macros.h -- RETURN_IF_ERROR / ASSIGN_OR_RETURN (the pinned abseil 20220623 has neither).
#ifndef GRANULAR_COMMON_STATUS_MACROS_H_
#define GRANULAR_COMMON_STATUS_MACROS_H_

#include "absl/status/status.h"
#include "absl/status/statusor.h"

#define GRANULAR_STATUS_CONCAT_INNER(a, b) a##b
#define GRANULAR_STATUS_CONCAT(a, b) GRANULAR_STATUS_CONCAT_INNER(a, b)

#define RETURN_IF_ERROR(expr)                  \
  do {                                         \
    const ::absl::Status _status = (expr);     \
    if (!_status.ok()) return _status;         \
  } while (false)

#define ASSIGN_OR_RETURN(lhs, expr) \
  ASSIGN_OR_RETURN_IMPL(GRANULAR_STATUS_CONCAT(_status_or_, __LINE__), lhs, expr)

#define ASSIGN_OR_RETURN_IMPL(tmp, lhs, expr) \
  auto tmp = (expr);                          \
  if (!tmp.ok()) return tmp.status();         \
  lhs = std::move(tmp).value()

#endif  // GRANULAR_COMMON_STATUS_MACROS_H_
