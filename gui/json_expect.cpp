#include "gui/json_expect.h"

#include <algorithm>
#include <cctype>
#include <sstream>

namespace apprentice::gui {

using engine::Json;

namespace {

bool IsIndex(const std::string& s) { return !s.empty() && s.size() < 10 && std::all_of(s.begin(), s.end(), ::isdigit); }

std::string Shown(const Json& j) {
  std::string s = j.dump();
  if (s.size() > 120) s = s.substr(0, 117) + "...";
  return s;
}

}  // namespace

Result<Json> JsonAtPath(const Json& root, const std::string& path) {
  if (path.empty()) return Error{"expect json: an empty path"};
  const Json* at = &root;
  std::string walked;
  std::stringstream parts(path);
  std::string key;
  while (std::getline(parts, key, '.')) {
    const std::string where = walked.empty() ? "the report" : "\"" + walked + "\"";
    if (key == "count()") {
      if (!parts.eof()) return Error{"expect json: \"count()\" (a size) must end the path \"" + path + "\""};
      if (at->is_string()) return Json(at->get<std::string>().size());
      if (at->is_array() || at->is_object()) return Json(at->size());
      return Error{"expect json: " + where + " has no size (it is " + Shown(*at) + ")"};
    }
    if (at->is_object()) {
      if (!at->contains(key)) {
        std::string keys;
        for (const auto& item : at->items()) keys += (keys.empty() ? "" : ", ") + item.key();
        if (keys.size() > 200) keys = keys.substr(0, 197) + "...";
        return Error{"expect json: " + where + " has no \"" + key + "\" (it has " + keys + ")"};
      }
      at = &(*at)[key];
    } else if (at->is_array()) {
      if (!IsIndex(key)) return Error{"expect json: " + where + " is a list: \"" + key + "\" is not an index"};
      const size_t i = std::stoul(key);
      if (i >= at->size()) return Error{"expect json: " + where + " has " + std::to_string(at->size()) + " entries, no " + key};
      at = &(*at)[i];
    } else {
      return Error{"expect json: " + where + " is " + Shown(*at) + ", not an object or a list"};
    }
    walked += (walked.empty() ? "" : ".") + key;
  }
  return *at;
}

Status CompareJson(const Json& actual, const std::string& op, const std::string& expected_text) {
  Json expected = Json::parse(expected_text, nullptr, false);
  if (expected.is_discarded()) expected = expected_text;  // a bare word: a string
  auto fail = [&]() -> Status {
    return Error{"expected " + op + " " + Shown(expected) + ", found " + Shown(actual)};
  };
  if (op == "contains") {
    if (actual.is_string() && expected.is_string())
      return actual.get<std::string>().find(expected.get<std::string>()) != std::string::npos ? Status::Ok() : fail();
    if (actual.is_array()) return std::find(actual.begin(), actual.end(), expected) != actual.end() ? Status::Ok() : fail();
    return Error{"expect json: contains needs a string or a list, found " + Shown(actual)};
  }
  const bool numbers = actual.is_number() && expected.is_number();
  if (op == "==" || op == "!=") {
    const bool equal = numbers ? actual.get<double>() == expected.get<double>() : actual == expected;
    return equal == (op == "==") ? Status::Ok() : fail();
  }
  if (op != "<" && op != "<=" && op != ">" && op != ">=")
    return Error{"expect json: unknown comparison \"" + op + "\" (== != < <= > >= contains)"};
  if (!numbers) return Error{"expect json: " + op + " compares numbers, found " + Shown(actual) + " and " + Shown(expected)};
  const double a = actual.get<double>(), e = expected.get<double>();
  const bool holds = op == "<" ? a < e : op == "<=" ? a <= e : op == ">" ? a > e : a >= e;
  return holds ? Status::Ok() : fail();
}

}  // namespace apprentice::gui
