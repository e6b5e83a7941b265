#pragma once
// Scripted sessions (docs/workbench.md): a text file of input events (mouse and keys, in screen,
// world or cell coordinates) and commands (open, tool, weights, overlay, screenshot, ...) run
// through the same App::Frame a person drives. Writes PNG screenshots and a JSON report; any
// error stops the script with its line number.
//
// The runner, the script's words and its frames are here (gui/script.cpp); the general commands
// are a tasks::CommandTable (gui/script_commands.cpp), tried after the active task's own
// (Task::Command); the report is gui/script_report.cpp.

#include <string>
#include <vector>

#include "engine/json_io.h"
#include "engine/result.h"
#include "gui/script_parse.h"
#include "gui/app.h"
#include "tasks/command_table.h"

namespace apprentice::gui {

/// Where a script reads and writes.
struct ScriptOptions {
  std::string script_path;  ///< relative input paths are resolved against its folder
  std::string out_dir;      ///< screenshots, saved files and report.json go here (created)
};

class ScriptRunner;

/// The general script commands (docs/workbench.md's list), running on `runner`. With null, the
/// table is for its names, usages and help only: its handlers must not run.
tasks::CommandTable ScriptCommandTable(ScriptRunner* runner);

/// Runs a script on `app`. UI thread only.
class ScriptRunner {
 public:
  ScriptRunner(App& app, ScriptOptions options);
  ScriptRunner(const ScriptRunner&) = delete;  // its command table points at it
  ScriptRunner& operator=(const ScriptRunner&) = delete;
  /// Runs every line; on failure the error is "FILE:LINE: message". The report is written either way.
  Status Run(const std::vector<ScriptLine>& lines);
  /// The report as JSON (also written to out_dir/report.json by Run).
  engine::Json Report() const;

 private:
  friend tasks::CommandTable ScriptCommandTable(ScriptRunner* runner);

  Status Execute(const ScriptLine& line);
  void Advance(int n);  // runs n frames with the scripted input
  Status Frames(int n);  // Advance, as a Status for `return Frames(1);`
  // the screen position of (x, y) in `space`: "screen" pixels, "world" units or "cell" centres
  Status MoveTo(const std::string& space, double x, double y, float* sx, float* sy) const;
  Status Screenshot(const std::string& name, int line);
  std::string InputPath(const std::string& p) const;
  std::string OutputPath(const std::string& p) const;

  App& app_;
  ScriptOptions options_;
  ScriptedInput input_;
  tasks::CommandTable commands_;  // ScriptCommandTable(this)
  tasks::CommandPaths paths_;     // InputPath, OutputPath
  int line_ = 0;                  // the line being run (screenshots record it)
  bool list_commands_ = false;    // `commands`: the report lists the table
  int tried_failures_ = 0;        // commands of `try` that failed
  struct Shot {
    std::string name, file;
    int line = 0;
    int64_t frame = 0;
    engine::Json state;  // what the report would have said then (StateAtScreenshot)
  };
  // the active task's section and the learner's state, for the report's screenshot entries
  engine::Json StateAtScreenshot() const;
  /// The last frame's layout (App::Geometry) and what it cut off (App::LayoutProblems).
  engine::Json LayoutJson() const;
  std::vector<Shot> shots_;
  engine::Json layouts_ = engine::Json::array();  // `layout NAME`: the frame's layout under a name
  struct Bench {
    int frames = 0;
    double median_ms = 0, p99_ms = 0, max_ms = 0, mean_ms = 0, ui_median_ms = 0, render_median_ms = 0;
    int64_t uploads = 0;
    std::string variant;        // "plain", "replan", "learn"
    std::string learner;        // learn: the learner that iterated meanwhile
    std::string learner_state;  // learn: its state after the frames
    int iterations = 0;         // learn: iterations it published during the frames
  };
  std::vector<Bench> benches_;
  std::string error_;
  int error_line_ = 0;
  int lines_run_ = 0;
};

/// Median and 99th percentile of `ms` (nearest-rank); zeros when empty.
void Percentiles(std::vector<double> ms, double* median, double* p99, double* max);

}  // namespace apprentice::gui
