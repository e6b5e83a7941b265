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

std::optional<Status> TerrainTask::Command(const std::vector<std::string>& w, const CommandPaths& paths) {
  if (w.empty() || w[0] != "terrain") return std::nullopt;
  return CommandImpl(w, paths);
}

Status TerrainTask::CommandImpl(const std::vector<std::string>& w, const CommandPaths& paths) {
  auto number = [&](size_t i, double* out) -> Status {
    if (i >= w.size()) return Error{"terrain " + w[1] + ": a number is missing"};
    Result<double> v = ParseNumber(w[i]);
    if (!v) return v.error();
    *out = *v;
    return Status::Ok();
  };
  const std::string usage =
      "terrain tool NAME | brush radius R strength S blend B | primitive height H count N direction x|y radius R | "
      "contours on|off | waypoint X Y | clear-path | label-begin | label X Y | label-cell I J | skip | unlabel | "
      "label-finish | label-cancel | replay K|off | cross learned|flat [PAIR] | cross-ends X0 Y0 X1 Y1 | "
      "wait-cross | compare | import FILE.png | export FILE.png | expect WHAT VALUE";
  if (w.size() < 2) return Error{"usage: " + usage};
  const std::string& c = w[1];
  if (c == "tool") {
    if (w.size() < 3) return Error{"terrain tool raise|lower|flatten|smooth|noise|step|stairs|ramp|rocks|gap|path|label|cross"};
    auto t = ParseTerrainTool(w[2]);
    if (!t) return Error{"unknown terrain tool \"" + w[2] + "\""};
    SetTool(*t);
    if (*t == TerrainTool::kLabel && !labeling_) return Error{last_message_.text};
    return Status::Ok();
  }
  if (c == "brush" || c == "primitive") {
    for (size_t i = 2; i + 1 < w.size(); i += 2) {
      double v = 0;
      if (c == "primitive" && w[i] == "direction") {
        if (w[i + 1] != "x" && w[i + 1] != "y") return Error{"direction x|y"};
        primitive_.direction = w[i + 1] == "y";
        continue;
      }
      if (Status s = number(i + 1, &v); !s) return s;
      if (c == "brush" && w[i] == "radius" && v >= 0.02 && v <= 1.0) brush_.radius = v;
      else if (c == "brush" && w[i] == "strength" && v >= 0.0005 && v <= 0.2) brush_.strength = v;
      else if (c == "brush" && w[i] == "blend" && v > 0 && v <= 1) brush_.blend = v;
      else if (c == "primitive" && w[i] == "height" && v > 0 && v <= 1) primitive_.height = v;
      else if (c == "primitive" && w[i] == "count" && v >= 1 && v <= 400) primitive_.count = static_cast<int>(v);
      else if (c == "primitive" && w[i] == "radius" && v >= 0.02 && v <= 1) primitive_.radius = v;
      else
        return Error{"terrain " + c + ": bad \"" + w[i] + " " + w[i + 1] +
                     "\" (brush radius 0.02–1 m, strength 0.0005–0.2 m, blend 0–1; primitive height 0–1 m, count "
                     "1–400, radius 0.02–1 m, direction x|y)"};
    }
    return Status::Ok();
  }
  if (c == "contours") {
    contours_ = w.size() < 3 || w[2] == "on";
    return Status::Ok();
  }
  if (c == "waypoint") {
    double x, y;
    if (Status s = number(2, &x); !s) return s;
    if (Status s = number(3, &y); !s) return s;
    return AddWaypoint({x, y});
  }
  if (c == "clear-path") return ClearPath(), Status::Ok();
  if (c == "label-begin") return BeginLabelling();
  if (c == "label" || c == "label-cell") {
    double x, y;
    if (Status s = number(2, &x); !s) return s;
    if (Status s = number(3, &y); !s) return s;
    if (c == "label") return LabelAt({x, y});
    // cells are range-checked before the cast (1e300 is an error, not undefined behaviour)
    if (!(std::abs(x) < 1e6 && std::abs(y) < 1e6)) return Error{"label-cell: no cell (" + w[2] + ", " + w[3] + ")"};
    return LabelCell({static_cast<int>(x), static_cast<int>(y)});
  }
  if (c == "label-nominal") {  // labels the current step's nominal cell (scripts and demos)
    if (!labeling_ || labeling_->Finished()) return Error{"not labelling, or every step is done"};
    return LabelCell(labeling_->Current().nominal);
  }
  if (c == "skip") {
    int n = 1;
    if (w.size() > 2) n = std::atoi(w[2].c_str());
    for (int k = 0; k < n; ++k)
      if (!SkipStep()) return Error{"terrain skip: not labelling, or every step is done"};
    return Status::Ok();
  }
  if (c == "unlabel") return UnlabelStep() ? Status::Ok() : Status(Error{"terrain unlabel: at the first step"});
  if (c == "label-finish") return FinishLabelling();
  if (c == "label-cancel") return CancelLabelling(), Status::Ok();
  if (c == "replay") {
    if (w.size() < 3) return Error{"terrain replay K|off"};
    if (w[2] == "off") return SetReplay(-1), Status::Ok();
    double k;
    if (Status s = number(2, &k); !s) return s;
    if (k < 0 || k >= static_cast<double>(demo_.labels.size()))
      return Error{"no label " + w[2] + " (the demonstration has " + std::to_string(demo_.labels.size()) + ")"};
    SetReplay(static_cast<int>(k));
    return Status::Ok();
  }
  if (c == "cross") {
    if (w.size() < 3 || (w[2] != "learned" && w[2] != "flat")) return Error{"terrain cross learned|flat [PAIR 0..4]"};
    double pair = 2;
    if (w.size() > 3)
      if (Status s = number(3, &pair); !s) return s;
    // a script's crossing is there when the command returns (docs/workbench-terrain.md)
    if (!(pair >= 0 && pair < 1e6)) return Error{"start/goal pair " + w[3] + " does not exist"};
    if (Status s = Cross(w[2] == "learned", static_cast<int>(pair)); !s) return s;
    return WaitCrossings(120);
  }
  if (c == "cross-ends") {
    double v[4];
    for (int k = 0; k < 4; ++k)
      if (Status s = number(2 + static_cast<size_t>(k), &v[k]); !s) return s;
    if (!map_.Contains({v[0], v[1]}) || !map_.Contains({v[2], v[3]})) return Error{"the crossing's start and goal must lie on the map"};
    cross_start_ = tr::Point{v[0], v[1]}, cross_goal_ = tr::Point{v[2], v[3]};
    return Status::Ok();
  }
  if (c == "cross-ends-clear") return ClearCrossEnds(), Status::Ok();
  if (c == "wait-cross") {
    if (!crossing_) return Error{"no crossing (terrain cross learned|flat)"};
    FinishCrossingAnimation();
    return Status::Ok();
  }
  if (c == "compare") {
    if (Status s = CompareCrossings(); !s) return s;
    return WaitCrossings(300);
  }
  if (c == "import") {
    if (w.size() < 3) return Error{"terrain import FILE.png"};
    return Open(paths.input(w[2]));
  }
  if (c == "export") {
    if (w.size() < 3) return Error{"terrain export FILE.png"};
    const std::string file = paths.output(w[2]);
    if (!EndsWith(file, ".png")) return Error{"terrain export writes a .png"};
    return Save(file);
  }
  if (c == "expect") {
    if (w.size() < 4) return Error{"terrain expect labels|points|tool|undo|dirty|labelling|crossed|message VALUE"};
    std::string actual;
    const std::string& what = w[2];
    if (what == "labels") actual = std::to_string(labeling_ ? labeling_->NumLabels() : demo_.labels.size());
    else if (what == "points") actual = std::to_string(demo_.body_path.size());
    else if (what == "tool") actual = TerrainToolName(tool_);
    else if (what == "undo") actual = std::to_string(undo_.size());
    else if (what == "dirty") actual = Dirty() ? "true" : "false";
    else if (what == "labelling") actual = labeling_ ? "true" : "false";
    else if (what == "crossed") actual = crossing_ && crossing_->execution.success ? "true" : "false";
    else if (what == "message") {
      // a word of the last message (e.g. "off" after a waypoint off the map)
      std::string rest;
      for (size_t i = 3; i < w.size(); ++i) rest += (i > 3 ? " " : "") + w[i];
      if (last_message_.text.find(rest) == std::string::npos)
        return Error{"expected the last message to contain \"" + rest + "\", it is \"" + last_message_.text + "\""};
      return Status::Ok();
    } else
      return Error{"unknown terrain expectation \"" + what + "\""};
    if (actual != w[3]) return Error{"expected terrain " + what + " " + w[3] + ", found " + actual};
    return Status::Ok();
  }
  return Error{"unknown terrain command \"" + c + "\" (" + usage + ")"};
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
