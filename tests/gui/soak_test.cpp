// A soak test for every registered task with the real executable (headless EGL): a seeded script of
// random events — clicks and drags anywhere in the window, keys and held keys, menu clicks, the
// wheel, typed text, the task's edits (Task::EditKinds) and commands (its CommandTable, with random
// arguments, or a list of its commands where it has no table yet), and files opened from a corpus
// of the shipped assets and of malformed files — must not crash the workbench, and afterwards its
// document still saves, and the saved files load (or, when the save is refused because the lot was
// left invalid, its autosave keeps the work and opens). A task added to the registry is soaked
// with no new line here.
//
// CI runs 300 events per task (about 3.5 frames an event; 1,000 took 73 s of CPU on the terrain,
// most of it llvmpipe); APPRENTICE_SOAK_EVENTS=10000 runs the full soak, and
// APPRENTICE_SOAK_SEED=N another seed. A failing run leaves its script (soak-TASK-SEED.txt, under
// the test's output folder) to replay with `apprentice --headless --script FILE --out DIR`.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "gui/autosave.h"
#include "run_script.h"
#include "tasks/command_table.h"
#include "tasks/registry.h"

namespace apprentice::gui {
namespace {

namespace fs = std::filesystem;
using tasks::ArgKind;
using tasks::ArgSpec;
using tasks::CommandSpec;
using tasks::CommandTable;

constexpr int kWidth = 800, kHeight = 600;  // the window the soak clicks in (smaller is faster to render)

int EnvInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  return end && *end == '\0' && n > 0 && n < 100000000 ? static_cast<int>(n) : fallback;
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void Write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// a string literal's bytes, NULs included
template <size_t N>
std::string Bytes(const char (&s)[N]) {
  return std::string(s, N - 1);
}

// The files the soak opens, copied into `dir` (a save over an opened file must never reach the
// source tree's assets): every shipped asset, and malformed files made from them. The cases the
// robustness work covers on its own (numbers that overflow a double, deep nesting, invalid UTF-8,
// unbounded streams, huge weights) are its fuzzers' corpus, not this one's.
std::vector<std::string> MakeCorpus(const fs::path& dir) {
  fs::create_directories(dir);
  std::vector<std::string> files;
  const fs::path assets = fs::path(tasks::AssetPath("gridworld/toy-navigation.json")).parent_path().parent_path();
  for (const auto& folder : fs::directory_iterator(assets))
    for (const auto& e : fs::directory_iterator(folder.path())) {
      if (e.path().extension() != ".json" && e.path().extension() != ".osm") continue;
      const fs::path copy = dir / (folder.path().filename().string() + "-" + e.path().filename().string());
      fs::copy_file(e.path(), copy, fs::copy_options::overwrite_existing);
      files.push_back(copy.string());
      const std::string text = Slurp(e.path());
      // truncated at a third: an interrupted download, a full disk
      Write(dir / ("truncated-" + copy.filename().string()), text.substr(0, text.size() / 3));
      files.push_back((dir / ("truncated-" + copy.filename().string())).string());
      // the version of a future program, and values out of range
      std::string future = text;
      if (auto at = future.find("\"version\": 1"); at != std::string::npos) future.replace(at, 12, "\"version\": 99");
      Write(dir / ("future-" + copy.filename().string()), future);
      files.push_back((dir / ("future-" + copy.filename().string())).string());
      std::string bad = text;
      for (const char* key : {"\"width\": ", "\"length\": ", "\"cell_size\": ", "\"rate\": "})
        if (const size_t at = bad.find(key); at != std::string::npos) {
          const size_t value = at + std::string(key).size();
          bad = bad.substr(0, value) + "-" + bad.substr(value);
        }
      Write(dir / ("negative-" + copy.filename().string()), bad);
      files.push_back((dir / ("negative-" + copy.filename().string())).string());
    }
  const std::pair<const char*, std::string> made[] = {
      {"empty.json", ""},
      {"not-json.json", "{ not json"},
      {"array.json", "[1, 2, 3]"},
      {"wrong-format.json", "{\"format\": \"apprentice.somethingelse\", \"version\": 1}"},
      {"no-version.json", "{\"format\": \"apprentice.scenario\"}"},
      {"nulls.json", "{\"format\": null, \"version\": null, \"world\": null, \"lot\": null, \"heights\": null}"},
      {"binary.json", Bytes("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\xff\xff\xff\xff")},
      {"garbage.png", Bytes("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\0\x10\0\0\0\x10\x10\0")},  // a header, no data
      {"empty.png", ""},
      {"text.png", "not a png at all"},
  };
  for (const auto& [name, text] : made) {
    Write(dir / name, text);
    files.push_back((dir / name).string());
  }
  fs::create_directories(dir / "folder.json");  // a directory where a file is expected
  files.push_back((dir / "folder.json").string());
  files.push_back((dir / "missing.json").string());
  return files;
}

struct TaskMoves {
  std::shared_ptr<tasks::Task> task;  // owns `table`
  std::vector<std::string> edits;     // Task::EditKinds
  std::vector<std::string> presets;   // Task::Presets
  const CommandTable* table = nullptr;
  std::vector<std::string> commands;  // the task's own script commands, where it has no table
};

// The tasks whose commands are not declared in a CommandTable yet: their commands as lines.
std::vector<std::string> UntabledCommands(const std::string& id) {
  if (id == "highway")
    return {"highway-style nice", "highway-style nasty", "highway-style middle-lane", "highway-drive start",
            "highway-drive keep", "highway-drive discard", "highway-steer left", "highway-steer right",
            "highway-replay 1", "highway-replay 7", "highway-learned same", "highway-learned unseen", "highway-advance 5",
            "highway-stop"};
  return {};
}

TaskMoves MovesOf(const std::string& id) {
  TaskMoves m;
  m.task = tasks::FindTask(id)->make();
  m.edits = m.task->EditKinds();
  for (const tasks::TaskPreset& p : m.task->Presets()) m.presets.push_back(p.id);
  m.table = m.task->Commands();
  m.commands = UntabledCommands(id);
  return m;
}

// One line of a command of `table`, its arguments drawn at random (small numbers: a command that
// grows with a number is the fuzzers' and the limits' business, not the soak's).
template <class Rng>
std::string RandomCommand(const CommandTable& table, Rng& rng, const std::vector<std::string>& corpus) {
  const auto& specs = table.Specs();
  const CommandSpec& spec = specs[rng() % specs.size()];
  std::string line = spec.name;
  for (const ArgSpec& a : spec.args) {
    if (a.optional && rng() % 2) break;  // an optional one left out leaves the rest out too
    if (!a.keyword.empty()) line += " " + a.keyword;
    std::string word;
    switch (a.kind) {
      case ArgKind::kInt:
      case ArgKind::kNumber: {
        const double lo = std::max(a.min, -5.0), hi = std::min(a.max, lo + 20.0);
        word = std::to_string(static_cast<int>(lo + static_cast<double>(rng() % 1000) / 1000.0 * (hi - lo)));
        break;
      }
      case ArgKind::kOnOff: word = rng() % 2 ? "on" : "off"; break;
      case ArgKind::kChoice: word = a.choices.empty() ? "x" : a.choices[rng() % a.choices.size()]; break;
      case ArgKind::kPathIn: word = "\"" + corpus[rng() % corpus.size()] + "\""; break;
      case ArgKind::kPathOut: word = "soak-out.json"; break;
      case ArgKind::kRest: word = "soak 1 2"; break;
      case ArgKind::kWord: word = rng() % 2 ? "1" : "x"; break;
    }
    line += " " + word;
  }
  return line;
}

// A seeded script of `events` random events on task `id`.
std::string SoakScript(const std::string& id, int events, uint64_t seed, const std::vector<std::string>& corpus) {
  std::mt19937_64 rng(seed);
  auto pick = [&](size_t n) { return static_cast<size_t>(rng() % n); };
  auto range = [&](int lo, int hi) { return lo + static_cast<int>(rng() % static_cast<uint64_t>(hi - lo + 1)); };
  static const char* const kKeys[] = {
      "a", "b", "c", "d", "e", "f", "g", "h", "i", "j", "k", "l", "m", "n", "o", "p", "q", "r", "s", "t", "u", "v",
      "w", "x", "y", "z", "0", "1", "2", "3", "4", "9", "left", "right", "up", "down", "enter", "esc", "tab", "space",
      "backspace", "delete", "home", "end", "pageup", "pagedown", "f1", "ctrl+z", "ctrl+y", "ctrl+shift+z", "ctrl+s",
      "ctrl+o", "ctrl+=", "ctrl+-", "shift+left", "alt+f"};
  static const char* const kHeld[] = {"up", "down", "left", "right", "w", "a", "s", "d", "shift"};
  const TaskMoves moves = MovesOf(id);
  std::ostringstream s;
  s << "# soak of the " << id << " task: " << events << " random events, seed " << seed << "\n";
  s << "task " << id << "\n";
  for (int e = 0; e < events; ++e) {
    if (e % 250 == 249) s << "task " << id << "\n";  // back to it after a Task menu click switched away
    const int kind = range(0, 99);
    const char* button = range(0, 6) == 0 ? " right" : "";
    if (kind < 28) {
      s << "click screen " << range(0, kWidth - 1) << " " << range(0, kHeight - 1) << button << "\n";
    } else if (kind < 42) {
      s << "drag screen " << range(0, kWidth - 1) << " " << range(0, kHeight - 1) << " " << range(0, kWidth - 1) << " "
        << range(0, kHeight - 1) << button << " steps " << range(1, 6) << "\n";
    } else if (kind < 64) {
      s << "key " << kKeys[pick(std::size(kKeys))] << "\n";
    } else if (kind < 68) {
      const char* k = kHeld[pick(std::size(kHeld))];
      s << "keydown " << k << "\nframes " << range(1, 20) << "\nkeyup " << k << "\n";
    } else if (kind < 75) {  // a menu title, then somewhere in the menu it opens
      const int x = range(4, 260);
      s << "click screen " << x << " 9\nclick screen " << x + range(0, 240) << " " << range(20, 360) << "\n";
    } else if (kind < 78) {
      s << "wheel " << range(-3, 3) << "\n";
    } else if (kind < 83 && !moves.edits.empty()) {
      s << "try edit " << moves.edits[pick(moves.edits.size())] << " " << range(0, 1000000) << "\n";
    } else if (kind < 88) {
      if (moves.table && !moves.table->Specs().empty() && (moves.commands.empty() || range(0, 1)))
        s << "try " << RandomCommand(*moves.table, rng, corpus) << "\n";
      else if (!moves.commands.empty())
        s << "try " << moves.commands[pick(moves.commands.size())] << "\n";
    } else if (kind < 93) {
      s << "try open " << (range(0, 3) == 0 ? "demos" : "scenario") << " \"" << corpus[pick(corpus.size())] << "\"\n";
    } else if (kind < 95) {
      static const char* const kText[] = {"soak", "a.json", "x", "..", "soak.png", "1e3", "Ω", ""};
      s << "text \"" << kText[pick(std::size(kText))] << "\"\n";
    } else if (kind < 97) {
      s << (range(0, 1) ? "try undo" : "try redo") << "\n";
    } else if (kind < 98) {
      if (!moves.presets.empty()) s << "try open preset " << moves.presets[pick(moves.presets.size())] << "\n";
    } else {
      s << "frames " << range(1, 30) << "\n";
    }
  }
  // close what is open, go back to the task and save its document
  s << "keyup up\nkeyup down\nkeyup left\nkeyup right\nkey esc esc esc\ntask " << id << "\n";
  s << "try save scenario final-world.json\ntry save demos final-demos.json\n";
  // what a refused save (a lot left invalid) still keeps: the autosave of the work as it is
  s << "autosave recovery 0.01\nframes 3\n";
  return s.str();
}

void SoakTask(const std::string& id) {
  const int events = EnvInt("APPRENTICE_SOAK_EVENTS", 300);
  const int seed = EnvInt("APPRENTICE_SOAK_SEED", 1);
  const std::string name = "soak-" + id + "-" + std::to_string(events) + "-" + std::to_string(seed);
  const fs::path out = fs::path(APPRENTICE_TEST_OUT) / name;
  fs::remove_all(out);
  const std::vector<std::string> corpus = MakeCorpus(out / "corpus");
  const fs::path script = out / ("soak-" + id + "-" + std::to_string(seed) + ".txt");
  Write(script, SoakScript(id, events, static_cast<uint64_t>(seed), corpus));
  // RunScript empties its output folder: the run writes into a sibling one
  const testing::RunResult r = testing::RunScript(script.string(), name + "-run", "", "--headless", std::to_string(kWidth) + "x" + std::to_string(kHeight));
  ASSERT_EQ(r.rc, 0) << "the soak of " << events << " events crashed or failed; replay " << script << "\n" << r.stderr_text;
  ASSERT_TRUE(r.report.is_object()) << "no report";
  EXPECT_TRUE(r.report["ok"].get<bool>());
  std::cout << "[ soak     ] " << id << ": " << events << " events, seed " << seed << ", " << r.report["frames"] << " frames, "
            << r.report["tried_failures"] << " refused commands\n";

  // the document still saves, and what was saved loads into a fresh instance of the task
  const fs::path world = fs::path(r.out) / "final-world.json", demos = fs::path(r.out) / "final-demos.json";
  if (!fs::exists(world)) {
    // refused as invalid (an edited lot can be), never failed: then its autosave keeps it, and opens
    const std::string why = r.report["last_error"].get<std::string>();
    ASSERT_NE(why.find("not saved"), std::string::npos) << "the document did not save: " << why;
    RecoveryScan scan = ScanRecoveries((fs::path(r.out) / "recovery").string(), 1800000000);
    bool kept = false;
    for (const Recovery& rec : scan.found) kept = kept || rec.task_id == id;
    EXPECT_TRUE(kept) << "the save was refused (" << why << ") and no autosave keeps the work";
    std::cout << "[ soak     ] " << id << ": the save was refused (" << why << "); the autosave opened\n";
    return;
  }
  std::unique_ptr<tasks::Task> fresh = tasks::FindTask(id)->make();
  Status opened = fresh->Open(world.string());
  ASSERT_TRUE(opened.ok()) << opened.error().message;
  if (fs::exists(demos)) {
    Status d = fresh->OpenDemonstrations(demos.string());
    EXPECT_TRUE(d.ok()) << d.error().message;
  }
}

class Soak : public ::testing::TestWithParam<std::string> {};

TEST_P(Soak, RandomEventsNeverCrashAndTheDocumentStillSavesAndLoads) { SoakTask(GetParam()); }

std::vector<std::string> TaskIds() {
  std::vector<std::string> ids;
  for (const tasks::TaskInfo& info : tasks::Tasks()) ids.push_back(info.id);
  return ids;
}

INSTANTIATE_TEST_SUITE_P(EveryTask, Soak, ::testing::ValuesIn(TaskIds()), [](const auto& info) {
  std::string name = info.param;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
});

}  // namespace
}  // namespace apprentice::gui
