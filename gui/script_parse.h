#pragma once
// A script's text split into lines of words (gui/script_parse.cpp); the runner is gui/script.h.

#include <cstddef>
#include <string>
#include <vector>

#include "engine/result.h"

namespace apprentice::gui {

/// One line of a script, split into words ("quoted words" keep their spaces).
struct ScriptLine {
  int number = 0;
  std::vector<std::string> words;
};

/// The largest script read (1 MiB; the longest shipped script is a few KiB).
constexpr size_t kMaxScriptBytes = size_t{1} << 20;

/// Splits a script into lines of words, dropping blanks and # comments. Fails on an unclosed quote.
Result<std::vector<ScriptLine>> ParseScript(const std::string& text, const std::string& name);

}  // namespace apprentice::gui
