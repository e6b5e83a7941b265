// The script runner (docs/workbench.md, "Script format"): running a script's lines (split into
// words by gui/script_parse.cpp) through the active task's commands and then the general command table
// (gui/script_commands.cpp), the frames that every input event runs, screenshots and paths.

#include "gui/script.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "engine/json_io.h"
#include "gui/image_io.h"

namespace apprentice::gui {

namespace fs = std::filesystem;

namespace {

Error Fail(const std::string& message) { return Error{message}; }

bool ValidName(const std::string& n) {
  if (n.empty() || n.size() > 80) return false;
  return std::all_of(n.begin(), n.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'; }) &&
         n.find("..") == std::string::npos;
}

}  // namespace

void Percentiles(std::vector<double> ms, double* median, double* p99, double* max) {
  *median = *p99 = *max = 0;
  if (ms.empty()) return;
  std::sort(ms.begin(), ms.end());
  auto rank = [&](double q) { return ms[std::min(ms.size() - 1, static_cast<size_t>(std::ceil(q * ms.size())) - 1)]; };
  *median = rank(0.5);
  *p99 = rank(0.99);
  *max = ms.back();
}

ScriptRunner::ScriptRunner(App& app, ScriptOptions options)
    : app_(app), options_(std::move(options)), commands_(ScriptCommandTable(this)) {
  paths_ = {[this](const std::string& p) { return InputPath(p); }, [this](const std::string& p) { return OutputPath(p); }};
  // the pointer starts outside the window, so nothing is hovered until the script moves it
  input_.mouse_x = -1e6f;
  input_.mouse_y = -1e6f;
  app_.settings().show_timings = false;  // a golden must not depend on how loaded the machine was
}

std::string ScriptRunner::InputPath(const std::string& p) const {
  if (fs::path(p).is_absolute()) return p;
  return (fs::path(options_.script_path).parent_path() / p).lexically_normal().string();
}

std::string ScriptRunner::OutputPath(const std::string& p) const {
  if (fs::path(p).is_absolute()) return p;
  return (fs::path(options_.out_dir) / p).lexically_normal().string();
}

void ScriptRunner::Advance(int n) {
  for (int i = 0; i < n; ++i) {
    app_.Frame(&input_);
    input_.wheel = 0;
    input_.text.clear();
  }
}

Status ScriptRunner::Frames(int n) {
  Advance(n);
  return Status::Ok();
}

Status ScriptRunner::MoveTo(const std::string& space, double x, double y, float* sx, float* sy) const {
  if (space == "screen") {
    *sx = static_cast<float>(x), *sy = static_cast<float>(y);
    return Status::Ok();
  }
  Vec2 world{static_cast<float>(x), static_cast<float>(y)};
  if (space == "cell") world = {world.x + 0.5f, world.y + 0.5f};
  else if (space != "world") return Fail("expected screen, world or cell, got \"" + space + "\"");
  Workspace& ws = const_cast<App&>(app_).workspace();
  if (space == "cell") {  // a cell outside the world is a mistake in the script, not a click on nothing
    const auto [lo, hi] = ws.active().Bounds();
    if (!(world.x > lo.x && world.x < hi.x && world.y > lo.y && world.y < hi.y)) {
      std::ostringstream m;
      m << "cell " << x << " " << y << " is outside the world (" << ws.TaskId() << ": " << lo.x << " to " << hi.x << " by " << lo.y
        << " to " << hi.y << ")";
      return Fail(m.str());
    }
  }
  const Vec2 s = ws.camera().WorldToScreen(world);
  *sx = s.x, *sy = s.y;
  return Status::Ok();
}

Status ScriptRunner::Screenshot(const std::string& name, int line) {
  if (!ValidName(name)) return Fail("screenshot names use letters, digits, - _ . only: \"" + name + "\"");
  Workspace& ws = app_.workspace();
  if (!ws.WaitForPlan(120.0)) return Fail("the plan did not finish within 120 s");
  Advance(2);  // let ImGui settle auto-sized windows and show the newest plan
  Image image;
  app_.CaptureNextFrame(&image);
  Advance(1);
  if (image.rgba.empty()) return Fail("could not read the frame back");
  const std::string file = OutputPath(name + ".png");
  if (Status s = WritePng(file, image); !s) return s;
  shots_.push_back({name, file, line, app_.stats().frames, StateAtScreenshot()});
  return Status::Ok();
}

Status ScriptRunner::Run(const std::vector<ScriptLine>& lines) {
  std::error_code ec;
  fs::create_directories(options_.out_dir, ec);
  if (ec) return Error{"cannot create " + options_.out_dir + ": " + ec.message()};
  Advance(1);  // lay the views out once, so world coordinates map onto the scene
  Status result = Status::Ok();
  for (const ScriptLine& line : lines) {
    Status s = Execute(line);
    ++lines_run_;
    if (!s) {
      // a message may quote a script word or a path holding bytes that are not UTF-8
      error_ = engine::SanitizeUtf8(s.error().message);
      error_line_ = line.number;
      result = Error{engine::SanitizeUtf8(options_.script_path) + ":" + std::to_string(line.number) + ": " + error_};
      break;
    }
  }
  const std::string report = OutputPath("report.json");
  if (Status s = engine::SaveJson(report, Report()); !s && result) result = s;
  return result;
}

Status ScriptRunner::Execute(const ScriptLine& line) {
  const std::vector<std::string>& w = line.words;
  line_ = line.number;
  // `task` comes first; then the active task's own commands (docs/workbench.md, per task); then
  // the general ones. A command belongs to the task whose table names it: one that only another
  // visited task knows (the gridworld's `terrain rocks` while the terrain task is active) fails
  // naming its task, rather than being taken for an unknown `terrain …` of the active one.
  Task* task = w[0] == "task" ? nullptr : app_.workspace().task();
  const CommandPaths paths{paths_.input, paths_.output};
  auto run_own = [&]() -> std::optional<Status> {
    std::optional<Status> s = task->Command(w, paths);
    if (s && *s) return Frames(1);
    return s;
  };
  if (task) {
    const tasks::CommandTable* own = task->Commands();
    if (!own || own->Find(w))  // a task without a table decides itself
      if (std::optional<Status> s = run_own()) return *s;
  }
  if (commands_.Find(w) || !task) return commands_.Dispatch(w, paths_);
  for (const Task* other : app_.workspace().VisitedTasks()) {
    const tasks::CommandSpec* spec = other == task || !other->Commands() ? nullptr : other->Commands()->Find(w);
    if (!spec) continue;
    std::string words = w[0];
    for (size_t i = 1; i < std::min<size_t>(w.size(), 3); ++i) words += " " + w[i];
    const std::string note = "\"" + words + "\" is the " + other->Id() + " task's command (" + spec->Usage() +
                             "), and the active task is " + task->Id() + " (task " + other->Id() + " first)";
    // the active task's own family ("terrain …"): its message first, then whose this one is
    if (task->Commands()->HasFamily(w[0]))
      if (std::optional<Status> s = run_own(); s && !*s) return Fail(note + "; as the " + task->Id() + " task's: " + s->error().message);
    return Fail(note);
  }
  if (std::optional<Status> s = task->Commands() ? run_own() : std::nullopt) return *s;  // its own "unknown terrain …"
  return commands_.Dispatch(w, paths_);
}

}  // namespace apprentice::gui
