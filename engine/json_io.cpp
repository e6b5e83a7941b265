#include "engine/json_io.h"


#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

namespace apprentice::engine {
namespace {

std::string Escape(std::string_view key) {
  // RFC 6901: '~' → "~0", '/' → "~1"
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

std::string LineColumn(const std::string& text, size_t byte) {
  size_t line = 1, column = 1;
  for (size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

}  // namespace

std::string DescribeJson(const Json& value) {
  switch (value.type()) {
    case Json::value_t::object:
    case Json::value_t::array: {
      // more than 20 elements never dump into 40 characters: skip dumping a huge value
      if (value.size() > 20) return value.is_object() ? "an object" : "an array of " + std::to_string(value.size());
      const std::string text = SanitizeUtf8(DumpJson(value));
      if (text.size() <= 40) return text == "{}" ? "an empty object" : text;
      return value.is_object() ? "an object" : "an array of " + std::to_string(value.size());
    }
    case Json::value_t::null: return "null";
    case Json::value_t::string: {
      std::string s = SanitizeUtf8(value.get<std::string>());
      if (s.size() > 40) s = SanitizeUtf8(s.substr(0, 37)) + "...";
      return "\"" + s + "\"";
    }
    default: return DumpJson(value);
  }
}

JsonCursor JsonCursor::operator[](std::string_view key) const {
  if (!value_->is_object()) Fail("an object with member \"" + std::string(key) + "\"");
  auto it = value_->find(key);
  if (it == value_->end())
    throw JsonFormatError{pointer_, "missing member \"" + std::string(key) + "\""};
  return JsonCursor(*it, pointer_ + "/" + Escape(key));
}

std::optional<JsonCursor> JsonCursor::Find(std::string_view key) const {
  if (!value_->is_object()) Fail("an object");
  auto it = value_->find(key);
  if (it == value_->end() || it->is_null()) return std::nullopt;
  return JsonCursor(*it, pointer_ + "/" + Escape(key));
}

JsonCursor JsonCursor::At(size_t i) const {
  if (!value_->is_array()) Fail("an array");
  if (i >= value_->size()) Fail("an array with at least " + std::to_string(i + 1) + " elements");
  return JsonCursor((*value_)[i], pointer_ + "/" + std::to_string(i));
}

size_t JsonCursor::ArraySize() const {
  if (!value_->is_array()) Fail("an array");
  return value_->size();
}

size_t JsonCursor::ArraySizeAtMost(size_t limit, std::string_view what) const {
  const size_t n = ArraySize();
  if (n > limit)
    throw JsonFormatError{pointer_, std::to_string(n) + " " + std::string(what) + ", more than the limit of " +
                                        std::to_string(limit) + " (docs/file-formats.md, Limits)"};
  return n;
}

double JsonCursor::Number() const {
  if (!value_->is_number()) Fail("a number");
  const double x = value_->get<double>();
  if (!std::isfinite(x)) Fail("a finite number");
  return x;
}

double JsonCursor::Number(double lo, double hi) const {
  const double x = Number();
  if (x < lo || x > hi) {
    std::ostringstream os;
    os << "a number in [" << lo << ", " << hi << "]";
    Fail(os.str());
  }
  return x;
}

int64_t JsonCursor::Int(int64_t lo, int64_t hi) const {
  const bool integral = value_->is_number_integer() ||
                        (value_->is_number_float() && std::isfinite(value_->get<double>()) &&
                         std::floor(value_->get<double>()) == value_->get<double>() &&
                         std::abs(value_->get<double>()) < 9e15);
  if (!integral || (value_->is_number_unsigned() &&
                    value_->get<uint64_t>() > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())))
    Fail("an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  const int64_t x = value_->is_number_float() ? static_cast<int64_t>(value_->get<double>())
                                              : value_->get<int64_t>();
  if (x < lo || x > hi) Fail("an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}

std::string JsonCursor::String() const {
  if (!value_->is_string()) Fail("a string");
  return value_->get<std::string>();
}

bool JsonCursor::Bool() const {
  if (!value_->is_boolean()) Fail("true or false");
  return value_->get<bool>();
}

void JsonCursor::Fail(const std::string& expected) const {
  throw JsonFormatError{pointer_, "expected " + expected + ", got " + DescribeJson(*value_)};
}

void CheckHeader(const JsonCursor& root, std::string_view format, int64_t max_version) {
  if (!root.raw().is_object()) root.Fail("an Apprentice file (a JSON object)");
  const std::string got = root["format"].String();
  if (got != format)
    throw JsonFormatError{root["format"].pointer(), "expected \"" + std::string(format) +
                                                        "\", got \"" + got + "\""};
  const JsonCursor version = root["version"];
  const int64_t v = version.Int(1, std::numeric_limits<int32_t>::max());
  if (v > max_version)
    throw JsonFormatError{version.pointer(), "version " + std::to_string(v) +
                                                 " is newer than this build reads (up to " +
                                                 std::to_string(max_version) + ")"};
}

namespace {

// Files nest a few levels deep; a hostile one can nest a million. nlohmann parses deep nesting,
// but describing or dumping it recurses once per level and overflows the stack (10,000 levels under
// AddressSanitizer), so deeper documents are refused before they are parsed. Returns the byte of
// the first bracket past the limit, or npos.
constexpr int kMaxJsonDepth = 256;

size_t TooDeepAt(const std::string& text) {
  int depth = 0;
  bool in_string = false, escaped = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth) return i;
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return std::string::npos;
}

}  // namespace

Status LoadJsonText(const std::string& text, const std::string& raw_name,
                    const std::function<void(const JsonCursor&)>& load) {
  // messages quote the name and nlohmann's text (which quotes the bytes read): both sanitised
  const std::string name = SanitizeUtf8(raw_name);
  if (const size_t at = TooDeepAt(text); at != std::string::npos)
    return Error{name + ": " + LineColumn(text, at) + ": nested deeper than " + std::to_string(kMaxJsonDepth) +
                 " levels; no Apprentice file nests like this"};
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::parse_error& e) {
    std::string what = e.what();
    // nlohmann's text: "[json.exception.parse_error.101] parse error at line 1, column 5: ..."
    const size_t colon = what.find(": ", what.find("parse error"));
    const std::string detail = colon == std::string::npos ? what : what.substr(colon + 2);
    if (text.find_first_not_of(" \t\r\n") == std::string::npos)
      return Error{name + ": the file is empty; expected a JSON document"};
    return Error{name + ": " + LineColumn(text, e.byte == 0 ? 0 : e.byte - 1) +
                 ": not valid JSON (" + SanitizeUtf8(detail) + ")"};
  } catch (const Json::out_of_range& e) {
    // a number beyond double's range (1e999): nlohmann reports it as out_of_range.406, not as a
    // parse error, and without a position
    std::string what = e.what();
    const size_t bracket = what.find("] ");
    return Error{name + ": not valid JSON (" + (bracket == std::string::npos ? what : what.substr(bracket + 2)) + ")"};
  } catch (const Json::exception& e) {
    return Error{name + ": not valid JSON (" + SanitizeUtf8(e.what()) + ")"};
  } catch (const std::bad_alloc&) {
    return Error{name + ": out of memory while parsing"};
  }
  try {
    load(JsonCursor(root, ""));
  } catch (const JsonFormatError& e) {
    return Error{name + ": at " + SanitizeUtf8(e.pointer.empty() ? std::string("/") : e.pointer) + ": " +
                 SanitizeUtf8(e.message)};
  } catch (const Json::exception& e) {
    return Error{name + ": " + SanitizeUtf8(e.what())};
  } catch (const std::bad_alloc&) {
    return Error{name + ": out of memory while loading"};
  }
  return Status::Ok();
}

Status LoadJsonDocument(const std::string& path, const std::function<void(const JsonCursor&)>& load) {
  Result<std::string> text = ReadFileBounded(path);
  if (!text) return text.error();
  return LoadJsonText(*text, path, load);
}

namespace {
bool IsFlat(const Json& value, int depth) {
  if (!value.is_array()) return !value.is_object();
  if (depth == 0) return false;
  for (const Json& e : value)
    if (!IsFlat(e, depth - 1)) return false;
  return true;
}

void Format(const Json& value, int indent, std::string& out) {
  const std::string pad(static_cast<size_t>(indent) * 2, ' ');
  bool small_object = value.is_object() && DumpJson(value).size() <= 72;
  for (auto it = value.begin(); small_object && it != value.end(); ++it)
    small_object = it.value().is_primitive();
  if (value.is_object() && !value.empty() && !small_object) {
    out += "{\n";
    size_t i = 0;
    for (auto it = value.begin(); it != value.end(); ++it, ++i) {
      out += pad + "  " + DumpJson(Json(it.key())) + ": ";
      Format(it.value(), indent + 1, out);
      out += i + 1 < value.size() ? ",\n" : "\n";
    }
    out += pad + "}";
  } else if (value.is_array() && !value.empty() &&
             !(IsFlat(value, 1) || (IsFlat(value, 2) && DumpJson(value).size() <= 96))) {
    out += "[\n";
    for (size_t i = 0; i < value.size(); ++i) {
      out += pad + "  ";
      Format(value[i], indent + 1, out);
      out += i + 1 < value.size() ? ",\n" : "\n";
    }
    out += pad + "]";
  } else {
    out += DumpJson(value);
  }
}
}  // namespace

std::string DumpJson(const Json& value, int indent) {
  return value.dump(indent, ' ', false, Json::error_handler_t::replace);
}

std::string FormatJson(const Json& document) {
  std::string out;
  Format(document, 0, out);
  out += "\n";
  return out;
}

Status SaveJson(const std::string& path, const Json& document) {
  return WriteFileAtomic(path, FormatJson(document));
}

}  // namespace apprentice::engine
