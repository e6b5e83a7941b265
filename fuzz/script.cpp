// A workbench script (docs/workbench.md, "Script format"): split into words (gui/script_parse.cpp),
// then every word through each kind of typed argument (tasks/command_table.h), as the runner does.
#include "fuzz_input.h"
#include "gui/script_parse.h"
#include "tasks/command_table.h"

using namespace apprentice;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::vector<tasks::ArgSpec> specs = {
      tasks::ArgSpec::Int("N", 1, 100000).Keyword("steps"), tasks::ArgSpec::Int("K", -1000, 1000),
      tasks::ArgSpec::Number("X", 0.5, 3), tasks::ArgSpec::Positive("SECONDS"), tasks::ArgSpec::OnOff(),
      tasks::ArgSpec::Choice("TAB", {"edit", "demos", "weights"}), tasks::ArgSpec::PathIn()};
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto lines = gui::ParseScript(text, "fuzz.txt");
  if (!lines) return fuzz::CheckMessage(lines.error()), 0;
  for (const gui::ScriptLine& line : *lines)
    for (const std::string& word : line.words)
      for (const tasks::ArgSpec& spec : specs) {
        Result<tasks::ArgValue> v = tasks::ParseArg(spec, word);
        if (!v) {
          fuzz::CheckMessage(v.error());
        } else if (spec.kind == tasks::ArgKind::kInt && !(v->integer >= spec.min && v->integer <= spec.max)) {
          std::abort();  // an accepted integer lies in its range (no 1e300 cast to int)
        }
      }
  return 0;
}
