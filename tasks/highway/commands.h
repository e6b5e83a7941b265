#pragma once
// The highway's batch subcommands (`highway-record`, `highway-table`), listed by the registry
// (tasks/registry.h TaskInfo::commands) and run by the `apprentice` executable.

#include <vector>

#include "tasks/batch/command.h"

namespace apprentice::tasks::highway {

/// The highway's batch commands, in the order `apprentice --help` lists them.
std::vector<batch::TaskCommand> BatchCommands();

}  // namespace apprentice::tasks::highway
