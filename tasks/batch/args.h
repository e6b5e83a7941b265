#pragma once
// A small declarative command-line parser: each batch subcommand declares its options, which give
// both the parsing and the --help text.
//
// Why tasks/batch/: each task contributes its own batch commands (tasks/NAME/commands.cpp, listed
// by tasks/registry.h), so their plumbing must sit at or below tasks/ and must not depend on cli/
// (the executable, which depends on every task). engine/ is mathematics only and has no business
// with command lines, so the lowest sensible layer is the task API itself (apprentice_task_api,
// beside command_table.h, which does the same job for script commands). No GL, no ImGui.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/result.h"

namespace apprentice::tasks::batch {

struct OptionSpec {
  OptionSpec(std::string name_, std::string value_name_, std::string help_,
             std::string default_value_ = "", bool required_ = false)
      : name(std::move(name_)), value_name(std::move(value_name_)), help(std::move(help_)),
        default_value(std::move(default_value_)), required(required_) {}
  std::string name;        ///< without the leading "--"
  std::string value_name;  ///< empty: a flag without a value
  std::string help;
  std::string default_value;  ///< shown in --help; empty: none
  bool required = false;
};

/// Parsed options of one subcommand. Thread contract: a value.
class Args {
 public:
  bool Has(const std::string& name) const { return values_.count(name) > 0; }
  /// The value given, else the declared default.
  std::string Get(const std::string& name) const;
  Result<double> GetDouble(const std::string& name) const;
  Result<long long> GetInt(const std::string& name, long long lo, long long hi) const;
  const std::vector<std::string>& Positional() const { return positional_; }

 private:
  friend class CommandSpec;
  std::map<std::string, std::string> values_;
  std::map<std::string, std::string> defaults_;
  std::vector<std::string> positional_;
};

class CommandSpec {
 public:
  CommandSpec(std::string usage, std::string summary, std::vector<OptionSpec> options)
      : usage_(std::move(usage)), summary_(std::move(summary)), options_(std::move(options)) {}
  /// Parses argv after the subcommand name. "--help" yields an Args with Has("help").
  Result<Args> Parse(const std::vector<std::string>& argv) const;
  std::string Help() const;

 private:
  std::string usage_;
  std::string summary_;
  std::vector<OptionSpec> options_;
};

}  // namespace apprentice::tasks::batch
