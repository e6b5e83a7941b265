#include "cli/learn_commands.h"

namespace apprentice::cli {

void AddLearnCommands(std::map<std::string, Command>& /*commands*/) {}

}  // namespace apprentice::cli
