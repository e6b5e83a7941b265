// The terrain task's scene (height map, contours, paths, footholds, the robot) and its keys and
// animation (session.h).

#include "tasks/terrain/session.h"
#include "engine/palette.h"

#include "tasks/terrain/session_internal.h"

namespace apprentice::tasks::terrain {

namespace tr = tasks::terrain;
namespace ln = learners;
using engine::PackRgba;
using engine::Vec2;

using namespace detail;

// ---- drawing ----

void TerrainTask::Draw(engine::DrawList* out) {
  // contours are left out while a brush drag repaints the map every frame (they come back on release)
  const bool contours = contours_ && !stroking_;
  if (field_version_ != map_version_ || field_contours_ != contours) {
    field_cache_.Clear();
    tr::DrawHeightField(map_, map_version_, &field_cache_);
    if (contours) {
      const auto [lo, hi] = map_.Range();
      // about ten lines over the range, at a round interval
      const double span = std::max(1e-3, static_cast<double>(hi - lo));
      double interval = 0.01;
      for (double c : {0.01, 0.02, 0.025, 0.05, 0.1, 0.2, 0.25, 0.5, 1.0})
        if (span / c <= 12) {
          interval = c;
          break;
        }
      tr::DrawContours(map_, interval, &field_cache_);
    }
    field_version_ = map_version_;
    field_contours_ = contours;
  }
  out->fields.insert(out->fields.end(), field_cache_.fields.begin(), field_cache_.fields.end());
  out->segments.insert(out->segments.end(), field_cache_.segments.begin(), field_cache_.segments.end());
  out->polylines.insert(out->polylines.end(), field_cache_.polylines.begin(), field_cache_.polylines.end());

  // footholds 3 cm across: readable on a projected 5 m board
  const float r_foot = static_cast<float>(0.03 / map_.cell_size);
  // the demonstration: body path, and each label's nominal (white) → chosen (orange) foothold
  if (show_demo_ && !labeling_ && !demo_.body_path.empty()) {
    // the straight walk the labels were made along (lecture protocol), faint under the body path
    if (!demo_.label_path.empty()) tr::DrawBodyPath(map_, demo_.label_path, engine::palette::kDemonstrationFaint, out);
    tr::DrawBodyPath(map_, demo_.body_path, engine::palette::kDemonstration, out);
    for (const tr::Point& p : demo_.body_path) out->discs.push_back({ToWorld(p), 2.2f, engine::palette::kDemonstration, PackRgba(0, 0, 0), 1.0f});
    for (const tr::FootstepLabel& l : demo_.labels) {
      const Vec2 n{l.nominal.i + 0.5f, l.nominal.j + 0.5f}, c{l.chosen.i + 0.5f, l.chosen.j + 0.5f};
      out->segments.push_back({n, c, PackRgba(0, 0, 0), 2.0f});
      out->discs.push_back({n, r_foot * 0.7f, PackRgba(255, 255, 255), PackRgba(0, 0, 0), 1.0f});
      out->discs.push_back({c, r_foot, engine::palette::kDemonstration, PackRgba(0, 0, 0), 1.5f});
    }
  }
  // the robot at one nominal step, the stepping leg on `foot`
  auto robot_at = [&](const tr::NominalStep& s, tr::CellIndex foot) {
    std::array<tr::Point, 4> feet;
    for (int leg = 0; leg < 4; ++leg) feet[static_cast<size_t>(leg)] = tr::HipPosition(q_, s.pose, leg);
    feet[static_cast<size_t>(s.leg)] = map_.CenterOf(foot);
    tr::DrawQuadruped(q_, map_, s.pose, feet, {}, out);
  };
  if (replay_ >= 0 && replay_ < static_cast<int>(demo_.labels.size())) {
    const tr::FootstepLabel& l = demo_.labels[static_cast<size_t>(replay_)];
    const auto& steps = DemoSteps();
    if (l.step >= 0 && l.step < static_cast<int>(steps.size())) {
      robot_at(steps[static_cast<size_t>(l.step)], l.chosen);
      tr::DrawSearchArea(q_, steps[static_cast<size_t>(l.step)], &l.chosen, out);
    }
  }
  if (labeling_) {
    tr::DrawBodyPath(map_, demo_.body_path, engine::palette::kDemonstration, out);
    const tr::Demonstration so_far = labeling_->ToDemonstration(map_.name);
    for (const tr::FootstepLabel& l : so_far.labels)
      out->discs.push_back({{l.chosen.i + 0.5f, l.chosen.j + 0.5f}, r_foot, engine::palette::kDemonstration, PackRgba(0, 0, 0), 1.5f});
    if (!labeling_->Finished()) {
      const tr::NominalStep& s = labeling_->Current();
      robot_at(s, s.nominal);
      tr::DrawSearchArea(q_, s, nullptr, out);
      // the nominal foot, ringed so it reads at any zoom
      out->polylines.push_back(Circle({s.nominal.i + 0.5f, s.nominal.j + 0.5f}, 1.5f, PackRgba(255, 255, 255), 2.0f));
    }
  }
  if (previous_ && previous_->map_version == map_version_) {
    // the other weights' crossing: its path and footholds in orange, the bad ones red
    const tr::Execution& e = previous_->execution;
    tr::DrawBodyPath(map_, e.body_path, PackRgba(255, 150, 30, 230), out);
    for (const tr::ExecutedStep& ex : e.steps)
      out->discs.push_back({{ex.foot.i + 0.5f, ex.foot.j + 0.5f}, r_foot * (ex.verdict.bad ? 0.8f : 0.5f),
                            ex.verdict.bad ? engine::palette::kDanger : PackRgba(255, 150, 30), PackRgba(0, 0, 0),
                            ex.verdict.bad ? 1.5f : 0.5f});
  }
  if (crossing_) {
    const TerrainCrossing& c = *crossing_;
    if (c.map_version == map_version_ && model_ && model_version_ == map_version_) {
      const size_t n = c.execution.steps.size();
      const size_t k = n == 0 ? 0 : std::min(n - 1, static_cast<size_t>(c.position));
      // the footholds so far, large enough to count the bad ones (red) from the back of a room
      for (size_t j = 0; j <= k && j < n; ++j) {
        const tr::ExecutedStep& ex = c.execution.steps[j];
        out->discs.push_back({{ex.foot.i + 0.5f, ex.foot.j + 0.5f}, r_foot * 0.8f,
                              ex.verdict.bad ? engine::palette::kDanger : engine::palette::kLearner, PackRgba(0, 0, 0), 1.0f});
      }
      tr::DrawExecution(*model_, q_, c.execution, k, out);
    }
  }
  if (tool_ == TerrainTool::kCross || CrossingCurrent()) {
    std::optional<tr::Point> s = cross_start_, g = cross_goal_;
    if (CrossingCurrent()) s = crossing_->start, g = crossing_->goal;
    if (s) out->discs.push_back({ToWorld(*s), 3.0f, engine::palette::kStart, PackRgba(0, 0, 0), 2.0f});
    if (g) out->discs.push_back({ToWorld(*g), 3.0f, engine::palette::kGoal, PackRgba(0, 0, 0), 2.0f});
  }
  // tool previews
  if (hover_ && IsBrush(tool_))
    out->polylines.push_back(Circle(*hover_, static_cast<float>(brush_.radius / map_.cell_size), PackRgba(255, 255, 255), 2.0f));
  if (rect_a_ && rect_b_) {
    const Vec2 a = ToWorld(*rect_a_), b = ToWorld(*rect_b_);
    out->polylines.push_back({{a, {b.x, a.y}, b, {a.x, b.y}}, PackRgba(255, 255, 255), 2.0f, true});
  }
}

std::vector<LegendEntry> TerrainTask::Legend(bool learned) const {
  std::vector<LegendEntry> out;
  // the height field's ends (DrawHeightField's ramp: green lowland … grey-white heights) and contours
  {
    const auto [lo, hi] = map_.Range();
    out.push_back({PackRgba(38, 89, 55), "low " + Fixed(lo, 2) + " m", true});
    out.push_back({PackRgba(230, 230, 225), "high " + Fixed(hi, 2) + " m", true});
    if (contours_) out.push_back({PackRgba(40, 30, 20, 200), "contour"});
  }
  if (replay_ >= 0 || (labeling_ && !labeling_->Finished())) out.push_back({engine::palette::kRobot, "robot's foot", true});
  if ((show_demo_ || labeling_) && !demo_.body_path.empty()) out.push_back({engine::palette::kDemonstration, "body path"});
  if (show_demo_ && !labeling_ && !demo_.label_path.empty())
    out.push_back({engine::palette::kDemonstrationFaint, "walk the labels were made on"});
  if (show_demo_ && !labeling_ && !demo_.labels.empty()) {
    out.push_back({PackRgba(255, 255, 255), "nominal foot", true});
    out.push_back({engine::palette::kDemonstration, "labelled foothold", true});
  }
  if (labeling_) out.push_back({PackRgba(255, 220, 0), "search area"});
  // "learned (hal, 40 iterations on training)" → "learned crossing"
  auto name = [](const TerrainCrossing& c) { return c.weights_name.substr(0, c.weights_name.find(' ')) + " crossing"; };
  const bool crossing = crossing_ && crossing_->map_version == map_version_;
  if (learned) {
    // DrawFootholdCost's ramp: dark blue cheap → yellow → red dear
    out.push_back({PackRgba(20, 30, 90), "cheap foothold", true});
    out.push_back({PackRgba(200, 30, 30), "dear foothold", true});
    out.push_back({PackRgba(255, 255, 255), "plan under the iteration's w"});
  }
  else if (crossing) out.push_back({PackRgba(255, 255, 255), name(*crossing_)});
  if (crossing) {
    out.push_back({engine::palette::kLearner, "foothold", true});
    out.push_back({engine::palette::kDanger, "bad foothold", true});
  }
  if (previous_ && previous_->map_version == map_version_) out.push_back({PackRgba(255, 150, 30), name(*previous_)});  // the Cross tab says "in orange"
  if (crossing || tool_ == TerrainTool::kCross) {
    out.push_back({engine::palette::kStart, "start", true});
    out.push_back({engine::palette::kGoal, "goal", true});
  }
  return out;
}

void TerrainTask::DrawLearned(const learners::LearnerRun& run, const learners::RecordPtr& record, engine::DrawList* out) {
  if (!record || record->weights.size() != tr::kNumWeights) return;
  auto data = learners::TaskData<RunData>(run);
  if (!data || !data->model) return;
  if (learned_cache_.record != record.get()) {
    learned_cache_.record = record.get();
    learned_cache_.list.Clear();
    // the learned foothold cost, translucent over the shading; then the crossing it plans
    tr::DrawFootholdCost(*data->model, record->weights, ++learned_field_serial_, &learned_cache_.list);
    for (engine::CellField& f : learned_cache_.list.fields)
      for (uint32_t& c : f.colors) c = (c & 0x00ffffffu) | (200u << 24);
    if (demo_.body_path.size() >= 2) {
      const tr::Execution e = tr::Execute(*data->model, q_, record->weights, demo_.body_path.front(), demo_.body_path.back());
      if (!e.steps.empty()) tr::DrawExecution(*data->model, q_, e, e.steps.size() - 1, &learned_cache_.list);
    }
  }
  const engine::DrawList& l = learned_cache_.list;
  out->fields.insert(out->fields.end(), l.fields.begin(), l.fields.end());
  out->polygons.insert(out->polygons.end(), l.polygons.begin(), l.polygons.end());
  out->discs.insert(out->discs.end(), l.discs.begin(), l.discs.end());
  out->segments.insert(out->segments.end(), l.segments.begin(), l.segments.end());
  out->polylines.insert(out->polylines.end(), l.polylines.begin(), l.polylines.end());
}

std::string TerrainTask::Caption() const {
  const auto [lo, hi] = map_.Range();
  std::string s = map_.name + " · " + Fixed(map_.WidthMetres()) + " × " + Fixed(map_.HeightMetres()) + " m · " +
                  std::to_string(map_.width) + " × " + std::to_string(map_.height) + " cells";
  if (labeling_) return s + " · " + LabelCounter();
  s += " · heights " + Fixed(lo) + " to " + Fixed(hi) + " m";
  if (!demo_.body_path.empty())
    s += " · " + std::to_string(demo_.labels.size()) + (demo_.labels.size() == 1 ? " label" : " labels");
  return s;
}

std::string TerrainTask::StatusText() const {
  std::string s = "tool: " + std::string(TerrainToolName(tool_));
  if (hover_) {
    const tr::Point p = ToMetres(*hover_);
    if (map_.Contains(p)) {
      const tr::CellIndex c = map_.CellOf(p);
      s += " · x " + Fixed(p.x) + " m, y " + Fixed(p.y) + " m · cell (" + std::to_string(c.i) + ", " + std::to_string(c.j) +
           ") · height " + Fixed(map_.At(c.i, c.j) * 100, 1) + " cm";
    }
  }
  return s;
}

// ---- keys and animation ----

void TerrainTask::Keys(const KeyInput& input, double) {
  for (int key : input.pressed) {
    if (labeling_) {
      if (key == 'N') {
        if (!SkipStep()) Say("every step is done: press Finish (Enter)");
        continue;
      }
      if (key == engine::keys::kBackspace) {
        if (!UnlabelStep()) Say("at the first step: nothing to undo");
        continue;
      }
      if (key == engine::keys::kEnter || key == engine::keys::kKeypadEnter) {
        (void)FinishLabelling();
        continue;
      }
      if (key == engine::keys::kEscape) {
        CancelLabelling();
        Say("labelling cancelled: the document's labels are unchanged");
        continue;
      }
    }
    if (key == engine::keys::kBackspace && tool_ == TerrainTool::kPath) {
      if (!RemoveLastWaypoint()) Say("the body path is empty");
      continue;
    }
    if (key == engine::keys::kSpace && crossing_) {
      SetCrossingPlaying(!crossing_->playing);
      continue;
    }
    if (key == 'C') {
      contours_ = !contours_;
      continue;
    }
    if (key == 'X' && tool_ == TerrainTool::kCross && cross_start_ && cross_goal_) {
      if (Status s = Cross(true); !s) Say(s.error().message, true);
      continue;
    }
    for (const ToolInfo& t : kTools)
      if (t.key == key) SetTool(t.tool);
  }
}

void TerrainTask::Tick(double dt) {
  PollCrossings();
  if (!crossing_ || !crossing_->playing) return;
  // the robot walks about eight footsteps a second
  const double n = static_cast<double>(crossing_->execution.steps.size());
  crossing_->position = std::min(n, crossing_->position + 8.0 * std::clamp(dt, 0.0, 0.1));
  if (crossing_->position >= n) crossing_->playing = false;
}

std::vector<std::pair<std::string, std::string>> TerrainTask::KeyHelp() const {
  return {{"R E F M O", "brushes: raise, lower, flatten, smooth, noise"},
          {"T Y U B G", "primitives: step, stairs, ramp, rocks, gap (drag a rectangle)"},
          {"P", "body path: click waypoints; Backspace removes the last"},
          {"J", "label footsteps: click in the yellow square"},
          {"N / Backspace / Enter", "labelling: skip / undo / finish"},
          {"X", "cross: click start and goal, X crosses"},
          {"Space", "play / pause the crossing"},
          {"C", "contour lines on / off"}};
}

}  // namespace apprentice::tasks::terrain
