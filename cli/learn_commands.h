#pragma once
// The learning subcommands (`learn`, `evaluate`, `reproduce`), kept apart from the foundation's commands.

#include <map>
#include <string>

#include "tasks/batch/command.h"

namespace apprentice::cli {

/// Adds the learning subcommands to `commands`.
void AddLearnCommands(std::map<std::string, tasks::batch::Command>& commands);

/// Adds `reproduce` (Abbeel & Ng 2004's Fig. 3 and Fig. 4; cli/reproduce_command.cpp).
void AddReproduceCommand(std::map<std::string, tasks::batch::Command>& commands);

}  // namespace apprentice::cli
