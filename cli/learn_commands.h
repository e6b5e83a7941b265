#pragma once
// The learning subcommands (`learn`, `evaluate`), kept apart from the foundation's commands.

#include <map>
#include <string>

#include "tasks/batch/command.h"

namespace apprentice::cli {

/// Adds the learning subcommands to `commands`.
void AddLearnCommands(std::map<std::string, tasks::batch::Command>& commands);

}  // namespace apprentice::cli
