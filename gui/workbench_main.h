#pragma once
// Entry point of the workbench, called by cli/main.cpp for every invocation that is not a batch
// subcommand.

#include <string>
#include <vector>

namespace apprentice::gui {

/// `apprentice` (window on the default scenario), `apprentice FILE.json` (window on a scenario),
/// `apprentice [--headless] --script FILE --out DIR [--size WxH] [--egl-device N] [--scale S]`.
/// Returns the process exit code: 0 ok, 1 script or file error, 2 usage, 3 no GL context/display.
int RunWorkbench(const std::vector<std::string>& args);

/// `apprentice image-diff ACTUAL.png EXPECTED.png [--tolerance PERCENT] [--diff OUT.png]`: the
/// goldens' rule (gui::JudgeImages) for CI scripts. Prints one line ("same: …" or "differ: …");
/// returns 0 when the images count as the same, 1 when they differ, 2 on bad usage or an
/// unreadable file.
int RunImageDiff(const std::vector<std::string>& args);

/// The workbench's part of `apprentice --help`: how to open the window and run a script.
const char* WorkbenchUsage();

}  // namespace apprentice::gui
