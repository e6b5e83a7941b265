// `apprentice`: the batch subcommands, and (when built with the GUI) the workbench.

#include <iostream>
#include <string>
#include <vector>

#include "cli/commands.h"
#ifdef APPRENTICE_WITH_GUI
#include "gui/workbench_main.h"
#endif

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  const bool has_gui_query = args.size() == 1 && args[0] == "--has-gui";
#ifdef APPRENTICE_WITH_GUI
  if (has_gui_query) return 0;
  // the workbench takes no arguments or options only ("--headless ..."); a word is a subcommand
  const bool workbench = args.empty() || (args[0].rfind("--", 0) == 0 && !apprentice::cli::IsBatchInvocation(args));
  if (workbench) return apprentice::gui::RunWorkbench(args);
#else
  if (has_gui_query) return 1;
  if (args.empty()) {
    std::cerr << "apprentice: this build has no workbench (configured with APPRENTICE_GUI=OFF); "
                 "batch commands only, see apprentice --help\n";
    return 2;
  }
#endif
  return apprentice::cli::RunCli(args, std::cout, std::cerr);
}
