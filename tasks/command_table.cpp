// CommandTable: parsing a line's words against the commands' declared arguments, dispatch, and
// the help it renders (see command_table.h).

#include "tasks/command_table.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "engine/assert.h"
#include "engine/file_io.h"

namespace apprentice::tasks {

namespace {

// a word quoted in a message: bytes that are not UTF-8 become U+FFFD
std::string Quote(const std::string& w) { return "\"" + engine::SanitizeUtf8(w) + "\""; }

std::string FormatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string JoinChoices(const std::vector<std::string>& choices, const char* sep) {
  std::string out;
  for (const std::string& c : choices) out += (out.empty() ? "" : sep) + c;
  return out;
}

std::vector<std::string> SplitWords(const std::string& name) {
  std::vector<std::string> words;
  std::string w;
  for (char c : name) {
    if (c == ' ') {
      if (!w.empty()) words.push_back(w), w.clear();
    } else {
      w.push_back(c);
    }
  }
  if (!w.empty()) words.push_back(w);
  return words;
}

// "[1, 100000]", ">= 0", "> 0", "<= 3" or "" for the whole line
std::string RangeText(const ArgSpec& a, bool integer) {
  const double lo_none = integer ? static_cast<double>(std::numeric_limits<int>::min()) : -HUGE_VAL;
  const double hi_none = integer ? static_cast<double>(std::numeric_limits<int>::max()) : HUGE_VAL;
  const bool lo = a.min > lo_none, hi = a.max < hi_none;
  if (lo && hi) return std::string(a.min_open ? "(" : "[") + FormatNumber(a.min) + ", " + FormatNumber(a.max) + "]";
  if (lo) return std::string(a.min_open ? "> " : ">= ") + FormatNumber(a.min);
  if (hi) return "<= " + FormatNumber(a.max);
  return "";
}

}  // namespace

Result<double> ParseNumber(const std::string& word) {
  // strtod, not std::stod: stod reports a word that is no number by throwing, and such words are
  // common (every script word is tried against its command's numeric arguments); under ASan the
  // throws made the script harness run at ≈ 150 inputs a second
  const char* begin = word.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (word.empty() || end != begin + word.size() || errno == ERANGE || !std::isfinite(v))
    return Error{"expected a number, got \"" + word + "\""};
  return v;
}

// ---- ArgSpec ----

namespace {
ArgSpec Make(std::string name, ArgKind kind) {
  ArgSpec a;
  a.name = std::move(name);
  a.kind = kind;
  return a;
}
}  // namespace

ArgSpec ArgSpec::Word(std::string name) { return Make(std::move(name), ArgKind::kWord); }

ArgSpec ArgSpec::Int(std::string name, int min, int max) {
  ArgSpec a = Make(std::move(name), ArgKind::kInt);
  a.min = min, a.max = max;
  return a;
}

ArgSpec ArgSpec::Number(std::string name, double min, double max) {
  ArgSpec a = Make(std::move(name), ArgKind::kNumber);
  a.min = min, a.max = max;
  return a;
}

ArgSpec ArgSpec::Positive(std::string name) {
  ArgSpec a = Number(std::move(name), 0.0);
  a.min_open = true;
  return a;
}

ArgSpec ArgSpec::OnOff(std::string name) { return Make(std::move(name), ArgKind::kOnOff); }

ArgSpec ArgSpec::Choice(std::string name, std::vector<std::string> choices) {
  APPRENTICE_ASSERT(!choices.empty());
  ArgSpec a = Make(std::move(name), ArgKind::kChoice);
  a.choices = std::move(choices);
  return a;
}

ArgSpec ArgSpec::PathIn(std::string name) { return Make(std::move(name), ArgKind::kPathIn); }
ArgSpec ArgSpec::PathOut(std::string name) { return Make(std::move(name), ArgKind::kPathOut); }
ArgSpec ArgSpec::Rest(std::string name) { return Make(std::move(name), ArgKind::kRest); }

ArgSpec ArgSpec::Optional(std::string default_word_in) const {
  ArgSpec a = *this;
  a.optional = true;
  a.default_word = std::move(default_word_in);
  return a;
}

ArgSpec ArgSpec::Keyword(std::string keyword_word) const {
  ArgSpec a = Optional(default_word);
  a.keyword = std::move(keyword_word);
  return a;
}

std::string ArgSpec::Usage() const {
  std::string u;
  switch (kind) {
    case ArgKind::kChoice: u = JoinChoices(choices, "|"); break;
    case ArgKind::kOnOff: u = "on|off"; break;
    case ArgKind::kRest: u = name + " …"; break;
    default: u = name;
  }
  if (!keyword.empty()) u = keyword + " " + u;
  return optional ? "[" + u + "]" : u;
}

std::string ArgSpec::Describe() const {
  switch (kind) {
    case ArgKind::kInt: {
      const std::string r = RangeText(*this, true);
      return r.empty() ? "an integer" : r[0] == '[' ? "an integer in " + r : "an integer " + r;
    }
    case ArgKind::kNumber: {
      const std::string r = RangeText(*this, false);
      return r.empty() ? "a number" : (r[0] == '[' || r[0] == '(') ? "a number in " + r : "a number " + r;
    }
    case ArgKind::kOnOff: return "on or off";
    case ArgKind::kChoice: return "one of " + JoinChoices(choices, ", ");
    case ArgKind::kPathIn: return "a file to read";
    case ArgKind::kPathOut: return "a file to write";
    case ArgKind::kWord:
    case ArgKind::kRest: return "a word";
  }
  return "a word";
}

bool ArgSpec::Accepts(const std::string& word) const { return ParseArg(*this, word).ok(); }

Result<ArgValue> ParseArg(const ArgSpec& a, const std::string& word) {
  ArgValue v;
  v.present = true;
  v.word = word;
  const std::string& label = a.keyword.empty() ? a.name : a.keyword;
  auto bad = [&]() { return Error{label + " must be " + a.Describe() + ", got " + Quote(word)}; };
  switch (a.kind) {
    case ArgKind::kInt:
    case ArgKind::kNumber: {
      Result<double> x = ParseNumber(word);
      if (!x) return bad();
      // the range is checked on the double, so the cast below is always defined
      const bool below = a.min_open ? *x <= a.min : *x < a.min;
      if (below || *x > a.max) return bad();
      if (a.kind == ArgKind::kInt) {
        if (*x != std::floor(*x) || *x < std::numeric_limits<int>::min() || *x > std::numeric_limits<int>::max()) return bad();
        v.integer = static_cast<int>(*x);
      }
      v.number = *x;
      return v;
    }
    case ArgKind::kOnOff:
      if (word == "on" || word == "true" || word == "yes" || word == "1") return v.on = true, v;
      if (word == "off" || word == "false" || word == "no" || word == "0") return v.on = false, v;
      if (a.name == "on|off") return Error{"expected on or off, got " + Quote(word)};
      return bad();
    case ArgKind::kChoice:
      if (std::find(a.choices.begin(), a.choices.end(), word) != a.choices.end()) return v;
      return Error{"expected one of " + JoinChoices(a.choices, ", ") + ", got " + Quote(word)};
    case ArgKind::kPathIn:
    case ArgKind::kPathOut:
      v.path = word;
      return v;
    case ArgKind::kRest:
      v.rest = {word};
      return v;
    case ArgKind::kWord:
      return v;
  }
  return v;
}

// ---- CommandArgs ----

const ArgValue& CommandArgs::Get(const std::string& name) const {
  for (size_t i = 0; i < spec_->args.size(); ++i)
    if (spec_->args[i].name == name) return values_[i];
  for (size_t i = 0; i < spec_->args.size(); ++i)
    if (spec_->args[i].keyword == name) return values_[i];
  APPRENTICE_ASSERT(!"the command declares no such argument");
  return values_.front();
}

Error CommandArgs::Fail(const std::string& message) const { return Error{spec_->name + ": " + message}; }

Result<ArgValue> CommandArgs::Parse(const ArgSpec& arg, const std::string& word) const {
  Result<ArgValue> v = ParseArg(arg, word);
  if (!v) return Fail(v.error().message);
  return v;
}

// ---- CommandSpec ----

std::string CommandSpec::Usage() const {
  std::string u = name;
  for (const ArgSpec& a : args) {
    u += ' ';  // (one append each: GCC 12 warns falsely about `u += " " + …`)
    u += a.Usage();
  }
  return u;
}

// ---- CommandTable ----

CommandTable& CommandTable::Add(CommandSpec spec) {
  APPRENTICE_ASSERT(!spec.name.empty() && spec.handler);
  for (const CommandSpec& s : specs_) APPRENTICE_ASSERT(s.name != spec.name);
  for (size_t i = 0; i < spec.args.size(); ++i)
    APPRENTICE_ASSERT(spec.args[i].kind != ArgKind::kRest || i + 1 == spec.args.size());  // rest comes last
  specs_.push_back(std::move(spec));
  return *this;
}

const CommandSpec* CommandTable::Find(const std::vector<std::string>& words, size_t* name_words) const {
  const CommandSpec* best = nullptr;
  size_t best_n = 0;
  for (const CommandSpec& s : specs_) {
    const std::vector<std::string> name = SplitWords(s.name);
    if (name.size() > words.size() || name.size() <= best_n) continue;
    if (std::equal(name.begin(), name.end(), words.begin())) best = &s, best_n = name.size();
  }
  if (name_words) *name_words = best_n;
  return best;
}

std::vector<const CommandSpec*> CommandTable::Family(const std::string& first) const {
  std::vector<const CommandSpec*> out;
  for (const CommandSpec& s : specs_) {
    const std::vector<std::string> name = SplitWords(s.name);
    if (!name.empty() && name[0] == first) out.push_back(&s);
  }
  return out;
}

bool CommandTable::HasFamily(const std::string& first) const { return !Family(first).empty(); }

std::string CommandTable::FamilyUsage(const std::string& first) const {
  std::string u;
  for (const CommandSpec* s : Family(first)) u += (u.empty() ? "" : " | ") + s->Usage();
  return u;
}

Result<CommandArgs> CommandTable::Parse(const std::vector<std::string>& words, const CommandPaths& paths) const {
  if (words.empty()) return Error{"empty command"};
  size_t at = 0;
  const CommandSpec* spec = Find(words, &at);
  if (!spec) {
    const std::vector<const CommandSpec*> family = Family(words[0]);
    if (family.empty()) return Error{"unknown command " + Quote(words[0]) + unknown_hint_};
    // "open bogus": name the subcommands there are
    std::vector<std::string> subs;
    for (const CommandSpec* s : family) {
      const std::vector<std::string> name = SplitWords(s->name);
      if (name.size() > 1 && std::find(subs.begin(), subs.end(), name[1]) == subs.end()) subs.push_back(name[1]);
    }
    const std::string got = words.size() > 1 ? "got " + Quote(words[1]) : "got nothing";
    return Error{words[0] + ": expected one of " + JoinChoices(subs, ", ") + ", " + got + " (usage: " + FamilyUsage(words[0]) + ")"};
  }
  const std::string usage = " (usage: " + FamilyUsage(SplitWords(spec->name)[0]) + ")";
  auto fail = [&](const std::string& m) { return Error{spec->name + ": " + m}; };
  // a bare command with subcommands ("learn N" beside "learn run"): a bad first word names both
  const bool has_subcommands = SplitWords(spec->name).size() == 1 && Family(spec->name).size() > 1;
  std::vector<ArgValue> values(spec->args.size());
  for (size_t i = 0; i < spec->args.size(); ++i) {
    const ArgSpec& a = spec->args[i];
    ArgValue& v = values[i];
    const bool left = at < words.size();
    if (a.kind == ArgKind::kRest) {
      if (!left && !a.optional) return fail("missing " + a.name + usage);
      v.present = left;
      v.rest.assign(words.begin() + static_cast<std::ptrdiff_t>(at), words.end());
      at = words.size();
      continue;
    }
    std::string word;
    bool take = left;
    if (a.optional && left) {
      if (!a.keyword.empty()) take = words[at] == a.keyword && at + 1 < words.size();
      else if (a.kind == ArgKind::kChoice || a.kind == ArgKind::kOnOff) take = a.Accepts(words[at]);
    }
    if (take) {
      if (!a.keyword.empty()) ++at;
      word = words[at++];
    } else if (a.optional) {
      if (a.default_word.empty()) continue;
      word = a.default_word;
    } else {
      return fail("missing " + a.name + usage);
    }
    Result<ArgValue> parsed = ParseArg(a, word);
    if (!parsed) {
      if (has_subcommands && i == 0) {
        std::string subs;
        for (const CommandSpec* s : Family(spec->name))
          if (s != spec) subs += SplitWords(s->name)[1] + ", ";
        return fail("expected " + subs + "or " + a.name + " (" + a.Describe() + "), got " + Quote(word));
      }
      return fail(parsed.error().message);
    }
    v = std::move(*parsed);
    v.present = take;
    if (a.kind == ArgKind::kPathIn && paths.input) v.path = paths.input(v.word);
    if (a.kind == ArgKind::kPathOut && paths.output) v.path = paths.output(v.word);
  }
  if (at < words.size()) return fail("unexpected " + Quote(words[at]) + usage);
  return CommandArgs(*spec, words, std::move(values));
}

Status CommandTable::Dispatch(const std::vector<std::string>& words, const CommandPaths& paths) const {
  Result<CommandArgs> args = Parse(words, paths);
  if (!args) return args.error();
  return args->spec().handler(*args);
}

std::string CommandTable::Help() const {
  std::string out;
  for (const CommandSpec& s : specs_) out += s.Usage() + "  —  " + s.help + "\n";
  return out;
}

engine::Json CommandTable::HelpJson() const {
  engine::Json list = engine::Json::array();
  for (const CommandSpec& s : specs_) list.push_back({{"name", s.name}, {"usage", s.Usage()}, {"help", s.help}});
  return list;
}

}  // namespace apprentice::tasks
