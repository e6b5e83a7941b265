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

}  // namespace apprentice::gui
