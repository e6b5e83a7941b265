// GridworldTask: the tools and the pointer, the demonstration being laid and its driving keys,
// the demonstration list and replay.

#include <algorithm>
#include <cmath>

#include "engine/plural.h"
#include "engine/input.h"
#include "engine/solvers.h"
#include "tasks/gridworld/session.h"

namespace apprentice::tasks::gridworld {

namespace {
Cell CellAt(engine::Vec2 p) { return {static_cast<int>(std::floor(p.x)), static_cast<int>(std::floor(p.y))}; }
}  // namespace

void GridworldTask::Hover(std::optional<engine::Vec2> p) {
  hovered_.reset();
  if (p && doc_.world.Contains(CellAt(*p))) hovered_ = CellAt(*p);
}

// the tools take a press inside the world (the pan tool none: the scene pans with it); while the
// button is held the pointer's cell is clamped to the world
void GridworldTask::PointerDown(engine::Vec2 p, const KeyInput&) {
  const Cell cell = CellAt(p);
  if (!doc_.world.Contains(cell) || tool_ == Tool::kPan) return;
  pointer_down_ = true;
  PointerDown(cell);
}

void GridworldTask::PointerDrag(engine::Vec2 p, const KeyInput&) {
  if (!pointer_down_) return;
  const Cell cell = CellAt(p);
  PointerDrag(Cell{std::clamp(cell.x, 0, doc_.world.width - 1), std::clamp(cell.y, 0, doc_.world.height - 1)});
}

void GridworldTask::PointerUp(engine::Vec2 p, const KeyInput&) {
  if (!pointer_down_) return;
  pointer_down_ = false;
  const Cell cell = CellAt(p);
  PointerUp(Cell{std::clamp(cell.x, 0, doc_.world.width - 1), std::clamp(cell.y, 0, doc_.world.height - 1)});
}

void GridworldTask::Keys(const KeyInput& keys, double) {
  using namespace engine::keys;
  for (int key : keys.pressed) {
    switch (key) {
      case 'D': SetTool(Tool::kDemo); break;
      case 'B': SetTool(Tool::kBrush); break;
      case 'R': SetTool(Tool::kRect); break;
      case 'F': SetTool(Tool::kFill); break;
      case 'S': SetTool(Tool::kStart); break;
      case 'G': SetTool(Tool::kGoal); break;
      case 'H': SetTool(Tool::kPan); break;
      case 'T': overlays_.fill = CellFill::kTerrain; break;
      case 'W': overlays_.fill = CellFill::kReward; break;
      case 'V': overlays_.fill = CellFill::kValue; break;
      case 'A': overlays_.arrows = !overlays_.arrows; break;
      case 'M': overlays_.demos = !overlays_.demos; break;
      case 'N': overlays_.numbers = !overlays_.numbers; break;
      case kRight: DriveDemo(0); break;
      case kUp: DriveDemo(1); break;
      case kLeft: DriveDemo(2); break;
      case kDown: DriveDemo(3); break;
      case kEnter:
      case kKeypadEnter: FinishDemo(); break;
      case kEscape: CancelDemo(); break;
      case kBackspace: PopDemoCell(); break;
      case kDelete: DeleteDemo(selected_demo_); break;
      case kSpace: SetPlaying(!playing_); break;
      default:
        if (key >= '1' && key <= '9') SetBrushTerrain(key - '1');
        break;
    }
  }
}

void GridworldTask::SetTool(Tool tool) {
  tool_ = tool;
  rect_anchor_.reset();
  rect_corner_.reset();
}

void GridworldTask::SetBrushTerrain(int terrain) {
  if (terrain >= 0 && terrain < static_cast<int>(doc_.world.terrains.size())) brush_terrain_ = terrain;
}

void GridworldTask::PointerDown(Cell cell) {
  const GridWorld& w = doc_.world;
  const std::string terrain_name =
      brush_terrain_ < static_cast<int>(w.terrains.size()) ? w.terrains[brush_terrain_].name : "?";
  switch (tool_) {
    case Tool::kPan:
      break;
    case Tool::kBrush:
      stroke_before_ = doc_;
      last_stroke_cell_ = cell;
      if (PaintCell(&doc_.world, cell, brush_terrain_)) DocumentChanged();
      break;
    case Tool::kRect:
      rect_anchor_ = rect_corner_ = cell;
      break;
    case Tool::kFill:
      Edit("fill with " + terrain_name, [&](Document& d) { FloodFill(&d.world, cell, brush_terrain_); });
      break;
    case Tool::kStart:
      Edit("toggle start cell", [&](Document& d) { ToggleStart(&d.world, cell); });
      break;
    case Tool::kGoal:
      Edit("set goal", [&](Document& d) { SetGoal(&d.world, cell); });
      break;
    case Tool::kDemo:
      recorder_.Click(w, cell);
      last_stroke_cell_ = cell;
      if (recorder_.ReachedGoal(w)) FinishDemo();
      break;
  }
}

void GridworldTask::PointerDrag(Cell cell) {
  if (last_stroke_cell_ && *last_stroke_cell_ == cell && tool_ != Tool::kRect) return;
  switch (tool_) {
    case Tool::kBrush: {
      if (!stroke_before_) return;
      // paint every cell on the way, so fast strokes leave no gaps
      const std::vector<Cell> route = ShortestRoute(doc_.world, last_stroke_cell_.value_or(cell), cell);
      bool changed = false;
      for (const Cell& c : route) changed |= PaintCell(&doc_.world, c, brush_terrain_);
      if (changed) DocumentChanged();
      last_stroke_cell_ = cell;
      break;
    }
    case Tool::kRect:
      if (rect_anchor_) rect_corner_ = cell;
      break;
    case Tool::kDemo:
      if (!recorder_.Empty() && last_stroke_cell_) {
        recorder_.Click(doc_.world, cell);
        last_stroke_cell_ = cell;
        if (recorder_.ReachedGoal(doc_.world)) FinishDemo();
      }
      break;
    default:
      break;
  }
}

void GridworldTask::PointerUp(Cell cell) {
  const GridWorld& w = doc_.world;
  const std::string terrain_name =
      brush_terrain_ < static_cast<int>(w.terrains.size()) ? w.terrains[brush_terrain_].name : "?";
  if (tool_ == Tool::kBrush && stroke_before_) {
    Document before = std::move(*stroke_before_);
    stroke_before_.reset();
    Commit("paint " + terrain_name, std::move(before));
  } else if (tool_ == Tool::kRect && rect_anchor_) {
    const Cell a = *rect_anchor_;
    rect_anchor_.reset();
    rect_corner_.reset();
    Edit("rectangle of " + terrain_name, [&](Document& d) { FillRect(&d.world, a, cell, brush_terrain_); });
  }
  last_stroke_cell_.reset();
}

void GridworldTask::DriveDemo(int action) {
  if (tool_ != Tool::kDemo) SetTool(Tool::kDemo);
  recorder_.Step(doc_.world, action);
  if (recorder_.ReachedGoal(doc_.world)) FinishDemo();
}

void GridworldTask::PopDemoCell() { recorder_.Pop(); }

bool GridworldTask::FinishDemo() {
  if (recorder_.Cells().size() < 2) {
    Say("a demonstration needs at least two cells: click cells or drive with the arrow keys", true);
    return false;
  }
  const engine::Trajectory t = recorder_.ToTrajectory(doc_.world);
  recorder_.Clear();
  Edit("add demonstration", [&](Document& d) {
    if (d.demos.trajectories.empty()) d.demos.source = "human";
    d.demos.trajectories.push_back(t);
  });
  selected_demo_ = static_cast<int>(doc_.demos.trajectories.size()) - 1;
  timeline_ = 0;
  Say("added demonstration " + std::to_string(selected_demo_ + 1) + " (" + engine::Count(static_cast<long long>(t.states.size()), "cell") + ")");
  return true;
}

Status GridworldTask::AddExpertDemo() {
  if (!mdp_) return Error{"the world has no valid MDP"};
  if (!HasTrueWeights()) return Error{"this scenario has no true weights, so there is no expert to ask"};
  const engine::Reward reward = engine::LinearReward(*mdp_, doc_.world.true_weights);
  const engine::ValueIterationResult vi = engine::SolveValueIteration(*mdp_, reward);
  const GridWorld& w = doc_.world;
  const int index = static_cast<int>(doc_.demos.trajectories.size());
  // cycle through the start cells so repeated clicks give different demonstrations
  Cell start = DefaultStart(w);
  if (!w.starts.empty()) start = w.starts[index % w.starts.size()];
  else start = w.CellOf(static_cast<engine::StateId>((static_cast<int64_t>(index) * 7919 + w.NumCells() / 3) % w.NumCells()));
  const engine::Trajectory t = GreedyPath(w, vi.greedy, start, 2 * (w.width + w.height));
  Edit("add expert demonstration", [&](Document& d) {
    if (d.demos.trajectories.empty()) d.demos.source = "expert";
    d.demos.trajectories.push_back(t);
  });
  selected_demo_ = static_cast<int>(doc_.demos.trajectories.size()) - 1;
  timeline_ = 0;
  Say("added an expert demonstration (" + engine::Count(static_cast<long long>(t.states.size()), "cell") + ", greedy under the true weights)");
  return Status::Ok();
}

bool GridworldTask::DeleteDemo(int index) {
  if (index < 0 || index >= static_cast<int>(doc_.demos.trajectories.size())) return false;
  Edit("delete demonstration " + std::to_string(index + 1),
       [&](Document& d) { d.demos.trajectories.erase(d.demos.trajectories.begin() + index); });
  playing_ = false;
  timeline_ = 0;
  return true;
}

void GridworldTask::SelectDemo(int index) {
  const int n = static_cast<int>(doc_.demos.trajectories.size());
  selected_demo_ = n == 0 ? -1 : std::clamp(index, 0, n - 1);
  timeline_ = 0;
  playing_ = false;
}

int GridworldTask::TimelineLength() const {
  if (selected_demo_ < 0) return 0;
  return static_cast<int>(doc_.demos.trajectories[selected_demo_].states.size());
}

void GridworldTask::SetPlaying(bool playing) {
  if (selected_demo_ < 0) playing = false;
  if (playing && timeline_ >= TimelineLength() - 1) timeline_ = 0;
  playing_ = playing;
}

void GridworldTask::SetTimeline(float t) { timeline_ = std::clamp(t, 0.0f, std::max(0.0f, TimelineLength() - 1.0f)); }

void GridworldTask::Tick(double dt) {
  if (!playing_) return;
  timeline_ += static_cast<float>(dt) * 6.0f;  // six cells a second: slow enough to follow on a projector
  if (timeline_ >= TimelineLength() - 1) {
    timeline_ = std::max(0.0f, TimelineLength() - 1.0f);
    playing_ = false;
  }
}

}  // namespace apprentice::tasks::gridworld
