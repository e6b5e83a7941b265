#pragma once
// What a subcommand is, and the error plumbing every subcommand shares. Subcommands live in
// files of their own (commands.cpp, learn_commands.cpp, ...) and are listed in commands.cpp.

#include <functional>
#include <ostream>
#include <string>
#include <utility>

#include "cli/args.h"
#include "engine/result.h"

namespace apprentice::cli {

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

}  // namespace apprentice::cli
