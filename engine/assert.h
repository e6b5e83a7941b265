#pragma once
// Programming errors (broken invariants), not bad input: bad input returns a Result.

#include <functional>

namespace apprentice {

/// Called when an APPRENTICE_ASSERT fails. The default prints the location and aborts.
using AssertHandler = std::function<void(const char* condition, const char* file, int line)>;

/// Replaces the assert handler (tests may install one that throws). Not thread safe: call at start-up.
void SetAssertHandler(AssertHandler handler);

namespace detail {
[[noreturn]] void AssertFailed(const char* condition, const char* file, int line);
}  // namespace detail

}  // namespace apprentice

#define APPRENTICE_ASSERT(condition)                                          \
  do {                                                                        \
    if (!(condition)) ::apprentice::detail::AssertFailed(#condition, __FILE__, __LINE__); \
  } while (false)
