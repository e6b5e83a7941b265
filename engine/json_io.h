#pragma once
// Versioned JSON files: path-tracking readers that turn every malformed, truncated or
// semantically wrong input into one message naming the file, the JSON path and what was
// expected; and atomic saves (temporary file in the same folder, then rename).

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "engine/file_io.h"
#include "engine/result.h"

namespace apprentice::engine {

/// Objects keep their members in insertion order, so saved files start with format and version.
using Json = nlohmann::ordered_json;

/// Thrown inside a load; LoadJsonDocument turns it into an Error. `pointer` is a JSON pointer.
struct JsonFormatError {
  std::string pointer;
  std::string message;
};

/// A read-only view of one JSON value that knows its JSON pointer. Every accessor either returns
/// a valid value or throws JsonFormatError saying what was expected at that pointer.
class JsonCursor {
 public:
  JsonCursor(const Json& value, std::string pointer) : value_(&value), pointer_(std::move(pointer)) {}

  const Json& raw() const { return *value_; }
  const std::string& pointer() const { return pointer_; }

  /// A required member of an object.
  JsonCursor operator[](std::string_view key) const;
  /// An optional member (nullopt when absent or null).
  std::optional<JsonCursor> Find(std::string_view key) const;
  /// Element i of an array.
  JsonCursor At(size_t i) const;
  /// Length of an array (throws if not an array).
  size_t ArraySize() const;
  /// Length of an array of at most `limit` elements (docs/file-formats.md, Limits): more throws
  /// "N WHAT, more than the limit of LIMIT", before any element is read.
  size_t ArraySizeAtMost(size_t limit, std::string_view what) const;

  double Number() const;                            ///< finite number
  double Number(double lo, double hi) const;        ///< finite number in [lo, hi]
  int64_t Int(int64_t lo, int64_t hi) const;        ///< integer in [lo, hi]
  std::string String() const;
  bool Bool() const;

  [[noreturn]] void Fail(const std::string& expected) const;

 private:
  const Json* value_;
  std::string pointer_;
};

/// A short description of a JSON value for messages: `"lava"`, `3.5`, `an object`, …
std::string DescribeJson(const Json& value);

/// Checks the {"format": ..., "version": ...} header every Apprentice file starts with.
void CheckHeader(const JsonCursor& root, std::string_view format, int64_t max_version);

/// Compact JSON text that never throws: a string holding bytes that are not UTF-8 (a file path,
/// a word from a script) is written with U+FFFD in their place. Every JSON the program prints or
/// saves goes through this (or FormatJson, which uses it). `indent` as in nlohmann's dump.
std::string DumpJson(const Json& value, int indent = -1);

/// Reads (ReadFileBounded: at most kMaxFileBytes) and parses `path`, then runs `load` on the root. Parse errors report line and column;
/// JsonFormatError reports the pointer. Nothing escapes as an exception.
Status LoadJsonDocument(const std::string& path, const std::function<void(const JsonCursor&)>& load);

/// Parses text already in memory (`name` is used in messages).
Status LoadJsonText(const std::string& text, const std::string& name,
                    const std::function<void(const JsonCursor&)>& load);

/// Two-space indented JSON in which arrays of numbers, and arrays of short arrays of numbers (a
/// row of terrain, a path of [x, y] cells), stay on one line, so files read like their content.
std::string FormatJson(const Json& document);

/// Serialises with FormatJson and writes atomically.
Status SaveJson(const std::string& path, const Json& document);

}  // namespace apprentice::engine
