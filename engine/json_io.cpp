#include "engine/json_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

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
      const std::string text = value.dump();
      if (text.size() <= 40) return text == "{}" ? "an empty object" : text;
      return value.is_object() ? "an object" : "an array of " + std::to_string(value.size());
    }
    case Json::value_t::null: return "null";
    case Json::value_t::string: {
      std::string s = value.get<std::string>();
      if (s.size() > 40) s = s.substr(0, 37) + "...";
      return "\"" + s + "\"";
    }
    default: return value.dump();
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

Status LoadJsonText(const std::string& text, const std::string& name,
                    const std::function<void(const JsonCursor&)>& load) {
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
                 ": not valid JSON (" + detail + ")"};
  } catch (const Json::out_of_range& e) {
    // a number beyond double's range (1e999): nlohmann reports it as out_of_range.406, not as a
    // parse error, and without a position
    std::string what = e.what();
    const size_t bracket = what.find("] ");
    return Error{name + ": not valid JSON (" + (bracket == std::string::npos ? what : what.substr(bracket + 2)) + ")"};
  } catch (const Json::exception& e) {
    return Error{name + ": not valid JSON (" + std::string(e.what()) + ")"};
  } catch (const std::bad_alloc&) {
    return Error{name + ": out of memory while parsing"};
  }
  try {
    load(JsonCursor(root, ""));
  } catch (const JsonFormatError& e) {
    return Error{name + ": at " + (e.pointer.empty() ? std::string("/") : e.pointer) + ": " +
                 e.message};
  } catch (const Json::exception& e) {
    return Error{name + ": " + e.what()};
  } catch (const std::bad_alloc&) {
    return Error{name + ": out of memory while loading"};
  }
  return Status::Ok();
}

Status LoadJsonDocument(const std::string& path, const std::function<void(const JsonCursor&)>& load) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open (" + std::strerror(errno) + ")"};
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return Error{path + ": read error"};
  return LoadJsonText(buffer.str(), path, load);
}

Status WriteFileAtomic(const std::string& path, const std::string& contents) {
  const size_t slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  const std::string base = slash == std::string::npos ? path : path.substr(slash + 1);
  std::string tmpl = dir + "/." + base + ".XXXXXX";
  const int fd = mkstemp(tmpl.data());
  if (fd < 0) return Error{path + ": cannot create a temporary file in " + dir + " (" +
                           std::strerror(errno) + ")"};
  auto fail = [&](const char* what) {
    const std::string reason = std::strerror(errno);
    ::close(fd);
    ::unlink(tmpl.c_str());
    return Error{path + ": " + what + " (" + reason + ")"};
  };
  const char* data = contents.data();
  size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail("write failed");
    }
    data += n;
    left -= static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) return fail("fsync failed");
  // mkstemp creates 0600; saved documents are ordinary files
  ::fchmod(fd, 0644);
  if (::close(fd) != 0) {
    ::unlink(tmpl.c_str());
    return Error{path + ": close failed"};
  }
  if (::rename(tmpl.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(tmpl.c_str());
    return Error{path + ": cannot replace the file (" + reason + ")"};
  }
  return Status::Ok();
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
  bool small_object = value.is_object() && value.dump().size() <= 72;
  for (auto it = value.begin(); small_object && it != value.end(); ++it)
    small_object = it.value().is_primitive();
  if (value.is_object() && !value.empty() && !small_object) {
    out += "{\n";
    size_t i = 0;
    for (auto it = value.begin(); it != value.end(); ++it, ++i) {
      out += pad + "  " + Json(it.key()).dump() + ": ";
      Format(it.value(), indent + 1, out);
      out += i + 1 < value.size() ? ",\n" : "\n";
    }
    out += pad + "}";
  } else if (value.is_array() && !value.empty() &&
             !(IsFlat(value, 1) || (IsFlat(value, 2) && value.dump().size() <= 96))) {
    out += "[\n";
    for (size_t i = 0; i < value.size(); ++i) {
      out += pad + "  ";
      Format(value[i], indent + 1, out);
      out += i + 1 < value.size() ? ",\n" : "\n";
    }
    out += pad + "]";
  } else {
    out += value.dump();
  }
}
}  // namespace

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
