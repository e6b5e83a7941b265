#pragma once
// The parking lot's batch subcommands (`parking-record`, `parking-check`, `parking-learn`), listed
// by the registry (tasks/registry.h TaskInfo::commands) and run by the `apprentice` executable.

#include <vector>

#include "tasks/batch/command.h"

namespace apprentice::tasks::parking {

/// The parking lot's batch commands, in the order `apprentice --help` lists them.
std::vector<batch::TaskCommand> BatchCommands();

}  // namespace apprentice::tasks::parking
