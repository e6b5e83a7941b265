#pragma once
// `apprentice imitate`: behavioural cloning and the DAgger family on any task that offers an
// Environment (tasks/imitation_run.h), headless, with a scripted person for HG-DAgger.

#include <map>
#include <string>

#include "tasks/batch/command.h"

namespace apprentice::cli {

/// Adds `imitate` to `commands`.
void AddImitateCommand(std::map<std::string, tasks::batch::Command>& commands);

}  // namespace apprentice::cli
