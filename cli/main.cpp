// `apprentice`: the batch subcommands, and (when built with the GUI) the workbench.

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cli/commands.h"
#ifdef APPRENTICE_WITH_GUI
#include "gui/workbench_main.h"
#endif

namespace {
// a first argument that is not a command but a file (or a .json name, so a missing one gets the
// workbench's "cannot open" rather than "unknown command")
[[maybe_unused]] bool LooksLikeDocument(const std::string& word) {
  std::error_code ec;
  return (word.size() > 5 && word.compare(word.size() - 5, 5, ".json") == 0) ||
         std::filesystem::is_regular_file(word, ec) || word.find('/') != std::string::npos;
}
}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  const bool has_gui_query = args.size() == 1 && args[0] == "--has-gui";
#ifdef APPRENTICE_WITH_GUI
  if (has_gui_query) return 0;
  if (!args.empty() && args[0] == "image-diff") return apprentice::gui::RunImageDiff(args);
  if (args.size() == 1 && (args[0] == "--help" || args[0] == "-h" || args[0] == "help"))
    std::cout << apprentice::gui::WorkbenchUsage() << "\n";  // then the batch subcommands
  // the workbench takes no arguments, options ("--headless ...") or a document to open
  // (`apprentice scenario.json`, docs/workbench.md); any other first word is a subcommand
  const bool batch = apprentice::cli::IsBatchInvocation(args);
  const bool workbench = args.empty() || (!batch && (args[0].rfind("--", 0) == 0 || LooksLikeDocument(args[0])));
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
