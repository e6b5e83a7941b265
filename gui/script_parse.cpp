// Splitting a script into lines of words (docs/workbench.md, "Script format"). No App, no GL: the
// fuzz harness fuzz/script.cpp links this file alone.

#include "gui/script_parse.h"

#include <sstream>

#include "engine/file_io.h"

namespace apprentice::gui {

Result<std::vector<ScriptLine>> ParseScript(const std::string& text, const std::string& name) {
  std::vector<ScriptLine> lines;
  std::istringstream in(text);
  std::string raw;
  int number = 0;
  while (std::getline(in, raw)) {
    ++number;
    ScriptLine line{number, {}};
    std::string word;
    bool quoted = false, has_word = false;
    for (size_t i = 0; i < raw.size(); ++i) {
      const char c = raw[i];
      if (quoted) {
        if (c == '"') quoted = false;
        else if (c == '\\' && i + 1 < raw.size()) word.push_back(raw[++i]);
        else word.push_back(c);
      } else if (c == '"') {
        quoted = has_word = true;
      } else if (c == '#') {
        break;
      } else if (c == ' ' || c == '\t' || c == '\r') {
        if (has_word) line.words.push_back(word), word.clear(), has_word = false;
      } else {
        word.push_back(c);
        has_word = true;
      }
    }
    if (quoted) return Error{engine::SanitizeUtf8(name) + ":" + std::to_string(number) + ": unclosed quote"};
    if (has_word) line.words.push_back(word);
    if (!line.words.empty()) lines.push_back(std::move(line));
  }
  return lines;
}

}  // namespace apprentice::gui
