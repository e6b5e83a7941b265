#pragma once
// What a batch subcommand is (`apprentice NAME [options]`), and the error plumbing every one
// shares. The general commands live in cli/ (commands.cpp, learn_commands.cpp, ...); each task's
// own commands live in its folder (tasks/NAME/commands.cpp) and reach the executable through the
// registry (tasks/registry.h TaskInfo::commands). See args.h for why this sits in tasks/batch/.

#include <functional>
#include <ostream>
#include <string>
#include <utility>

#include "engine/result.h"
#include "tasks/batch/args.h"

namespace apprentice::tasks::batch {

/// A failed step: printed as one line "apprentice <command>: error: <message>", exit `code`.
struct CommandError {
  std::string message;
  int code = 1;
};

template <typename T>
T Unwrap(Result<T> r) {
  if (!r) throw CommandError{r.error().message};
  return std::move(r).value();
}
inline void Check(const Status& st) {
  if (!st) throw CommandError{st.error().message};
}

/// An option's value as a number; a malformed value is a usage error (exit 2).
inline long long IntArg(const Args& args, const std::string& name, long long lo, long long hi) {
  Result<long long> r = args.GetInt(name, lo, hi);
  if (!r) throw CommandError{r.error().message, 2};
  return *r;
}
inline double DoubleArg(const Args& args, const std::string& name) {
  Result<double> r = args.GetDouble(name);
  if (!r) throw CommandError{r.error().message, 2};
  return *r;
}

/// A subcommand: its declared options (parsing and --help) and its body. The body writes JSON to
/// `out`, human progress to `err`, and throws CommandError on failure.
struct Command {
  CommandSpec spec;
  std::function<int(const Args&, std::ostream& out, std::ostream& err)> run;
};

/// A batch command a task contributes (TaskInfo::commands): `apprentice NAME ...`, listed under
/// its task in `apprentice --help`. Thread contract: a value.
struct TaskCommand {
  std::string name;   ///< "parking-learn" (unique across every command of the executable)
  std::string brief;  ///< one line for `apprentice --help`
  Command command;
};

}  // namespace apprentice::tasks::batch
