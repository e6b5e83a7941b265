#pragma once
// The terrain/quadruped batch subcommands (`terrain-generate`, `terrain-learn`,
// `terrain-evaluate`, `terrain-convert`), listed by the registry (tasks/registry.h
// TaskInfo::commands) and run by the `apprentice` executable.

#include <vector>

#include "tasks/batch/command.h"

namespace apprentice::tasks::terrain {

/// The terrain's batch commands, in the order `apprentice --help` lists them.
std::vector<batch::TaskCommand> BatchCommands();

}  // namespace apprentice::tasks::terrain
