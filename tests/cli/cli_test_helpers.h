#pragma once
// Helpers the CLI test files share. They live here, once, rather than in each file's anonymous
// namespace because cli_tests is a unity build (tests/CMakeLists.txt): its files are compiled
// together in one translation unit, where two definitions of the same name do not compile. A new
// test file in cli_tests takes these with `using` declarations and names its own helpers
// distinctly.

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace apprentice::cli_test {

/// The exit status and the captured output of one run of the executable.
struct ExecResult {
  int code = -1;
  std::string out, err;
};

/// The whole file (empty when it cannot be read).
inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// How many lines of `text` contain `needle`.
inline int CountLines(const std::string& text, const std::string& needle) {
  int n = 0;
  std::istringstream is(text);
  for (std::string line; std::getline(is, line);) n += line.find(needle) != std::string::npos;
  return n;
}

/// The assets folder (APPRENTICE_ASSETS_DIR of tests/CMakeLists.txt).
inline const std::string kAssets = APPRENTICE_ASSETS_DIR;

}  // namespace apprentice::cli_test
