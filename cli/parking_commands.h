#pragma once
// The parking-lot subcommands (`parking-record`, `parking-learn`), kept apart from the others.

#include <map>
#include <string>

#include "cli/command.h"

namespace apprentice::cli {

/// Adds the parking-lot subcommands to `commands`.
void AddParkingCommands(std::map<std::string, Command>& commands);

}  // namespace apprentice::cli
