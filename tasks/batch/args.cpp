#include "tasks/batch/args.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace apprentice::tasks::batch {

std::string Args::Get(const std::string& name) const {
  if (auto it = values_.find(name); it != values_.end()) return it->second;
  if (auto it = defaults_.find(name); it != defaults_.end()) return it->second;
  return {};
}

Result<double> Args::GetDouble(const std::string& name) const {
  const std::string text = Get(name);
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || errno != 0 || !std::isfinite(x))
    return Error{"--" + name + " expects a number, got \"" + text + "\""};
  return x;
}

Result<long long> Args::GetInt(const std::string& name, long long lo, long long hi) const {
  const std::string text = Get(name);
  errno = 0;
  char* end = nullptr;
  const long long x = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0 || x < lo || x > hi)
    return Error{"--" + name + " expects an integer in [" + std::to_string(lo) + ", " +
                 std::to_string(hi) + "], got \"" + text + "\""};
  return x;
}

Result<Args> CommandSpec::Parse(const std::vector<std::string>& argv) const {
  Args args;
  for (const OptionSpec& o : options_)
    if (!o.default_value.empty()) args.defaults_[o.name] = o.default_value;
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& arg = argv[i];
    if (arg == "--help" || arg == "-h") {
      args.values_.try_emplace("help");
      return args;
    }
    if (arg.rfind("--", 0) != 0) {
      args.positional_.push_back(arg);
      continue;
    }
    std::string name = arg.substr(2);
    std::optional<std::string> inline_value;
    if (const size_t eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const OptionSpec* spec = nullptr;
    for (const OptionSpec& o : options_)
      if (o.name == name) spec = &o;
    if (!spec) return Error{"unknown option --" + name + " (see --help)"};
    if (spec->value_name.empty()) {
      if (inline_value) return Error{"--" + name + " takes no value"};
      args.values_.insert_or_assign(name, std::string("1"));
      continue;
    }
    if (inline_value) {
      args.values_[name] = *inline_value;
    } else {
      if (i + 1 >= argv.size()) return Error{"--" + name + " needs a value (" + spec->value_name + ")"};
      args.values_[name] = argv[++i];
    }
  }
  for (const OptionSpec& o : options_)
    if (o.required && !args.Has(o.name)) return Error{"missing --" + o.name + " " + o.value_name};
  return args;
}

std::string CommandSpec::Help() const {
  std::ostringstream os;
  os << "usage: " << usage_ << "\n\n" << summary_ << "\n";
  if (!options_.empty()) os << "\noptions:\n";
  for (const OptionSpec& o : options_) {
    std::string left = "  --" + o.name + (o.value_name.empty() ? "" : " " + o.value_name);
    if (left.size() < 28) left.resize(28, ' ');
    else left += "\n" + std::string(28, ' ');
    os << left << o.help;
    if (o.required) os << " (required)";
    if (!o.default_value.empty()) os << " [default: " << o.default_value << "]";
    os << "\n";
  }
  os << "  --help                    show this help\n";
  return os.str();
}

}  // namespace apprentice::tasks::batch
