// Issue 19: the fuzz harnesses' seed corpora (fuzz/corpus/NAME/, docs/robustness.md) replayed
// through the workbench, headless (EGL), with the real executable — under ASan + UBSan in
// `./build.sh test`, where a read past a buffer or a leak in an open path fails the run.
//
// Every corpus file is opened with `try open scenario` or `try open demos` in the task that reads
// it (the corpora of documents no task opens — learning results, imitation data sets and policies,
// autosave info, plain JSON — go to the first task's scenario open, the same parser with a wrong
// document). Whether a file should open is asked of a fresh instance of the task in this process;
// where it should not, the workbench's last error must name the file, and the document saved
// before and after the open must be the same bytes (a failed open keeps the document). The script
// corpus files that are not also tests/gui/scripts or assets/scripts (which run as themselves)
// each run as a script: a message or success, never a crash.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "run_script.h"
#include "tasks/registry.h"
#include "tasks/task.h"

namespace apprentice::gui::testing {
namespace {

namespace fs = std::filesystem;

const fs::path kCorpus = fs::path(APPRENTICE_SOURCE_DIR) / "fuzz" / "corpus";

// which task opens which corpus, and how ("" task: the first registered task)
struct CorpusUse {
  const char* corpus;
  const char* task;
  bool demos;  // `open demos` (else `open scenario`)
};
constexpr CorpusUse kUses[] = {
    {"gridworld_scenario", "gridworld", false},     {"gridworld_demonstrations", "gridworld", true},
    {"json_document", "", false},                   {"learning_result", "", false},
    {"imitation_dataset", "", false},               {"imitation_policy", "", false},
    {"autosave_info", "", false},                   {"parking_lot", "parking-lot", false},
    {"parking_demonstrations", "parking-lot", true}, {"terrain", "terrain", false},
    {"terrain_png", "terrain", false},              {"terrain_demonstration", "terrain", true},
    {"routes_osm", "routes", false},
};

std::string Bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<fs::path> FilesIn(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string Quoted(const fs::path& p) { return "\"" + p.string() + "\""; }

// one open of the replay, with what a fresh task instance made of the same file
struct Open {
  std::string task, corpus;
  fs::path file;
  bool demos = false;
  bool should_open = false;
  int index = 0;  // its before-N / after-N saves
};

TEST(CorpusReplay, EveryFuzzCorpusFileOpensOrIsRefusedWithTheDocumentKept) {
  const fs::path copies = fs::path(APPRENTICE_TEST_OUT) / "corpus-replay-files";
  const std::string name = "corpus-replay";
  const fs::path out = fs::path(APPRENTICE_TEST_OUT) / name;
  fs::remove_all(copies);
  fs::create_directories(copies);
  const std::string first_task = tasks::Tasks().front().id;

  // the opens, task by task; each file copied under a unique name (a save never reaches fuzz/,
  // and the last error names this open's file and no other)
  std::vector<Open> opens;
  std::vector<std::string> task_order;
  for (const CorpusUse& use : kUses) {
    const std::string task = *use.task ? use.task : first_task;
    ASSERT_NE(tasks::FindTask(task), nullptr) << task;
    ASSERT_TRUE(fs::is_directory(kCorpus / use.corpus)) << (kCorpus / use.corpus) << " is gone: update kUses";
    if (std::find(task_order.begin(), task_order.end(), task) == task_order.end()) task_order.push_back(task);
    fs::create_directories(copies / use.corpus);
    for (const fs::path& f : FilesIn(kCorpus / use.corpus)) {
      Open o{task, use.corpus, copies / use.corpus / (std::string(use.corpus) + "-" + f.filename().string()), use.demos};
      fs::copy_file(f, o.file, fs::copy_options::overwrite_existing);
      opens.push_back(o);
    }
  }
  // every corpus folder is replayed (a new harness's corpus needs a line in kUses), except the scripts
  for (const auto& e : fs::directory_iterator(kCorpus)) {
    const std::string corpus = e.path().filename().string();
    if (corpus == "script") continue;
    EXPECT_TRUE(std::any_of(std::begin(kUses), std::end(kUses), [&](const CorpusUse& u) { return corpus == u.corpus; }))
        << "fuzz/corpus/" << corpus << " is not replayed: add it to kUses";
  }

  // the script: per task, its first preset saved as the base; per file, the document saved before
  // and after the open, and the base reopened after a file that opened
  std::ostringstream s;
  int index = 0;
  for (const std::string& task : task_order) {
    std::unique_ptr<tasks::Task> probe = tasks::FindTask(task)->make();
    const std::vector<tasks::TaskPreset> presets = probe->Presets();
    ASSERT_FALSE(presets.empty()) << task;
    const fs::path base = out / ("base-" + task + ".json");
    s << "task " << task << "\nopen preset " << presets.front().id << "\nsave scenario " << Quoted(base) << "\n";
    for (Open& o : opens) {
      if (o.task != task) continue;
      std::unique_ptr<tasks::Task> fresh = tasks::FindTask(task)->make();
      ASSERT_TRUE(fresh->OpenPreset(presets.front().id).ok()) << task;
      const Status opened = o.demos ? fresh->OpenDemonstrations(o.file.string()) : fresh->Open(o.file.string());
      o.should_open = opened.ok();
      if (!opened.ok())
        EXPECT_NE(opened.error().message.find(o.file.filename().string()), std::string::npos)
            << o.file << ": the message does not name the file: " << opened.error().message;
      o.index = index++;
      s << "save scenario before-" << o.index << ".json\ntry save demos before-" << o.index << ".demos.json\n";
      s << "try open " << (o.demos ? "demos " : "scenario ") << Quoted(o.file) << "\n";
      if (!o.should_open) {
        s << "expect json last_error contains " << o.file.filename().string() << "\n";
        s << "save scenario after-" << o.index << ".json\ntry save demos after-" << o.index << ".demos.json\n";
      } else {
        s << "open scenario " << Quoted(base) << "\n";
      }
    }
  }
  const fs::path script = copies / "corpus-replay.txt";
  std::ofstream(script) << s.str();

  const RunResult r = RunScript(script.string(), name, "", "--headless", "640x480");
  ASSERT_EQ(r.rc, 0) << "the replay crashed or an expectation failed; replay " << script << "\n" << r.stderr_text;
  ASSERT_TRUE(r.report.is_object()) << "no report";
  EXPECT_TRUE(r.report["ok"].get<bool>());
  int refused = 0;
  for (const Open& o : opens) {
    if (o.should_open) continue;
    ++refused;
    const fs::path before = out / ("before-" + std::to_string(o.index) + ".json");
    const fs::path after = out / ("after-" + std::to_string(o.index) + ".json");
    ASSERT_TRUE(fs::exists(before) && fs::exists(after)) << o.file;
    EXPECT_EQ(Bytes(before), Bytes(after)) << o.file << ": the refused open changed the " << o.task << " document";
    const fs::path demos_before = out / ("before-" + std::to_string(o.index) + ".demos.json");
    const fs::path demos_after = out / ("after-" + std::to_string(o.index) + ".demos.json");
    EXPECT_EQ(fs::exists(demos_before), fs::exists(demos_after)) << o.file;
    if (fs::exists(demos_before) && fs::exists(demos_after))
      EXPECT_EQ(Bytes(demos_before), Bytes(demos_after)) << o.file << ": the refused open changed the demonstrations";
  }
  // the corpora are mostly the bad cases of issue 19: most files must be refused, some open
  EXPECT_GT(refused, static_cast<int>(opens.size()) / 2) << opens.size() << " files";
  EXPECT_LT(refused, static_cast<int>(opens.size()));
  std::cout << "[ replay   ] " << opens.size() << " corpus files, " << refused << " refused with the document kept, "
            << r.report["tried_failures"] << " refused commands\n";
}

// the script corpus: each file that is not also a script the headless tests run as itself
TEST(CorpusReplay, EveryScriptCorpusFileRunsToAMessageOrTheEnd) {
  const fs::path source = fs::path(APPRENTICE_SOURCE_DIR);
  int ran = 0;
  for (const fs::path& f : FilesIn(kCorpus / "script")) {
    const std::string file = f.filename().string();
    if (fs::exists(source / "tests" / "gui" / "scripts" / file) || fs::exists(source / "assets" / "scripts" / file)) continue;
    ++ran;
    const RunResult r = RunScript(f.string(), "corpus-script-" + f.stem().string(), "", "--headless", "640x480");
    EXPECT_TRUE(r.rc == 0 || r.rc == 1) << file << ": rc " << r.rc << "\n" << r.stderr_text;
    EXPECT_EQ(r.stderr_text.find("Sanitizer"), std::string::npos) << file << "\n" << r.stderr_text;
    EXPECT_EQ(r.stderr_text.find("runtime error"), std::string::npos) << file << "\n" << r.stderr_text;
    if (r.rc == 0) {
      ASSERT_TRUE(r.report.is_object()) << file << ": no report";
      EXPECT_TRUE(r.report["ok"].get<bool>()) << file;
    } else {
      // SCRIPT:LINE: message; a script that does not parse stops before it runs, with no report
      EXPECT_NE(r.stderr_text.find(file + ":"), std::string::npos) << file << ": the message names no script line\n"
                                                                    << r.stderr_text;
      if (r.report.is_object()) EXPECT_FALSE(r.report["ok"].get<bool>()) << file;
    }
  }
  EXPECT_GT(ran, 0) << "no script corpus file of its own";
}

}  // namespace
}  // namespace apprentice::gui::testing
