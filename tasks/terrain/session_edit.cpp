// The terrain task's tools: brushes and primitives on the height map, the body path's waypoints,
// and labelling footholds in their search areas (session.h).

#include "tasks/terrain/session.h"

#include "tasks/terrain/session_internal.h"

namespace apprentice::tasks::terrain {

namespace tr = tasks::terrain;
namespace ln = learners;
using engine::PackRgba;
using engine::Vec2;

using namespace detail;

// ---- tools and pointer ----

void TerrainTask::SetTool(TerrainTool t) {
  if (labeling_ && t != TerrainTool::kLabel && labeling_->NumLabels() > 0) {
    // switching tools would drop the labels made so far: the teacher decides (Enter or Esc)
    return Say("finish (Enter) or cancel (Esc) the labelling first", true);
  }
  if (stroking_) terrain_history_.EndStroke(map_), stroking_ = false;
  rect_a_.reset(), rect_b_.reset();
  if (t != TerrainTool::kLabel) CancelLabelling();
  tool_ = t;
  if (t == TerrainTool::kLabel && !labeling_) {
    if (Status s = BeginLabelling(); !s) {
      Say(s.error().message, true);
      tool_ = TerrainTool::kPath;
    }
  }
}

tr::Brush TerrainTask::MakeBrush(tr::Point c) {
  tr::Brush b;
  b.center = c;
  b.radius = brush_.radius;
  b.seed = seed_++;
  b.target = flatten_target_;
  switch (tool_) {
    case TerrainTool::kRaise: b.kind = tr::BrushKind::kRaise, b.strength = brush_.strength; break;
    case TerrainTool::kLower: b.kind = tr::BrushKind::kLower, b.strength = brush_.strength; break;
    case TerrainTool::kFlatten: b.kind = tr::BrushKind::kFlatten, b.strength = brush_.blend; break;
    case TerrainTool::kSmooth: b.kind = tr::BrushKind::kSmooth, b.strength = brush_.blend; break;
    default: b.kind = tr::BrushKind::kNoise, b.strength = brush_.strength; break;
  }
  return b;
}

void TerrainTask::Dab(tr::Point c) {
  if (terrain_history_.Brush(&map_, MakeBrush(c), TerrainToolName(tool_))) MapChanged();
  last_dab_ = c;
}

tr::Primitive TerrainTask::MakePrimitive(tr::Point a, tr::Point b) const {
  tr::Primitive p;
  p.x0 = std::min(a.x, b.x), p.x1 = std::max(a.x, b.x);
  p.y0 = std::min(a.y, b.y), p.y1 = std::max(a.y, b.y);
  p.height = primitive_.height;
  p.count = primitive_.count;
  p.direction = primitive_.direction;
  p.radius = primitive_.radius;
  p.seed = seed_;
  switch (tool_) {
    case TerrainTool::kStep: p.kind = tr::PrimitiveKind::kStep; break;
    case TerrainTool::kStairs: p.kind = tr::PrimitiveKind::kStairs; break;
    case TerrainTool::kRamp: p.kind = tr::PrimitiveKind::kRamp; break;
    case TerrainTool::kRocks: p.kind = tr::PrimitiveKind::kRocks; break;
    default: p.kind = tr::PrimitiveKind::kGap; break;
  }
  return p;
}

void TerrainTask::PointerDown(Vec2 w, const KeyInput&) {
  const tr::Point p = ToMetres(w);
  if (IsBrush(tool_)) {
    if (!map_.Contains(p)) return;
    flatten_target_ = map_.Sample(p);
    terrain_history_.BeginStroke(map_, TerrainToolName(tool_));
    stroking_ = true;
    Dab(p);
  } else if (IsPrimitive(tool_)) {
    if (!map_.Contains(p)) return Say("start the rectangle on the map", true);
    rect_a_ = rect_b_ = p;
  } else if (tool_ == TerrainTool::kPath) {
    if (Status s = AddWaypoint(p); !s) Say(s.error().message, true);
  } else if (tool_ == TerrainTool::kLabel) {
    if (Status s = LabelAt(p); !s) Say(s.error().message, true);
  } else if (tool_ == TerrainTool::kCross) {
    if (!map_.Contains(p)) return Say("the crossing's start and goal must lie on the map", true);
    if (!cross_start_ || cross_goal_) {
      cross_start_ = p, cross_goal_.reset();
      Say("crossing start set: click its goal");
    } else {
      cross_goal_ = p;
      Say("crossing goal set: press Cross (Cross tab, or X again for the learned weights)");
    }
  }
}

void TerrainTask::PointerDrag(Vec2 w, const KeyInput&) {
  tr::Point p = ToMetres(w);
  if (stroking_ && last_dab_) {
    // dabs every third of the radius along the drag, so a fast drag still paints a stroke
    const double dx = p.x - last_dab_->x, dy = p.y - last_dab_->y;
    const double d = std::hypot(dx, dy), spacing = std::max(brush_.radius / 3, map_.cell_size);
    if (d < spacing) return;
    const tr::Point from = *last_dab_;
    const int n = static_cast<int>(d / spacing);
    for (int k = 1; k <= n; ++k) Dab({from.x + dx * k * spacing / d, from.y + dy * k * spacing / d});
  } else if (rect_a_) {
    p.x = std::clamp(p.x, 0.0, map_.WidthMetres());
    p.y = std::clamp(p.y, 0.0, map_.HeightMetres());
    rect_b_ = p;
  }
}

void TerrainTask::PointerUp(Vec2 w, const KeyInput& keys) {
  if (stroking_) {
    PointerDrag(w, keys);
    stroking_ = false;
    last_dab_.reset();
    if (terrain_history_.EndStroke(map_)) Push({EntryKind::kTerrain, TerrainToolName(tool_), {}, {}});
  } else if (rect_a_) {
    PointerDrag(w, keys);
    const tr::Primitive prim = MakePrimitive(*rect_a_, *rect_b_);
    rect_a_.reset(), rect_b_.reset();
    if (prim.x1 - prim.x0 < map_.cell_size || prim.y1 - prim.y0 < map_.cell_size)
      return Say("drag a rectangle to place the " + std::string(TerrainToolName(tool_)), true);
    if (terrain_history_.Stamp(&map_, prim, TerrainToolName(tool_))) {
      ++seed_;
      MapChanged();
      Push({EntryKind::kTerrain, TerrainToolName(tool_), {}, {}});
    }
  }
}

// ---- body path ----

Status TerrainTask::AddWaypoint(tr::Point p) {
  if (!map_.Contains(p))
    return Error{"waypoint (" + Fixed(p.x) + ", " + Fixed(p.y) + ") m is off the map (0–" + Fixed(map_.WidthMetres()) +
                 " × 0–" + Fixed(map_.HeightMetres()) + " m): not added"};
  // labels belong to the stepping sequence of this path: a stray click must not discard them
  if (!demo_.labels.empty())
    return Error{"this path has " + std::to_string(demo_.labels.size()) +
                 " footstep labels: Clear path (Demonstrate tab) to draw a new one"};
  tr::Demonstration d = demo_;
  d.body_path.push_back(p);
  EditDemo("add waypoint", d);
  return Status::Ok();
}

bool TerrainTask::RemoveLastWaypoint() {
  if (demo_.body_path.empty()) return false;
  if (!demo_.labels.empty()) {
    Say("this path has " + std::to_string(demo_.labels.size()) + " footstep labels: Clear path to draw a new one", true);
    return true;  // handled (refused with a message)
  }
  tr::Demonstration d = demo_;
  d.body_path.pop_back();
  d.labels.clear();
  d.label_path.clear();
  EditDemo("remove waypoint", d);
  return true;
}

void TerrainTask::ClearPath() {
  if (demo_.body_path.empty() && demo_.labels.empty()) return;
  CancelLabelling();
  tr::Demonstration d = demo_;
  d.body_path.clear();
  d.labels.clear();
  d.label_path.clear();
  EditDemo("clear body path", d);
}

// ---- labelling ----

Status TerrainTask::BeginLabelling() {
  if (demo_.body_path.size() < 2) return Error{"draw a body path first (Path tool, P: click at least two waypoints)"};
  if (Status s = tr::ValidateDemonstration(demo_, map_); !s) return s;
  labeling_.emplace(q_, map_, demo_.body_path);
  if (labeling_->Steps().empty()) {
    labeling_.reset();
    return Error{"the body path is too short for a step"};
  }
  tool_ = TerrainTool::kLabel;
  replay_ = -1;
  Say("labelling: click the best foothold in the yellow square (N skips, Backspace undoes, Enter finishes)");
  return Status::Ok();
}

Status TerrainTask::LabelAt(tr::Point p) {
  if (!map_.Contains(p)) return Error{"that point is off the map: no label"};
  return LabelCell(map_.CellOf(p));
}

Status TerrainTask::LabelCell(tr::CellIndex c) {
  if (!labeling_) return Error{"not labelling (Demonstrate tab ▸ Label footsteps)"};
  if (labeling_->Finished()) return Error{"every step is done: press Finish to keep the labels"};
  const tr::NominalStep step = labeling_->Current();
  const int r = q_.search_radius;
  if (std::abs(c.i - step.nominal.i) > r || std::abs(c.j - step.nominal.j) > r)
    return Error{"cell (" + std::to_string(c.i) + ", " + std::to_string(c.j) + ") is outside the search area (± " +
                 std::to_string(r) + " cells around (" + std::to_string(step.nominal.i) + ", " +
                 std::to_string(step.nominal.j) + ")): no label"};
  if (Status s = labeling_->Label(c); !s) return s;
  ++label_serial_;
  return Status::Ok();
}

bool TerrainTask::SkipStep() {
  if (!labeling_ || !labeling_->Skip()) return false;
  ++label_serial_;
  return true;
}

bool TerrainTask::UnlabelStep() {
  if (!labeling_ || !labeling_->Undo()) return false;
  ++label_serial_;
  return true;
}

Status TerrainTask::FinishLabelling() {
  if (!labeling_) return Error{"not labelling"};
  tr::Demonstration d = labeling_->ToDemonstration(map_.name);
  d.search_radius = q_.search_radius;
  labeling_.reset();
  tool_ = TerrainTool::kPath;
  EditDemo("label footsteps", d);
  Say("stored " + std::to_string(d.labels.size()) + " footstep labels");
  return Status::Ok();
}

void TerrainTask::CancelLabelling() {
  if (!labeling_) return;
  labeling_.reset();
  if (tool_ == TerrainTool::kLabel) tool_ = TerrainTool::kPath;
}

std::string TerrainTask::LabelCounter() const {
  if (!labeling_) return "";
  const size_t steps = labeling_->Steps().size();
  const size_t at = std::min(labeling_->Index() + 1, steps);
  return "label " + std::to_string(labeling_->NumLabels() + (labeling_->Finished() ? 0 : 1)) + " of ~20 · step " +
         std::to_string(at) + " of " + std::to_string(steps) + (labeling_->Finished() ? " · done: press Finish" : "");
}

void TerrainTask::SetReplay(int k) {
  replay_ = demo_.labels.empty() ? -1 : std::clamp(k, -1, static_cast<int>(demo_.labels.size()) - 1);
}

const std::vector<tr::NominalStep>& TerrainTask::DemoSteps() {
  if (demo_steps_version_ != version_) {
    demo_steps_version_ = version_;
    demo_steps_.clear();
    // the walk the labels index (the lecture's straight walk, or the body path)
    if (const auto& walk = tr::LabelWalk(demo_); walk.size() >= 2)
      demo_steps_ = tr::SteppingSequence(q_, map_, tr::BodyPath(walk));
  }
  return demo_steps_;
}

const std::vector<tr::ProfileSample>& TerrainTask::Profile() {
  if (profile_version_ != version_) {
    profile_version_ = version_;
    profile_.clear();
    if (demo_.body_path.size() >= 2) profile_ = tr::ElevationProfile(map_, demo_.body_path, map_.cell_size);
  }
  return profile_;
}

}  // namespace apprentice::tasks::terrain

