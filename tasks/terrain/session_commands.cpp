// The terrain task's script commands and its section of the report (session.h,
// docs/workbench-terrain.md).

#include "tasks/terrain/session.h"

#include "tasks/terrain/session_internal.h"

namespace apprentice::tasks::terrain {

namespace tr = tasks::terrain;
namespace ln = learners;
using engine::PackRgba;
using engine::Vec2;

using namespace detail;

// ---- scripts and report ----

// One table (tasks/command_table.h): arguments are checked before a handler runs, `commands` lists
// them, and tests/gui/script_commands_test.cpp holds them against docs/workbench-terrain.md. A
// member function, so the handlers reach the session's state.
CommandTable TerrainTask::BuildCommandTable() {
  CommandTable t;
  t.set_unknown_hint(" (docs/workbench-terrain.md)");
  auto add = [&t](std::string name, std::vector<ArgSpec> args, std::string help, std::function<Status(const CommandArgs&)> handler) {
    t.Add(CommandSpec{"terrain " + std::move(name), std::move(args), std::move(help), std::move(handler)});
  };
  add("tool",
      {ArgSpec::Choice("NAME", {"raise", "lower", "flatten", "smooth", "noise", "step", "stairs", "ramp", "rocks", "gap",
                                "path", "label", "cross"})},
      "pick a tool (label starts labelling)", [this](const CommandArgs& a) -> Status {
        auto tool = ParseTerrainTool(a.Word("NAME"));
        if (!tool) return a.Fail("unknown terrain tool \"" + a.Word("NAME") + "\"");
        SetTool(*tool);
        if (*tool == TerrainTool::kLabel && !labeling_) return Error{last_message_.text};
        return Status::Ok();
      });
  // NAME VALUE pairs in any order, each checked against its range
  add("brush", {ArgSpec::Rest("radius R|strength S|blend B")}, "brush settings (metres; any subset, any order)",
      [this](const CommandArgs& a) -> Status {
        const std::vector<std::pair<ArgSpec, double*>> settings = {
            {ArgSpec::Number("radius", 0.02, 1.0), &brush_.radius},
            {ArgSpec::Number("strength", 0.0005, 0.2), &brush_.strength},
            {ArgSpec::Number("blend", 0, 1), &brush_.blend}};
        return SetPairs(a, a.Rest("radius R|strength S|blend B"), settings, {});
      });
  add("primitive", {ArgSpec::Rest("height H|count N|direction x|y|radius R")}, "primitive settings (any subset)",
      [this](const CommandArgs& a) -> Status {
        double count = primitive_.count;
        const std::vector<std::pair<ArgSpec, double*>> settings = {
            {ArgSpec::Number("height", 0, 1), &primitive_.height},
            {ArgSpec::Int("count", 1, 400), &count},
            {ArgSpec::Number("radius", 0.02, 1), &primitive_.radius}};
        const Status s = SetPairs(a, a.Rest("height H|count N|direction x|y|radius R"), settings,
                                  [this](const std::string& value) -> std::optional<Status> {
                                    if (value != "x" && value != "y") return Error{"terrain primitive: direction x|y"};
                                    primitive_.direction = value == "y";
                                    return Status::Ok();
                                  });
        primitive_.count = static_cast<int>(count);
        return s;
      });
  add("contours", {ArgSpec::OnOff().Optional("on")}, "contour lines",
      [this](const CommandArgs& a) { return contours_ = a.On("on|off"), Status::Ok(); });
  add("waypoint", {ArgSpec::Number("X"), ArgSpec::Number("Y")}, "add a body-path waypoint (metres)",
      [this](const CommandArgs& a) { return AddWaypoint({a.Number("X"), a.Number("Y")}); });
  add("clear-path", {}, "clear the path and its labels", [this](const CommandArgs&) { return ClearPath(), Status::Ok(); });
  add("label-begin", {}, "start labelling the path", [this](const CommandArgs&) { return BeginLabelling(); });
  add("label", {ArgSpec::Number("X"), ArgSpec::Number("Y")}, "label the current step (metres)",
      [this](const CommandArgs& a) { return LabelAt({a.Number("X"), a.Number("Y")}); });
  add("label-cell", {ArgSpec::Int("I", -1000000, 1000000), ArgSpec::Int("J", -1000000, 1000000)},
      "label the current step (cell)", [this](const CommandArgs& a) { return LabelCell({a.Int("I"), a.Int("J")}); });
  add("label-nominal", {}, "label the current step with its nominal cell", [this](const CommandArgs& a) -> Status {
    if (!labeling_ || labeling_->Finished()) return a.Fail("not labelling, or every step is done");
    return LabelCell(labeling_->Current().nominal);
  });
  add("skip", {ArgSpec::Int("N", 1, 100000).Optional("1")}, "skip N steps", [this](const CommandArgs& a) -> Status {
    for (int k = 0; k < a.Int("N"); ++k)
      if (!SkipStep()) return a.Fail("not labelling, or every step is done");
    return Status::Ok();
  });
  add("unlabel", {}, "undo one label",
      [this](const CommandArgs& a) { return UnlabelStep() ? Status::Ok() : Status(a.Fail("at the first step")); });
  add("label-finish", {}, "store the labels", [this](const CommandArgs&) { return FinishLabelling(); });
  add("label-cancel", {}, "drop the labels", [this](const CommandArgs&) { return CancelLabelling(), Status::Ok(); });
  add("replay", {ArgSpec::Word("K|off")}, "show stored label K", [this](const CommandArgs& a) -> Status {
    if (a.Word("K|off") == "off") return SetReplay(-1), Status::Ok();
    const int n = static_cast<int>(demo_.labels.size());
    Result<ArgValue> k = ParseArg(ArgSpec::Int("K", 0, std::max(0, n - 1)), a.Word("K|off"));
    if (!k || n == 0) return Error{"no label " + a.Word("K|off") + " (the demonstration has " + std::to_string(n) + ")"};
    SetReplay(k->integer);
    return Status::Ok();
  });
  add("cross", {ArgSpec::Choice("WEIGHTS", {"learned", "flat"}), ArgSpec::Int("PAIR", 0, 1000000).Optional("2")},
      "cross the open map (evaluation pair 0..4, default 2, or the clicked ends)", [this](const CommandArgs& a) -> Status {
        // a script's crossing is there when the command returns (docs/workbench-terrain.md)
        if (Status s = Cross(a.Word("WEIGHTS") == "learned", a.Int("PAIR")); !s) return s;
        return WaitCrossings(120);
      });
  add("cross-ends", {ArgSpec::Number("X0"), ArgSpec::Number("Y0"), ArgSpec::Number("X1"), ArgSpec::Number("Y1")},
      "set the crossing's start and goal (metres)", [this](const CommandArgs& a) -> Status {
        const tr::Point start{a.Number("X0"), a.Number("Y0")}, goal{a.Number("X1"), a.Number("Y1")};
        if (!map_.Contains({start.x, start.y}) || !map_.Contains({goal.x, goal.y}))
          return Error{"the crossing's start and goal must lie on the map"};
        cross_start_ = start, cross_goal_ = goal;
        return Status::Ok();
      });
  add("cross-ends-clear", {}, "clear the crossing's start and goal",
      [this](const CommandArgs&) { return ClearCrossEnds(), Status::Ok(); });
  add("wait-cross", {}, "end the stepping animation (the robot at its last step)", [this](const CommandArgs&) -> Status {
    if (!crossing_) return Error{"no crossing (terrain cross learned|flat)"};
    FinishCrossingAnimation();
    return Status::Ok();
  });
  add("compare", {}, "every evaluation pair, learned and flat", [this](const CommandArgs&) -> Status {
    if (Status s = CompareCrossings(); !s) return s;
    return WaitCrossings(300);
  });
  add("import", {ArgSpec::PathIn("FILE.png")}, "import a 16-bit PNG height map",
      [this](const CommandArgs& a) { return Open(a.Path("FILE.png")); });
  add("export", {ArgSpec::PathOut("FILE.png")}, "export a 16-bit PNG height map", [this](const CommandArgs& a) -> Status {
    if (!EndsWith(a.Path("FILE.png"), ".png")) return Error{"terrain export writes a .png"};
    return Save(a.Path("FILE.png"));
  });
  add("expect",
      {ArgSpec::Choice("WHAT", {"labels", "points", "tool", "undo", "dirty", "labelling", "crossed", "message"}),
       ArgSpec::Rest("VALUE")},
      "check a count, a state or the last message; fails the script otherwise",
      [this](const CommandArgs& a) { return Expect(a); });
  return t;
}

Status TerrainTask::SetPairs(const CommandArgs& a, const std::vector<std::string>& words,
                             const std::vector<std::pair<ArgSpec, double*>>& settings,
                             const std::function<std::optional<Status>(const std::string&)>& direction) {
  if (words.size() % 2 != 0) return a.Fail("settings come as NAME VALUE pairs");
  for (size_t i = 0; i + 1 < words.size(); i += 2) {
    if (words[i] == "direction" && direction) {
      if (Status s = *direction(words[i + 1]); !s) return s;
      continue;
    }
    bool known = false;
    for (const auto& [spec, target] : settings) {
      if (spec.name != words[i]) continue;
      Result<ArgValue> v = a.Parse(spec, words[i + 1]);
      if (!v) return v.error();
      *target = v->number;
      known = true;
    }
    if (!known) return a.Fail("no setting \"" + words[i] + "\"");
  }
  return Status::Ok();
}

Status TerrainTask::Expect(const CommandArgs& a) const {
  const std::string& what = a.Word("WHAT");
  std::string want;
  for (const std::string& w : a.Rest("VALUE")) want += (want.empty() ? "" : " ") + w;
  if (what == "message") {  // words of the last message (e.g. "off" after a waypoint off the map)
    if (last_message_.text.find(want) == std::string::npos)
      return Error{"expected the last message to contain \"" + want + "\", it is \"" + last_message_.text + "\""};
    return Status::Ok();
  }
  auto flag = [](bool b) { return std::string(b ? "true" : "false"); };
  std::string actual;
  if (what == "labels") actual = std::to_string(labeling_ ? labeling_->NumLabels() : demo_.labels.size());
  else if (what == "points") actual = std::to_string(demo_.body_path.size());
  else if (what == "tool") actual = TerrainToolName(tool_);
  else if (what == "undo") actual = std::to_string(undo_.size());
  else if (what == "dirty") actual = flag(Dirty());
  else if (what == "labelling") actual = flag(labeling_.has_value());
  else actual = flag(crossing_ && crossing_->execution.success);  // crossed
  if (actual != want) return Error{"expected terrain " + what + " " + want + ", found " + actual};
  return Status::Ok();
}

std::optional<Status> TerrainTask::Command(const std::vector<std::string>& w, const CommandPaths& paths) {
  if (w.empty() || w[0] != "terrain") return std::nullopt;
  return Commands()->Dispatch(w, paths);
}

const CommandTable* TerrainTask::Commands() const {
  if (!commands_) commands_ = std::make_unique<CommandTable>(const_cast<TerrainTask*>(this)->BuildCommandTable());
  return commands_.get();
}

engine::Json TerrainTask::Report() const {
  const auto [lo, hi] = map_.Range();
  engine::Json j;
  j["terrain"] = {{"name", map_.name}, {"width", map_.width}, {"height", map_.height}, {"cell_size", map_.cell_size},
                  {"width_m", map_.WidthMetres()}, {"height_m", map_.HeightMetres()}, {"range", {lo, hi}}};
  j["tool"] = TerrainToolName(tool_);
  j["undo"] = undo_.size();
  j["dirty"] = Dirty();
  engine::Json path = engine::Json::array();
  for (const tr::Point& p : demo_.body_path) path.push_back({p.x, p.y});
  j["demonstration"] = {{"points", demo_.body_path.size()}, {"labels", demo_.labels.size()}, {"body_path", path}};
  if (labeling_)
    j["labelling"] = {{"step", labeling_->Index()}, {"steps", labeling_->Steps().size()}, {"labels", labeling_->NumLabels()}};
  const LearnedBox::Value v = learned_->Get();
  if (v.weights.size() == tr::kNumWeights) {
    engine::Json weights;
    for (int k = 0; k < tr::kNumWeights; ++k) weights[tr::FeatureNames()[static_cast<size_t>(k)]] = v.weights[k];
    j["learned"] = {{"learner", v.learner}, {"iterations", v.iterations}, {"terrain", v.terrain}, {"weights", weights}};
  }
  if (crossing_) {
    const tr::Execution& e = crossing_->execution;
    j["crossing"] = {{"weights", crossing_->weights_name}, {"planned", e.planned}, {"success", e.success},
                     {"fell", e.fell}, {"bad_footholds", e.bad_footholds}, {"steps", e.steps.size()},
                     {"shown_step", crossing_->position}, {"failure", e.failure},
                     {"start", {crossing_->start.x, crossing_->start.y}}, {"goal", {crossing_->goal.x, crossing_->goal.y}},
                     {"current", CrossingCurrent()}, {"result", CrossingResult()}};
  }
  if (previous_) j["previous_crossing"] = {{"weights", previous_->weights_name}, {"success", previous_->execution.success},
                                          {"bad_footholds", previous_->execution.bad_footholds}, {"fell", previous_->execution.fell},
                                          {"shown", !PreviousResult().empty()}};
  if (!comparison_.empty()) {
    engine::Json rows = engine::Json::array();
    for (const CrossingSummary& r : comparison_)
      rows.push_back({{"weights", r.weights_name}, {"crossings", r.crossings}, {"successes", r.successes},
                      {"bad_footholds", r.bad_footholds}, {"falls", r.falls}});
    j["comparison"] = rows;
  }
  j["message"] = last_message_.text;
  return j;
}

std::unique_ptr<Task> MakeTerrainTask() { return std::make_unique<TerrainTask>(); }

}  // namespace apprentice::tasks::terrain
