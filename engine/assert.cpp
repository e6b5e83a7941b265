#include "engine/assert.h"

#include <cstdio>
#include <cstdlib>
#include <utility>

namespace apprentice {
namespace {
AssertHandler& Handler() {
  static AssertHandler handler;
  return handler;
}
}  // namespace

void SetAssertHandler(AssertHandler handler) { Handler() = std::move(handler); }

namespace detail {
void AssertFailed(const char* condition, const char* file, int line) {
  if (Handler()) Handler()(condition, file, line);
  std::fprintf(stderr, "%s:%d: assertion failed: %s\n", file, line, condition);
  std::abort();
}
}  // namespace detail
}  // namespace apprentice
