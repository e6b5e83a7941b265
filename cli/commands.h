#pragma once
// The batch subcommands of `apprentice` (no GL): JSON on stdout, progress on stderr, a non-zero
// exit and a one-line message on error.

#include <ostream>
#include <string>
#include <vector>

namespace apprentice::cli {

/// Runs `apprentice <argv...>` (argv excludes the program name). Returns the exit code:
/// 0 success, 1 failure (bad input, I/O), 2 usage error.
int RunCli(const std::vector<std::string>& argv, std::ostream& out, std::ostream& err);

/// True when argv names a batch subcommand (or --help/--version), i.e. no GUI is needed.
bool IsBatchInvocation(const std::vector<std::string>& argv);

}  // namespace apprentice::cli
