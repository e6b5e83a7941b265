#include "gui/script.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "engine/json_io.h"
#include "gui/image_io.h"
#include "gui/platform/keys.h"

namespace apprentice::gui {

using engine::Json;
namespace fs = std::filesystem;

namespace {

Error Fail(const std::string& message) { return Error{message}; }

Result<int> ToInt(const std::string& s) {
  Result<double> v = ParseNumber(s);
  if (!v || *v != std::round(*v)) return Error{"expected an integer, got \"" + s + "\""};
  return static_cast<int>(*v);
}

Result<bool> ToOnOff(const std::string& s) {
  if (s == "on" || s == "true" || s == "yes" || s == "1") return true;
  if (s == "off" || s == "false" || s == "no" || s == "0") return false;
  return Error{"expected on or off, got \"" + s + "\""};
}

int ButtonIndex(const std::string& s) {
  if (s == "left") return 0;
  if (s == "right") return 1;
  if (s == "middle") return 2;
  return -1;
}

bool ValidName(const std::string& n) {
  if (n.empty() || n.size() > 80) return false;
  return std::all_of(n.begin(), n.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'; }) &&
         n.find("..") == std::string::npos;
}

Json CellJson(gw::Cell c) { return Json::array({c.x, c.y}); }

Json VectorJson(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

Json MetricsJson(const Result<learners::LearnedMetrics>& m) {
  if (!m) return Json{{"error", m.error().message}};
  Json j{{"mu_distance_l2", m->mu_distance_l2}, {"mu_distance_linf", m->mu_distance_linf}, {"has_truth", m->has_truth}};
  if (m->has_truth) {
    j["value_expert"] = m->value_expert;
    j["value_learned"] = m->value_learned;
    j["value_difference"] = m->value_difference;
    j["policy_agreement"] = m->policy_agreement;
  }
  return j;
}

Json RunJson(const Learning& L, const LearnerRun& run, bool iterations) {
  Json j;
  j["id"] = run.learner_id;
  if (const learners::LearnerInfo* info = L.Find(run.learner_id)) j["params"] = learners::ParamsJson(*info, run.params);
  j["state"] = run.snapshot ? learners::RunnerStateName(run.snapshot->state) : "waiting";
  j["features"] = run.feature_names;
  j["mu_expert"] = VectorJson(run.mu_expert);
  const auto& history = run.snapshot ? run.snapshot->history : std::vector<RecordPtr>{};
  j["iteration_count"] = history.size();
  if (iterations) {
    Json list = Json::array();
    for (const RecordPtr& r : history)
      list.push_back({{"iteration", r->iteration}, {"objective_name", r->objective_name}, {"objective", r->objective},
                      {"weights", VectorJson(r->weights)}, {"converged", r->converged}});
    j["iterations"] = list;
  }
  if (run.snapshot) {
    j["learned_weights"] = VectorJson(run.snapshot->learned.weights);
    j["converged"] = run.snapshot->learned.converged;
  }
  j["metrics"] = MetricsJson(L.Metrics(run));
  return j;
}

Json LearnerReport(const Workspace& ws) {
  const Learning& L = ws.learning();
  Json j;
  j["learner"] = L.info().id;
  j["params"] = learners::ParamsJson(L.info(), L.params());
  j["teach"] = L.teach();
  j["scene_follows"] = L.scene_follows();
  j["stale"] = L.stale();
  j["state"] = L.stale() ? "stale" : learners::RunnerStateName(L.state());
  j["status"] = L.StatusLine();
  if (const LearnerRun* run = L.run()) {
    j["run"] = RunJson(L, *run, true);
    j["selected_iteration"] = L.selected();
    j["selected_weights"] = VectorJson(L.SelectedWeights());
    if (const auto world = GridworldOf(*run)) {
      const LearnedPath& path = L.SelectedPath();
      Json cells = Json::array();
      for (engine::StateId s : path.states) cells.push_back(CellJson(world->CellOf(s)));
      j["selected_path"] = {{"cells", cells}, {"policy_index", path.policy_index}, {"policy", path.policy},
                            {"reaches_goal", path.reaches_goal}};
    }
    if (L.teach()) {
      j["explanation"] = L.Explanation();
      j["caption"] = L.TeachCaption();
    }
  }
  Json compare = Json::array();
  for (const auto& run : L.compare()) {
    Json c = RunJson(L, *run, false);
    const auto world = GridworldOf(*run);
    if (run->path_done && world) {
      Json cells = Json::array();
      for (engine::StateId s : run->path.states) cells.push_back(CellJson(world->CellOf(s)));
      c["path"] = {{"cells", cells}, {"policy_index", run->path.policy_index}, {"policy", run->path.policy},
                   {"reaches_goal", run->path.reaches_goal}};
    }
    compare.push_back(c);
  }
  j["compare"] = compare;
  return j;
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

Result<std::vector<ScriptLine>> ParseScript(const std::string& text, const std::string& name) {
  std::vector<ScriptLine> lines;
  std::istringstream in(text);
  std::string raw;
  int number = 0;
  while (std::getline(in, raw)) {
    ++number;
    ScriptLine line{number, {}};
    std::string word;
    bool quoted = false, has_word = false;
    for (size_t i = 0; i < raw.size(); ++i) {
      const char c = raw[i];
      if (quoted) {
        if (c == '"') quoted = false;
        else if (c == '\\' && i + 1 < raw.size()) word.push_back(raw[++i]);
        else word.push_back(c);
      } else if (c == '"') {
        quoted = has_word = true;
      } else if (c == '#') {
        break;
      } else if (c == ' ' || c == '\t' || c == '\r') {
        if (has_word) line.words.push_back(word), word.clear(), has_word = false;
      } else {
        word.push_back(c);
        has_word = true;
      }
    }
    if (quoted) return Error{name + ":" + std::to_string(number) + ": unclosed quote"};
    if (has_word) line.words.push_back(word);
    if (!line.words.empty()) lines.push_back(std::move(line));
  }
  return lines;
}

ScriptRunner::ScriptRunner(App& app, ScriptOptions options) : app_(app), options_(std::move(options)) {
  // the pointer starts outside the window, so nothing is hovered until the script moves it
  input_.mouse_x = -1e6f;
  input_.mouse_y = -1e6f;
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

Status ScriptRunner::MoveTo(const std::vector<std::string>& w, size_t at, float* x, float* y) const {
  if (w.size() < at + 3) return Fail("expected screen|world|cell X Y");
  Result<double> a = ParseNumber(w[at + 1]), b = ParseNumber(w[at + 2]);
  if (!a) return a.error();
  if (!b) return b.error();
  const std::string& space = w[at];
  if (space == "screen") {
    *x = static_cast<float>(*a), *y = static_cast<float>(*b);
    return Status::Ok();
  }
  Vec2 world{static_cast<float>(*a), static_cast<float>(*b)};
  if (space == "cell") world = {world.x + 0.5f, world.y + 0.5f};
  else if (space != "world") return Fail("expected screen, world or cell, got \"" + space + "\"");
  const Vec2 s = const_cast<App&>(app_).workspace().camera().WorldToScreen(world);
  *x = s.x, *y = s.y;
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
  shots_.push_back({name, file, line, app_.stats().frames});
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
      error_ = s.error().message;
      error_line_ = line.number;
      result = Error{options_.script_path + ":" + std::to_string(line.number) + ": " + error_};
      break;
    }
  }
  const std::string report = OutputPath("report.json");
  if (Status s = engine::SaveJson(report, Report()); !s && result) result = s;
  return result;
}

Status ScriptRunner::Execute(const ScriptLine& line) {
  const auto& w = line.words;
  const std::string& cmd = w[0];
  Workspace& ws = app_.workspace();
  auto need = [&](size_t n, const char* usage) -> Status {
    if (w.size() < n + 1) return Fail(std::string("usage: ") + usage);
    return Status::Ok();
  };
  auto button_of = [&](size_t at) { return w.size() > at ? ButtonIndex(w[at]) : 0; };

  if (cmd == "task") {
    if (Status s = need(1, "task gridworld|parking-lot|terrain"); !s) return s;
    if (Status s = app_.SwitchTask(w[1]); !s) return s;
    return Frames(1);
  }
  // the active task's own commands come first (docs/workbench.md, per task)
  if (Task* task = ws.task()) {
    const CommandPaths paths{[this](const std::string& p) { return InputPath(p); },
                             [this](const std::string& p) { return OutputPath(p); }};
    if (std::optional<Status> s = task->Command(w, paths)) {
      if (!*s) return *s;
      return Frames(1);
    }
  }

  if (cmd == "open") {
    if (Status s = need(2, "open preset NAME | open scenario FILE | open demos FILE"); !s) return s;
    Status s;
    if (w[1] == "preset") s = ws.OpenPreset(w[2]);
    else if (w[1] == "scenario") s = ws.OpenScenario(InputPath(w[2]));
    else if (w[1] == "demos") s = ws.OpenDemonstrations(InputPath(w[2]));
    else return Fail("open preset|scenario|demos, got \"" + w[1] + "\"");
    if (!s) return s;
    return Frames(1);
  }
  if (cmd == "save") {
    if (Status s = need(2, "save scenario FILE | save demos FILE | save result FILE"); !s) return s;
    if (w[1] == "scenario") return ws.SaveScenario(OutputPath(w[2]));
    if (w[1] == "demos") return ws.SaveDemonstrations(OutputPath(w[2]));
    if (w[1] == "result") return ws.SaveLearningResult(OutputPath(w[2]));
    return Fail("save scenario|demos|result, got \"" + w[1] + "\"");
  }
  if (cmd == "tool") {
    if (Status s = need(1, "tool demo|brush|rect|fill|start|goal|pan"); !s) return s;
    auto tool = ParseTool(w[1]);
    if (!tool) return Fail("unknown tool \"" + w[1] + "\" (demo, brush, rect, fill, start, goal, pan)");
    ws.SetTool(*tool);
    return Frames(1);
  }
  if (cmd == "terrain") {
    if (Status s = need(1, "terrain NUMBER|NAME (numbers from 1)"); !s) return s;
    const auto& terrains = ws.world().terrains;
    for (size_t i = 0; i < terrains.size(); ++i)
      if (terrains[i].name == w[1]) return ws.SetBrushTerrain(static_cast<int>(i)), Frames(1);
    Result<int> n = ToInt(w[1]);
    if (!n || *n < 1 || *n > static_cast<int>(terrains.size()))
      return Fail("no terrain \"" + w[1] + "\" (1.." + std::to_string(terrains.size()) + " or a name)");
    ws.SetBrushTerrain(*n - 1);
    return Frames(1);
  }
  if (cmd == "weights") {
    if (Status s = need(1, "weights true | weights zeros | weights W1 W2 ..."); !s) return s;
    if (w[1] == "true") {
      ws.ResetWeights();
    } else if (w[1] == "zeros") {
      if (Status s = ws.SetWeights(Eigen::VectorXd::Zero(ws.weights().size())); !s) return s;
    } else {
      Eigen::VectorXd v(static_cast<int>(w.size() - 1));
      for (size_t i = 1; i < w.size(); ++i) {
        Result<double> x = ParseNumber(w[i]);
        if (!x) return x.error();
        v[static_cast<int>(i - 1)] = *x;
      }
      if (Status s = ws.SetWeights(v); !s) return s;
    }
    return Frames(1);
  }
  if (cmd == "weight") {
    if (Status s = need(2, "weight FEATURE VALUE"); !s) return s;
    Result<double> x = ParseNumber(w[2]);
    if (!x) return x.error();
    if (Status s = ws.SetWeight(w[1], *x); !s) return s;
    return Frames(1);
  }
  if (cmd == "overlay") {
    if (Status s = need(1, "overlay terrain|reward|value | overlay arrows|demos|numbers|rollouts|path on|off"); !s) return s;
    Overlays& o = ws.overlays();
    if (w[1] == "terrain") o.fill = CellFill::kTerrain;
    else if (w[1] == "reward" || w[1] == "heatmap") o.fill = CellFill::kReward;
    else if (w[1] == "value") o.fill = CellFill::kValue;
    else {
      if (Status s = need(2, "overlay arrows|demos|numbers|rollouts|path on|off"); !s) return s;
      Result<bool> on = ToOnOff(w[2]);
      if (!on) return on.error();
      if (w[1] == "arrows") o.arrows = *on;
      else if (w[1] == "demos") o.demos = *on;
      else if (w[1] == "numbers") o.numbers = *on;
      else if (w[1] == "rollouts") o.rollouts = *on;
      else if (w[1] == "path") o.learned_path = *on;
      else return Fail("unknown overlay \"" + w[1] + "\" (terrain, reward, value, arrows, demos, numbers, rollouts, path)");
    }
    return Frames(1);
  }
  if (cmd == "panel") {
    if (Status s = need(1, "panel edit|demos|weights|learn|view"); !s) return s;
    static const std::map<std::string, PanelTab> kTabs{{"edit", PanelTab::kEdit},       {"demos", PanelTab::kDemos},
                                                       {"weights", PanelTab::kWeights}, {"learn", PanelTab::kLearn},
                                                       {"view", PanelTab::kView}};
    auto it = kTabs.find(w[1]);
    if (it == kTabs.end()) return Fail("unknown panel \"" + w[1] + "\" (edit, demos, weights, learn, view)");
    ws.SetPanel(it->second);
    return Frames(1);
  }
  if (cmd == "theme") {
    if (Status s = need(1, "theme light|dark"); !s) return s;
    if (w[1] != "light" && w[1] != "dark") return Fail("theme light|dark");
    app_.settings().dark = w[1] == "dark";
    return Frames(1);
  }
  if (cmd == "font-scale") {
    if (Status s = need(1, "font-scale X (0.5..3)"); !s) return s;
    Result<double> x = ParseNumber(w[1]);
    if (!x) return x.error();
    if (*x < 0.5 || *x > 3) return Fail("font-scale must lie in [0.5, 3]");
    app_.settings().font_scale = static_cast<float>(*x);
    return Frames(1);
  }
  if (cmd == "help") {
    if (Status s = need(1, "help on|off"); !s) return s;
    Result<bool> on = ToOnOff(w[1]);
    if (!on) return on.error();
    app_.settings().show_help = *on;
    return Frames(1);
  }
  if (cmd == "fit") {
    ws.RequestFit();
    return Frames(1);
  }
  if (cmd == "zoom") {
    if (Status s = need(1, "zoom FACTOR [screen|world|cell X Y]"); !s) return s;
    Result<double> f = ParseNumber(w[1]);
    if (!f || *f <= 0) return Fail("zoom needs a positive factor");
    float x = ws.camera().viewport.x + ws.camera().viewport.w * 0.5f, y = ws.camera().viewport.y + ws.camera().viewport.h * 0.5f;
    if (w.size() > 2)
      if (Status s = MoveTo(w, 2, &x, &y); !s) return s;
    ws.camera().ZoomAt({x, y}, static_cast<float>(*f));
    return Frames(1);
  }
  if (cmd == "move") {
    if (Status s = MoveTo(w, 1, &input_.mouse_x, &input_.mouse_y); !s) return s;
    return Frames(1);
  }
  if (cmd == "down" || cmd == "up") {
    const int b = button_of(1);
    if (b < 0) return Fail("button left|right|middle");
    input_.buttons[b] = cmd == "down";
    return Frames(1);
  }
  if (cmd == "click") {
    float x, y;
    if (Status s = MoveTo(w, 1, &x, &y); !s) return s;
    const int b = button_of(4);
    if (b < 0) return Fail("button left|right|middle");
    input_.mouse_x = x, input_.mouse_y = y;
    Advance(1);
    input_.buttons[b] = true;
    Advance(1);
    input_.buttons[b] = false;
    return Frames(1);
  }
  if (cmd == "drag") {
    constexpr const char* kUsage = "usage: drag SPACE X0 Y0 [SPACE] X1 Y1 [left|right|middle] [steps N] (SPACE: screen, world or cell)";
    if (w.size() < 6) return Fail(kUsage);
    float x0, y0, x1, y1;
    if (Status s = MoveTo(w, 1, &x0, &y0); !s) return s;
    // the end point may name its own space: drag cell 0 0 screen 400 300
    const bool end_space = w[4] == "screen" || w[4] == "world" || w[4] == "cell";
    const size_t end = end_space ? 5 : 4;
    if (w.size() < end + 2) return Fail(kUsage);
    const std::vector<std::string> second{end_space ? w[4] : w[1], w[end], w[end + 1]};
    if (Status s = MoveTo(second, 0, &x1, &y1); !s) return s;
    int b = 0, steps = 8;
    for (size_t i = end + 2; i < w.size(); ++i) {
      if (ButtonIndex(w[i]) >= 0) b = ButtonIndex(w[i]);
      else if (w[i] == "steps" && i + 1 < w.size()) {
        Result<int> n = ToInt(w[++i]);
        if (!n || *n < 1) return Fail("steps must be a positive integer");
        steps = *n;
      } else return Fail("unexpected \"" + w[i] + "\" in drag");
    }
    input_.mouse_x = x0, input_.mouse_y = y0;
    Advance(1);
    input_.buttons[b] = true;
    Advance(1);
    for (int i = 1; i <= steps; ++i) {
      input_.mouse_x = x0 + (x1 - x0) * i / steps;
      input_.mouse_y = y0 + (y1 - y0) * i / steps;
      Advance(1);
    }
    input_.buttons[b] = false;
    return Frames(1);
  }
  if (cmd == "wheel") {
    if (Status s = need(1, "wheel N"); !s) return s;
    Result<double> n = ParseNumber(w[1]);
    if (!n) return n.error();
    input_.wheel = static_cast<float>(*n);
    return Frames(1);
  }
  if (cmd == "key" || cmd == "keydown" || cmd == "keyup") {
    if (Status s = need(1, "key NAME [NAME ...] (combos as ctrl+z)"); !s) return s;
    for (size_t i = 1; i < w.size(); ++i) {
      std::vector<int> combo;
      std::stringstream parts(w[i]);
      std::string part;
      while (std::getline(parts, part, '+')) {
        const int k = keys::KeyFromName(part.empty() ? "=" : part);
        if (k < 0) return Fail("unknown key \"" + part + "\"");
        combo.push_back(k);
      }
      if (cmd != "keyup") {
        for (int k : combo) input_.keys[k] = true;
        Advance(1);
      }
      if (cmd != "keydown") {
        for (int k : combo) input_.keys[k] = false;
        Advance(1);
      }
    }
    return Status::Ok();
  }
  if (cmd == "text") {
    if (Status s = need(1, "text \"characters\""); !s) return s;
    input_.text = w[1];
    return Frames(1);
  }
  if (cmd == "frames") {
    if (Status s = need(1, "frames N"); !s) return s;
    Result<int> n = ToInt(w[1]);
    if (!n || *n < 0 || *n > 100000) return Fail("frames N with 0 <= N <= 100000");
    return Frames(*n);
  }
  if (cmd == "wait") {
    if (w.size() < 2 || (w[1] != "plan" && w[1] != "converged")) return Fail("usage: wait plan | wait converged [SECONDS]");
    if (w[1] == "plan") {
      if (!ws.WaitForPlan(120.0)) return Fail("the plan did not finish within 120 s");
      return Frames(1);
    }
    double timeout = 120.0;
    if (w.size() > 2) {
      Result<double> t = ParseNumber(w[2]);
      if (!t || *t <= 0) return Fail("wait converged SECONDS needs a positive number");
      timeout = *t;
    }
    if (Status s = ws.learning().WaitFinished(timeout); !s) return s;
    return Frames(1);
  }
  if (cmd == "undo" || cmd == "redo") {
    const bool ok = cmd == "undo" ? ws.Undo() : ws.Redo();
    if (!ok) return Fail("nothing to " + cmd);
    return Frames(1);
  }
  if (cmd == "demo") {
    if (Status s = need(1, "demo finish|cancel|expert|select I|delete I"); !s) return s;
    const int n = static_cast<int>(ws.doc().demos.trajectories.size());
    auto index = [&]() -> Result<int> {
      if (w.size() < 3) return Error{"demo " + w[1] + " needs a number (1.." + std::to_string(n) + ")"};
      Result<int> i = ToInt(w[2]);
      if (!i || *i < 1 || *i > n) return Error{"no demonstration " + w[2] + " (1.." + std::to_string(n) + ")"};
      return *i - 1;
    };
    if (w[1] == "finish") {
      if (!ws.FinishDemo()) return Fail(ws.message().text);
    } else if (w[1] == "cancel") {
      ws.CancelDemo();
    } else if (w[1] == "expert") {
      if (Status s = ws.AddExpertDemo(); !s) return s;
    } else if (w[1] == "select" || w[1] == "delete") {
      Result<int> i = index();
      if (!i) return i.error();
      if (w[1] == "select") ws.SelectDemo(*i);
      else ws.DeleteDemo(*i);
    } else {
      return Fail("demo finish|cancel|expert|select I|delete I");
    }
    return Frames(1);
  }
  if (cmd == "replay") {
    if (w.size() < 2 || (w[1] != "play" && w[1] != "pause")) return Fail("usage: replay play|pause");
    if (w[1] == "play" && ws.selected_demo() < 0) return Fail("no demonstration is selected");
    ws.SetPlaying(w[1] == "play");
    return Frames(1);
  }
  if (cmd == "timeline") {
    if (Status s = need(1, "timeline STEP"); !s) return s;
    Result<double> t = ParseNumber(w[1]);
    if (!t) return t.error();
    if (ws.selected_demo() < 0) return Fail("no demonstration is selected");
    ws.SetPlaying(false);
    ws.SetTimeline(static_cast<float>(*t));
    return Frames(1);
  }
  if (cmd == "learner") {
    if (Status s = need(1, "learner NAME [param=value ...]"); !s) return s;
    Learning& L = ws.learning();
    if (Status s = L.SelectLearner(w[1]); !s) return s;
    for (size_t i = 2; i < w.size(); ++i) {
      const auto eq = w[i].find('=');
      if (eq == std::string::npos || eq == 0) return Fail("expected param=value, got \"" + w[i] + "\"");
      if (Status s = L.SetParamText(w[i].substr(0, eq), w[i].substr(eq + 1)); !s) return s;
    }
    return Frames(1);
  }
  if (cmd == "learn") {
    constexpr const char* kUsage = "learn run|pause|step|reset|cancel | learn N | learn tab parameters|weights|plots|compare | learn scene learned|what-if";
    if (Status s = need(1, kUsage); !s) return s;
    Learning& L = ws.learning();
    const std::string& what = w[1];
    if (what == "run") {
      if (Status s = ws.LearnRun(); !s) return s;
    } else if (what == "pause") {
      L.Pause();
    } else if (what == "step") {
      // one iteration, waited for, so what follows sees it
      if (Status s = ws.LearnIterations(1, 120.0); !s) return s;
    } else if (what == "reset") {
      L.Reset();
    } else if (what == "cancel") {
      L.Cancel();
    } else if (what == "tab") {
      static const std::map<std::string, LearnTab> kTabs{{"parameters", LearnTab::kParameters}, {"weights", LearnTab::kWeights},
                                                         {"plots", LearnTab::kPlots}, {"compare", LearnTab::kCompare}};
      auto it = w.size() > 2 ? kTabs.find(w[2]) : kTabs.end();
      if (it == kTabs.end()) return Fail("learn tab parameters|weights|plots|compare");
      ws.SetLearnTab(it->second);
    } else if (what == "scene") {
      if (w.size() < 3 || (w[2] != "learned" && w[2] != "what-if")) return Fail("learn scene learned|what-if");
      ws.SetSceneFollowsLearner(w[2] == "learned");
    } else {
      Result<int> n = ToInt(what);
      if (!n) return Fail(std::string("usage: ") + kUsage);
      if (*n < 1 || *n > 100000) return Fail("learn N with 1 <= N <= 100000");
      if (Status s = ws.LearnIterations(*n, 600.0); !s) return s;
    }
    return Frames(1);
  }
  if (cmd == "iteration") {
    if (Status s = need(1, "iteration K|last"); !s) return s;
    Learning& L = ws.learning();
    const int n = static_cast<int>(L.records().size());
    if (n == 0) return Fail("no iterations yet (learn N, learn run)");
    if (w[1] == "last") {
      L.SelectLast();
    } else {
      Result<int> k = ToInt(w[1]);
      if (!k || *k < 0 || *k >= n) return Fail("no iteration " + w[1] + " (0.." + std::to_string(n - 1) + ")");
      L.Select(*k);
    }
    return Frames(1);
  }
  if (cmd == "teach") {
    if (Status s = need(1, "teach on|off"); !s) return s;
    Result<bool> on = ToOnOff(w[1]);
    if (!on) return on.error();
    ws.learning().SetTeach(*on);
    return Frames(1);
  }
  if (cmd == "compare") {
    if (Status s = need(1, "compare NAME [NAME ...] [timeout=SECONDS]"); !s) return s;
    std::vector<std::string> ids;
    double timeout = 600.0;
    for (size_t i = 1; i < w.size(); ++i) {
      if (w[i].rfind("timeout=", 0) == 0) {
        Result<double> t = ParseNumber(w[i].substr(8));
        if (!t || *t <= 0) return Fail("timeout=SECONDS needs a positive number");
        timeout = *t;
      } else {
        ids.push_back(w[i]);
      }
    }
    if (Status s = ws.Compare(ids); !s) return s;
    if (Status s = ws.learning().WaitCompare(timeout); !s) return s;
    return Frames(1);
  }
  if (cmd == "autosave") {
    // what the window does (every 30 s): here for tests of autosave and recovery; a script that ends
    // without `autosave clean` leaves its autosave behind, as a crash would
    if (Status s = need(1, "autosave DIR [SECONDS] | autosave clean"); !s) return s;
    if (w[1] == "clean") {
      app_.CleanAutosave();
      return Frames(1);
    }
    double seconds = 30.0;
    if (w.size() > 2) {
      Result<double> t = ParseNumber(w[2]);
      if (!t || *t <= 0) return Fail("autosave DIR SECONDS needs a positive number");
      seconds = *t;
    }
    app_.EnableAutosave(OutputPath(w[1]), seconds);
    return Frames(1);
  }
  if (cmd == "export") {
    if (w.size() < 3 || w[1] != "iterations") return Fail("usage: export iterations FILE.csv");
    return ws.ExportIterations(OutputPath(w[2]));
  }
  if (cmd == "screenshot") {
    if (Status s = need(1, "screenshot NAME"); !s) return s;
    return Screenshot(w[1], line.number);
  }
  if (cmd == "expect") {
    if (Status s = need(2, "expect task|demos|undo|dirty|tool|fill|recording|error|learner|learner-state|iterations VALUE"); !s) return s;
    std::string actual;
    if (w[1] == "task") actual = ws.TaskId();
    else if (w[1] == "demos") actual = std::to_string(ws.doc().demos.trajectories.size());
    else if (w[1] == "undo") actual = std::to_string(ws.history().UndoDepth());
    else if (w[1] == "dirty") actual = ws.Dirty() ? "true" : "false";
    else if (w[1] == "tool") actual = ToolName(ws.tool());
    else if (w[1] == "fill") actual = FillName(ws.overlays().fill);
    else if (w[1] == "recording") actual = std::to_string(ws.recorder().Cells().size());
    else if (w[1] == "error") actual = app_.last_error().empty() ? "none" : "some";
    else if (w[1] == "learner-state") actual = ws.learning().stale() ? "stale" : learners::RunnerStateName(ws.learning().state());
    else if (w[1] == "iterations") actual = std::to_string(ws.learning().records().size());
    else if (w[1] == "learner") actual = ws.learning().info().id;
    else return Fail("unknown expectation \"" + w[1] + "\"");
    if (actual != w[2]) return Fail("expected " + w[1] + " " + w[2] + ", found " + actual);
    return Status::Ok();
  }
  if (cmd == "bench") {
    if (Status s = need(1, "bench FRAMES [replan|learn]"); !s) return s;
    Result<int> n = ToInt(w[1]);
    if (!n || *n < 1 || *n > 100000) return Fail("bench FRAMES with 1 <= FRAMES <= 100000");
    const std::string variant = w.size() > 2 ? w[2] : "";
    if (!variant.empty() && variant != "replan" && variant != "learn") return Fail("bench FRAMES [replan|learn]");
    const bool replan = variant == "replan";
    const bool learn = variant == "learn";
    Learning& L = ws.learning();
    size_t iterations_before = 0;
    if (learn) {
      // the chosen learner iterates on its own thread while the frames are timed
      L.SetTeach(false);
      if (Status s = ws.LearnRun(); !s) return s;
      iterations_before = L.records().size();
    }
    const size_t first = app_.stats().frame_ms.size();
    for (int i = 0; i < *n; ++i) {
      if (replan && ws.weights().size() > 0) ws.SetWeightAt(0, ws.weights()[0] + ((i % 2) ? 0.01 : -0.01));
      Advance(1);
    }
    std::vector<double> ms(app_.stats().frame_ms.begin() + static_cast<std::ptrdiff_t>(first), app_.stats().frame_ms.end());
    Bench b;
    b.frames = *n;
    Percentiles(ms, &b.median_ms, &b.p99_ms, &b.max_ms);
    double sum = 0;
    for (double x : ms) sum += x;
    b.mean_ms = sum / ms.size();
    double unused1, unused2;
    Percentiles(std::vector<double>(app_.stats().ui_ms.begin() + static_cast<std::ptrdiff_t>(first), app_.stats().ui_ms.end()),
                &b.ui_median_ms, &unused1, &unused2);
    Percentiles(std::vector<double>(app_.stats().render_ms.begin() + static_cast<std::ptrdiff_t>(first), app_.stats().render_ms.end()),
                &b.render_median_ms, &unused1, &unused2);
    b.variant = variant.empty() ? "plain" : variant;
    if (learn) {
      b.learner = L.info().id;
      b.learner_state = learners::RunnerStateName(L.state());
      b.iterations = static_cast<int>(L.records().size() - std::min(iterations_before, L.records().size()));
      L.Pause();
    }
    benches_.push_back(b);
    return Status::Ok();
  }
  return Fail("unknown command \"" + cmd + "\" (see docs/workbench.md)");
}

Json ScriptRunner::Report() const {
  App& app = const_cast<App&>(app_);
  Workspace& ws = app.workspace();
  const gw::GridWorld& world = ws.world();
  Json r;
  r["format"] = "apprentice.workbench-report";
  r["version"] = 1;
  r["script"] = options_.script_path;
  r["ok"] = error_.empty();
  if (!error_.empty()) r["error"] = {{"line", error_line_}, {"message", error_}};
  r["platform"] = app.platform().Describe();
  const Int2 fb = app.platform().FramebufferSize();
  r["size"] = Json::array({fb.x, fb.y});
  r["frames"] = app.stats().frames;
  Json shots = Json::array();
  for (const Shot& s : shots_) shots.push_back({{"name", s.name}, {"file", s.file}, {"line", s.line}, {"frame", s.frame}});
  r["screenshots"] = shots;
  r["task"] = ws.TaskId();
  if (const Task* task = ws.task()) r[ws.TaskId()] = task->Report();
  Json jw;
  jw["name"] = world.name;
  jw["width"] = world.width;
  jw["height"] = world.height;
  char digest[20];
  std::snprintf(digest, sizeof digest, "%016llx", static_cast<unsigned long long>(gw::Digest(world)));
  jw["digest"] = digest;
  jw["goal"] = world.goal ? CellJson(*world.goal) : Json();
  Json starts = Json::array();
  for (const gw::Cell& c : world.starts) starts.push_back(CellJson(c));
  jw["starts"] = starts;
  Json counts = Json::object();
  for (size_t t = 0; t < world.terrains.size(); ++t) {
    int n = 0;
    for (int s = 0; s < world.NumCells(); ++s) n += world.TerrainAt(world.CellOf(s)) == static_cast<int>(t);
    counts[world.terrains[t].name] = n;
  }
  jw["terrain_counts"] = counts;
  r["world"] = jw;
  r["path"] = ws.path();
  r["dirty"] = ws.Dirty();
  r["undo_depth"] = ws.history().UndoDepth();
  r["redo_depth"] = ws.history().RedoDepth();
  r["tool"] = ToolName(ws.tool());
  r["overlays"] = {{"fill", FillName(ws.overlays().fill)}, {"arrows", ws.overlays().arrows},
                   {"demos", ws.overlays().demos}, {"numbers", ws.overlays().numbers},
                   {"rollouts", ws.overlays().rollouts},
                   {"path", ws.overlays().learned_path}};
  Json weights;
  weights["features"] = ws.feature_names();
  weights["what_if"] = std::vector<double>(ws.weights().data(), ws.weights().data() + ws.weights().size());
  if (ws.HasTrueWeights())
    weights["true"] = std::vector<double>(world.true_weights.data(), world.true_weights.data() + world.true_weights.size());
  r["weights"] = weights;
  if (auto plan = ws.plan()) {
    Json p;
    p["current"] = !ws.PlanPending();
    p["sweeps"] = plan->sweeps;
    p["converged"] = plan->converged;
    p["millis"] = plan->millis;
    const gw::Cell start = gw::DefaultStart(world);
    if (plan->values.size() == world.NumCells()) {
      p["start"] = CellJson(start);
      p["value_at_start"] = plan->values[world.StateOf(start)];
      p["greedy_at_start"] = gw::ActionNames()[plan->greedy.Action(world.StateOf(start))];
      const engine::Trajectory greedy = gw::GreedyPath(world, plan->greedy, start, 2 * (world.width + world.height));
      Json path = Json::array();
      for (engine::StateId s : greedy.states) path.push_back(CellJson(world.CellOf(s)));
      p["greedy_path"] = path;
      p["value_min"] = plan->values.minCoeff();
      p["value_max"] = plan->values.maxCoeff();
    }
    r["plan"] = p;
  }
  Json demos = Json::array();
  for (const auto& t : ws.doc().demos.trajectories) {
    Json cells = Json::array(), actions = Json::array();
    for (engine::StateId s : t.states) cells.push_back(CellJson(world.CellOf(s)));
    for (int a : t.actions) actions.push_back(gw::ActionNames()[a]);
    demos.push_back({{"length", t.states.size()}, {"cells", cells}, {"actions", actions}});
  }
  r["demonstrations"] = demos;
  r["selected_demonstration"] = ws.selected_demo() + 1;
  Json recording = Json::array();
  for (const gw::Cell& c : ws.recorder().Cells()) recording.push_back(CellJson(c));
  r["recording"] = recording;
  r["message"] = ws.message().text;
  r["last_error"] = app.last_error();
  Json timing;
  timing["startup_ms"] = app.stats().startup_ms;
  std::vector<double> ms = app.stats().frame_ms;
  if (!ms.empty()) ms.erase(ms.begin());  // frame 1 compiles shaders; startup_ms covers it
  double median, p99, max;
  Percentiles(ms, &median, &p99, &max);
  timing["frame_ms_median"] = median;
  timing["frame_ms_p99"] = p99;
  timing["frame_ms_max"] = max;
  Json benches = Json::array();
  for (const Bench& b : benches_)
  {
    Json jb{{"frames", b.frames}, {"variant", b.variant}, {"median_ms", b.median_ms}, {"p99_ms", b.p99_ms}, {"max_ms", b.max_ms},
            {"mean_ms", b.mean_ms}, {"ui_median_ms", b.ui_median_ms}, {"render_median_ms", b.render_median_ms}};
    if (b.variant == "learn") jb["learner"] = {{"id", b.learner}, {"iterations_during_bench", b.iterations}, {"state_after", b.learner_state}};
    benches.push_back(jb);
  }
  timing["bench"] = benches;
  r["timing"] = timing;
  r["learner"] = LearnerReport(ws);
  return r;
}

}  // namespace apprentice::gui
