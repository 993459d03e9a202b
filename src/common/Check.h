#pragma once
/// \file Check.h
/// Always-on invariant checks (PUMI's PCU_ALWAYS_ASSERT habit): a failed check is a bug in
/// galm and throws Error(ErrorKind::Internal) naming the condition and the source location.
/// GALM_DEBUG_CHECK is the variant for hot loops, compiled out in release builds.

#include <string>

namespace galm::detail {
/// Throws the internal error for a failed check.
[[noreturn]] void failCheck(const char* condition, const char* file, int line,
                            const std::string& message);
}  // namespace galm::detail

/// Checks `cond` in every build; on failure throws an internal Error with `msg` (a string).
#define GALM_CHECK(cond, msg)                                         \
  do {                                                                \
    if (!(cond)) ::galm::detail::failCheck(#cond, __FILE__, __LINE__, (msg)); \
  } while (0)

#ifdef NDEBUG
/// Debug-only check for hot loops (no cost in release builds).
#define GALM_DEBUG_CHECK(cond, msg) \
  do {                              \
  } while (0)
#else
#define GALM_DEBUG_CHECK(cond, msg) GALM_CHECK(cond, msg)
#endif
