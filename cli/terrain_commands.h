#pragma once
// The terrain/quadruped subcommands (`terrain-generate`, `terrain-learn`, `terrain-evaluate`,
// `terrain-convert`), kept apart from the others.

#include <map>
#include <string>

#include "cli/command.h"

namespace apprentice::cli {

/// Adds the terrain subcommands to `commands`.
void AddTerrainCommands(std::map<std::string, Command>& commands);

}  // namespace apprentice::cli
