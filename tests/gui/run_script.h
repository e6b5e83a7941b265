#pragma once
// Runs the real executable on a script from tests/gui/scripts (headless EGL by default) and reads
// back what it left: the exit status, stderr and report.json. Shared by the headless test files.

#include <nlohmann/json.hpp>
#include <string>

namespace apprentice::gui::testing {

/// What one scripted run left behind.
struct RunResult {
  int rc = -1;
  std::string out;          ///< its output folder (APPRENTICE_TEST_OUT/NAME)
  std::string stderr_text;
  nlohmann::json report;    ///< report.json (discarded when absent or not JSON)
};

/// The whole file (empty when it cannot be read).
std::string Slurp(const std::string& path);

/// Runs SCRIPT (under tests/gui/scripts, or an absolute path) into a fresh APPRENTICE_TEST_OUT/NAME, inside that folder (so paths typed into the
/// UI's file dialogs land there too), with `prefix` before the executable (e.g. "xvfb-run -a ")
/// and `mode` ("--headless", or "" for a window), in a window of `size` pixels.
RunResult RunScript(const std::string& script, const std::string& name, const std::string& prefix = "",
                    const std::string& mode = "--headless", const std::string& size = "1280x800");

}  // namespace apprentice::gui::testing