// ---- edits without a pointer (Task::ApplyEdit) ----

namespace apprentice::tasks::terrain {

namespace {

// splitmix64: the seeded places an edit uses, in [0, 1)
double Unit(uint64_t seed, uint64_t k) {
  uint64_t z = seed * 0x9e3779b97f4a7c15ull + k * 0xbf58476d1ce4e5b9ull + 0x94d049bb133111ebull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

}  // namespace

std::vector<std::string> TerrainTask::EditKinds() const { return {"brush", "primitive", "waypoint", "footstep-label"}; }

Status TerrainTask::ApplyEdit(const std::string& kind, uint64_t seed) {
  if (stroking_ || rect_a_) return Error{"finish the drag first"};
  // a seeded point of the map's inner 80 % (a brush or a rectangle then lies on it)
  auto point = [&](uint64_t k) {
    return tr::Point{map_.WidthMetres() * (0.1 + 0.8 * Unit(seed, 2 * k)), map_.HeightMetres() * (0.1 + 0.8 * Unit(seed, 2 * k + 1))};
  };
  const uint64_t ids = next_id_;  // every undo step takes a new id (Push)
  const TerrainTool tool = tool_;
  if (kind == "brush" || kind == "primitive") {
    if (labeling_ && labeling_->NumLabels() > 0) return Error{kind + ": finish or cancel the labelling first"};
    CancelLabelling();
    const tr::Point a = point(0);
    if (kind == "brush") {
      tool_ = TerrainTool::kRaise;  // one dab, one stroke
      PointerDownMetres(a);
      PointerUpMetres(a);
    } else {
      tool_ = TerrainTool::kStep;  // a rectangle of a tenth of the map beside a
      const tr::Point b{std::min(a.x + 0.1 * map_.WidthMetres(), map_.WidthMetres()),
                        std::min(a.y + 0.1 * map_.HeightMetres(), map_.HeightMetres())};
      PointerDownMetres(a);
      PointerDragMetres(b);
      PointerUpMetres(b);
    }
    tool_ = tool;
  } else if (kind == "waypoint") {
    if (Status s = AddWaypoint(point(0)); !s) return s;
  } else if (kind == "footstep-label") {
    // relabels the body path: one label on a seeded one of its first steps, then Finish
    if (Status s = BeginLabelling(); !s) return Error{"footstep-label: " + s.error().message};
    const size_t skip = seed % std::min<size_t>(3, labeling_->Steps().size());
    for (size_t k = 0; k < skip; ++k) labeling_->Skip();
    Status s = LabelCell(labeling_->Current().nominal);
    if (s) s = FinishLabelling();
    CancelLabelling();
    tool_ = tool;
    if (!s) return s;
  } else {
    return Error{"no terrain edit \"" + kind + "\" (brush, primitive, waypoint, footstep-label)"};
  }
  if (next_id_ == ids) return Error{kind + ": the edit changed nothing here"};
  return Status::Ok();
}

}  // namespace apprentice::tasks::terrain
