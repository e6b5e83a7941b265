#pragma once
// Script commands as data: each command declares its name, its arguments (kind, range, choices,
// optional with a default) and a one-line help, and the table parses and checks a line's words
// against that declaration before the handler runs. So every command reports a bad argument the
// same way ("tool: expected one of pan, brush, …, got \"x\"", "drag: steps must be an integer in
// [1, 100000], got \"2000000000\""), and `help` texts and the documentation's command list come from
// (or are checked against) one table. Task-agnostic: engine/ only, so tasks can declare their own.
//
// A command's name is one or more words ("fit", "open preset"); a line runs the command whose name
// is the longest prefix of its words. The arguments follow in order:
//   - a required argument takes the next word (missing: an arity error naming the usage);
//   - an optional choice or on/off takes the next word only when it is one of its values, an
//     optional keyword argument ("[steps N]") only when the next word is its keyword, any other
//     optional argument the next word when there is one; an absent one has its default;
//   - a rest-of-line argument takes every word left (at least one unless optional);
//   - words left over are an error.
//
// Thread contract: a table is built once and then only read; Dispatch runs handlers on the
// caller's thread.

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "engine/json_io.h"
#include "engine/result.h"

namespace apprentice::tasks {

/// A script's number: the whole word, finite ("expected a number, got \"x\"" otherwise).
Result<double> ParseNumber(const std::string& word);

enum class ArgKind {
  kWord,     ///< any word
  kInt,      ///< an integer in [min, max] (never wider than int)
  kNumber,   ///< a finite number in [min, max] ((min, max] when min_open)
  kOnOff,    ///< on|off (also true/false, yes/no, 1/0)
  kChoice,   ///< one of `choices`
  kPathIn,   ///< a file to read (resolved by CommandPaths::input)
  kPathOut,  ///< a file or folder to write (resolved by CommandPaths::output)
  kRest,     ///< every word left on the line
};

/// One argument of a command.
struct ArgSpec {
  std::string name;                  ///< as the usage shows it: "FILE", "N", "steps"
  ArgKind kind = ArgKind::kWord;
  std::vector<std::string> choices;  ///< kChoice, in the order help lists them
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;             ///< kNumber: min itself is excluded ("a number > 0")
  bool optional = false;
  std::string default_word;          ///< optional: parsed as if written when absent ("" none)
  std::string keyword;               ///< optional: written as "KEYWORD NAME" ("steps N")

  static ArgSpec Word(std::string name);
  static ArgSpec Int(std::string name, int min = std::numeric_limits<int>::min(),
                     int max = std::numeric_limits<int>::max());
  static ArgSpec Number(std::string name, double min = -std::numeric_limits<double>::infinity(),
                        double max = std::numeric_limits<double>::infinity());
  /// A number > 0.
  static ArgSpec Positive(std::string name);
  static ArgSpec OnOff(std::string name = "on|off");
  static ArgSpec Choice(std::string name, std::vector<std::string> choices);
  static ArgSpec PathIn(std::string name = "FILE");
  static ArgSpec PathOut(std::string name = "FILE");
  static ArgSpec Rest(std::string name);

  /// The same argument, optional, with `default_word` when absent.
  ArgSpec Optional(std::string default_word = "") const;
  /// The same argument, optional, written "KEYWORD NAME" ("[steps N]"); messages and
  /// CommandArgs call it by its keyword.
  ArgSpec Keyword(std::string keyword_word) const;

