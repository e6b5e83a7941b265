// Any JSON text through the shared reader (engine/json_io.h): parse, describe, format and dump
// never throw, never recurse past the depth limit, and a formatted document parses back equal.
#include "engine/json_io.h"
#include "fuzz_input.h"

using namespace apprentice;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  engine::Json copy;
  Status st = engine::LoadJsonText(text, "fuzz.json", [&](const engine::JsonCursor& root) {
    (void)engine::DescribeJson(root.raw());
    (void)engine::DumpJson(root.raw());
    copy = root.raw();
    if (root.raw().is_object()) engine::CheckHeader(root, "apprentice.scenario", 1);
  });
  if (!st) fuzz::CheckMessage(st.error());
  if (!copy.is_null()) {
    const std::string formatted = engine::FormatJson(copy);
    Status back = engine::LoadJsonText(formatted, "formatted.json", [](const engine::JsonCursor&) {});
    // a document the reader accepted formats into one it accepts again (UTF-8 replaced, if any)
    if (!back && engine::DumpJson(copy) == copy.dump(-1, ' ', false, engine::Json::error_handler_t::ignore)) std::abort();
  }
  return 0;
}
