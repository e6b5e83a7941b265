// `apprentice`: the batch subcommands, and (when built with the GUI) the workbench.

#include <iostream>
#include <string>
#include <vector>

#include "cli/commands.h"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return apprentice::cli::RunCli(args, std::cout, std::cerr);
}