  /// How the usage line writes it: "FILE", "on|off", "a|b|c", "[SECONDS]", "[steps N]", "NAME …".
  std::string Usage() const;
  /// What a valid value is: "an integer in [1, 100000]", "one of a, b, c", "on or off".
  std::string Describe() const;
  /// Whether `word` is a valid value (the parse, without the message).
  bool Accepts(const std::string& word) const;
};

/// A parsed argument.
struct ArgValue {
  bool present = false;             ///< written on the line (false: absent, default or none)
  std::string word;                 ///< the word as written (or the default); paths unresolved
  double number = 0;                ///< kInt, kNumber
  int integer = 0;                  ///< kInt
  bool on = false;                  ///< kOnOff
  std::string path;                 ///< kPathIn, kPathOut: resolved
  std::vector<std::string> rest;    ///< kRest
};

/// Parses one word as `arg` (no command name in the message): "steps must be an integer in [1,
/// 100000], got \"2000000000\"". Integers are range-checked before the cast, so 1e300 is an error.
Result<ArgValue> ParseArg(const ArgSpec& arg, const std::string& word);

/// How path arguments resolve: inputs against the script's folder, outputs into its output folder
/// (identity when unset).
struct CommandPaths {
  std::function<std::string(const std::string&)> input;
  std::function<std::string(const std::string&)> output;
};

struct CommandSpec;

/// A line parsed against its command: what the handler reads. Asking for an argument the command
/// does not declare is a programming error (APPRENTICE_ASSERT).
class CommandArgs {
 public:
  CommandArgs(const CommandSpec& spec, const std::vector<std::string>& words, std::vector<ArgValue> values)
      : spec_(&spec), words_(&words), values_(std::move(values)) {}

  const CommandSpec& spec() const { return *spec_; }
  /// The whole line, the command's name included.
  const std::vector<std::string>& words() const { return *words_; }

  /// Written on the line (an absent optional argument with a default is not "written").
  bool Has(const std::string& name) const { return Get(name).present; }
  const std::string& Word(const std::string& name) const { return Get(name).word; }
  int Int(const std::string& name) const { return Get(name).integer; }
  double Number(const std::string& name) const { return Get(name).number; }
  bool On(const std::string& name) const { return Get(name).on; }
  const std::string& Path(const std::string& name) const { return Get(name).path; }
  const std::vector<std::string>& Rest(const std::string& name) const { return Get(name).rest; }
  /// By name, or by keyword for a keyword argument.
  const ArgValue& Get(const std::string& name) const;

  /// An Error prefixed with the command's name: "drag: unexpected \"x\"".
  Error Fail(const std::string& message) const;
  /// ParseArg for words a handler reads itself (a rest of line), with the command's name.
  Result<ArgValue> Parse(const ArgSpec& arg, const std::string& word) const;

 private:
  const CommandSpec* spec_;
  const std::vector<std::string>* words_;
  std::vector<ArgValue> values_;
};

/// One command.
struct CommandSpec {
  std::string name;           ///< one or more words: "fit", "open preset"
  std::vector<ArgSpec> args;
  std::string help;           ///< one line: what it does
  std::function<Status(const CommandArgs&)> handler;

  /// "drag SPACE X0 Y0 [screen|world|cell] X1 Y1 [left|right|middle] [steps N]"
  std::string Usage() const;
};

/// See the file comment.
class CommandTable {
 public:
  /// Adds a command; a name already in the table is a programming error.
  CommandTable& Add(CommandSpec spec);

  const std::vector<CommandSpec>& Specs() const { return specs_; }
  /// The command whose name is the longest prefix of `words` (and how many words it uses), or null.
  const CommandSpec* Find(const std::vector<std::string>& words, size_t* name_words = nullptr) const;
  /// Whether some command's name starts with the word `first` ("open" for "open preset").
  bool HasFamily(const std::string& first) const;

  /// Parses `words` against its command; errors name the command and, for arity, its usage.
  Result<CommandArgs> Parse(const std::vector<std::string>& words, const CommandPaths& paths = {}) const;
  /// Parse, then run the handler. Unknown: "unknown command \"x\"" + unknown_hint.
  Status Dispatch(const std::vector<std::string>& words, const CommandPaths& paths = {}) const;

  /// Appended to the unknown-command error (" (see docs/workbench.md)").
  void set_unknown_hint(std::string hint) { unknown_hint_ = std::move(hint); }

  /// One line per command: "USAGE  —  HELP", in the order added.
  std::string Help() const;
  /// [{"name", "usage", "help"}, …] in the order added.
  engine::Json HelpJson() const;

 private:
  std::vector<const CommandSpec*> Family(const std::string& first) const;
  std::string FamilyUsage(const std::string& first) const;

  std::vector<CommandSpec> specs_;
  std::string unknown_hint_;
};

}  // namespace apprentice::tasks
