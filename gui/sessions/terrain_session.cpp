// The terrain session (docs/workbench-terrain.md).
//
// One undo history over the whole document: height edits live in tasks::terrain::TerrainHistory
// (region snapshots; a drag's dabs are one stroke), demonstration edits as before/after copies
// (they are small); the session's own stack says which of the two each step was, so Ctrl+Z walks
// back through both in the order they were made.
//
// Nothing expensive runs per dab: the features (TerrainModel::Build, ~20 ms on 256²) are built
// only when learning or a crossing needs them, once per map version.

#include "gui/sessions/terrain_session.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <utility>

#include "gui/task_registry.h"
#include "gui/platform/keys.h"
#include "tasks/terrain/features.h"
#include "tasks/terrain/presets.h"

namespace apprentice::gui {

namespace tr = tasks::terrain;
namespace ln = learners;
using engine::PackRgba;
using engine::Vec2;

namespace {

struct ToolInfo {
  TerrainTool tool;
  const char* name;
  int key;
};
constexpr ToolInfo kTools[] = {
    {TerrainTool::kRaise, "raise", 'R'},  {TerrainTool::kLower, "lower", 'E'},  {TerrainTool::kFlatten, "flatten", 'F'},
    {TerrainTool::kSmooth, "smooth", 'M'}, {TerrainTool::kNoise, "noise", 'O'}, {TerrainTool::kStep, "step", 'T'},
    {TerrainTool::kStairs, "stairs", 'Y'}, {TerrainTool::kRamp, "ramp", 'U'},   {TerrainTool::kRocks, "rocks", 'B'},
    {TerrainTool::kGap, "gap", 'G'},       {TerrainTool::kPath, "path", 'P'},   {TerrainTool::kLabel, "label", 'J'},
    {TerrainTool::kCross, "cross", 'X'},
};

std::string Fixed(double v, int digits = 2) {
  if (std::abs(v) < 0.5 * std::pow(10.0, -digits)) v = 0.0;  // no "-0.00"
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  std::string tail = s.substr(s.size() - suffix.size());
  std::transform(tail.begin(), tail.end(), tail.begin(), [](unsigned char c) { return std::tolower(c); });
  return tail == suffix;
}

// A circle as a closed polyline in cell units (the brush preview)
engine::Polyline Circle(Vec2 c, float r, uint32_t color, float width) {
  engine::Polyline p;
  p.color = color;
  p.width = width;
  p.closed = true;
  for (int k = 0; k < 48; ++k) {
    const double a = 2 * std::numbers::pi * k / 48;
    p.points.push_back({c.x + r * static_cast<float>(std::cos(a)), c.y + r * static_cast<float>(std::sin(a))});
  }
  return p;
}

// The variant behind each learner of the catalog
tr::HalVariant VariantOf(const std::string& id) {
  if (id == "hal-footsteps") return tr::HalVariant::kFootstepsOnly;
  if (id == "hal-body") return tr::HalVariant::kBodyOnly;
  return tr::HalVariant::kHierarchical;
}

// What the run keeps alive: the model its problem points into.
struct RunData {
  std::shared_ptr<const tr::TerrainModel> model;
};

// HalLearner, publishing its best weights after every iteration into the session's LearnedBox
// (the run's snapshot is gone once the Learn tab's run is reset; the box is not).
class PublishingLearner final : public ln::Learner {
 public:
  PublishingLearner(std::unique_ptr<tr::HalLearner> inner, std::string id, std::string terrain,
                    std::shared_ptr<LearnedBox> box)
      : inner_(std::move(inner)), id_(std::move(id)), terrain_(std::move(terrain)), box_(std::move(box)) {}
  std::string Name() const override { return id_; }
  Result<std::shared_ptr<const ln::IterationRecord>> Step(std::stop_token stop) override {
    auto r = inner_->Step(stop);
    if (r) box_->Set({id_, inner_->BestWeights(), static_cast<int>(inner_->History().size()), terrain_});
    return r;
  }
  bool Done() const override { return inner_->Done(); }
  const std::vector<std::shared_ptr<const ln::IterationRecord>>& History() const override { return inner_->History(); }
  ln::LearnedResult Learned() const override { return inner_->Learned(); }

 private:
  std::unique_ptr<tr::HalLearner> inner_;
  std::string id_, terrain_;
  std::shared_ptr<LearnedBox> box_;
};

}  // namespace

const char* TerrainToolName(TerrainTool t) {
  for (const ToolInfo& i : kTools)
    if (i.tool == t) return i.name;
  return "?";
}

std::optional<TerrainTool> ParseTerrainTool(const std::string& name) {
  for (const ToolInfo& i : kTools)
    if (name == i.name) return i.tool;
  return std::nullopt;
}

bool IsBrush(TerrainTool t) { return t <= TerrainTool::kNoise; }
bool IsPrimitive(TerrainTool t) { return t >= TerrainTool::kStep && t <= TerrainTool::kGap; }

TerrainSession::TerrainSession() {
  if (Status s = OpenPreset("training"); !s) {
    ResetDocument(tr::HeightMap::Flat(256, 256, 0.02), "");
    map_.name = "flat";
    Say(s.error().message, true);
  }
}

// ---- document ----

std::vector<TaskPreset> TerrainSession::Presets() const {
  std::vector<TaskPreset> out;
  for (const std::string& name : tr::PresetNames()) out.push_back({name, name});
  return out;
}

void TerrainSession::ResetDocument(tr::HeightMap map, std::string path) {
  map_ = std::move(map);
  path_ = std::move(path);
  demo_ = {};
  demo_.terrain = map_.name;
  demo_.search_radius = q_.search_radius;
  demo_path_.clear();
  terrain_history_ = {};
  undo_.clear();
  redo_.clear();
  saved_terrain_ = saved_demo_ = 0;
  labeling_.reset();
  replay_ = -1;
  stroking_ = false;
  rect_a_.reset(), rect_b_.reset(), last_dab_.reset();
  cross_start_.reset(), cross_goal_.reset();
  comparison_.clear();
  ++version_;
  MapChanged();
}

Status TerrainSession::OpenPreset(const std::string& id) {
  const auto& names = tr::PresetNames();
  if (std::find(names.begin(), names.end(), id) == names.end()) {
    std::string all;
    for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
    return Error{"unknown terrain preset \"" + id + "\" (" + all + ")"};
  }
  Result<tr::HeightMap> map = tr::LoadTerrain(AssetPath("terrain/" + id + ".json"));
  if (!map) return map.error();
  // the training board comes with the shipped demonstration (the hidden teacher's path and labels)
  std::optional<tr::Demonstration> demo;
  if (id == "training") {
    const std::string demo_file = AssetPath("terrain/training-demo.json");
    Result<tr::Demonstration> d = tr::LoadDemonstration(demo_file, *map);
    if (!d) return d.error();
    demo = std::move(*d);
  }
  ResetDocument(std::move(*map), "");
  if (demo) demo_ = std::move(*demo);
  Say("opened preset " + id + (demo ? " with its demonstration (" + std::to_string(demo_.labels.size()) + " labels)" : ""));
  return Status::Ok();
}

Status TerrainSession::Open(const std::string& path) {
  Result<tr::HeightMap> map = EndsWith(path, ".png") ? tr::ImportPng(path) : tr::LoadTerrain(path);
  if (!map) return map.error();
  if (map->name.empty()) map->name = std::filesystem::path(path).stem().string();
  const bool png = EndsWith(path, ".png");
  ResetDocument(std::move(*map), png ? "" : path);
  if (png) saved_terrain_ = ~0ull;  // an import is unsaved until saved as JSON
  Say((png ? "imported " : "opened ") + path);
  return Status::Ok();
}

Status TerrainSession::Save(const std::string& path) {
  if (EndsWith(path, ".png")) {
    if (Status s = tr::ExportPng(path, map_); !s) return s;
    Say("exported " + path + " (16-bit PNG)");
    return Status::Ok();
  }
  if (Status s = tr::SaveTerrain(path, map_); !s) return s;
  path_ = path;
  saved_terrain_ = LastId(EntryKind::kTerrain);
  Say("saved " + path);
  return Status::Ok();
}

Status TerrainSession::OpenDemonstrations(const std::string& path) {
  Result<tr::Demonstration> d = tr::LoadDemonstration(path, map_);
  if (!d) return d.error();
  CancelLabelling();
  EditDemo("open demonstration", *d);
  demo_path_ = path;
  saved_demo_ = LastId(EntryKind::kDemo);
  Say("opened " + path + ": " + std::to_string(demo_.body_path.size()) + " waypoints, " +
      std::to_string(demo_.labels.size()) + " labels");
  return Status::Ok();
}

Status TerrainSession::SaveDemonstrations(const std::string& path) {
  tr::Demonstration d = demo_;
  d.terrain = map_.name;
  if (Status s = tr::SaveDemonstration(path, d, map_); !s) return s;
  demo_path_ = path;
  saved_demo_ = LastId(EntryKind::kDemo);
  Say("saved " + path);
  return Status::Ok();
}

bool TerrainSession::Dirty() const {
  return LastId(EntryKind::kTerrain) != saved_terrain_ || LastId(EntryKind::kDemo) != saved_demo_;
}

uint64_t TerrainSession::LastId(EntryKind kind) const {
  for (auto it = undo_.rbegin(); it != undo_.rend(); ++it)
    if (it->kind == kind) return it->id;
  return 0;
}

void TerrainSession::Push(Entry e) {
  e.id = next_id_++;
  undo_.push_back(std::move(e));
  if (undo_.size() > tr::TerrainHistory::kMaxUndo) undo_.erase(undo_.begin());
  redo_.clear();
  ++version_;
}

void TerrainSession::EditDemo(const std::string& label, const tr::Demonstration& after) {
  Entry e{EntryKind::kDemo, label, demo_, after};
  demo_ = after;
  replay_ = -1;
  Push(std::move(e));
}

void TerrainSession::MapChanged() {
  ++map_version_;
  ++version_;
}

bool TerrainSession::Undo() {
  if (undo_.empty()) return false;
  CancelLabelling();
  Entry e = std::move(undo_.back());
  undo_.pop_back();
  if (e.kind == EntryKind::kTerrain) {
    if (!terrain_history_.Undo(&map_)) return false;
    MapChanged();
  } else {
    demo_ = e.before;
    replay_ = -1;
    ++version_;
  }
  Say("undid " + e.label);
  redo_.push_back(std::move(e));
  return true;
}

bool TerrainSession::Redo() {
  if (redo_.empty()) return false;
  CancelLabelling();
  Entry e = std::move(redo_.back());
  redo_.pop_back();
  if (e.kind == EntryKind::kTerrain) {
    if (!terrain_history_.Redo(&map_)) return false;
    MapChanged();
  } else {
    demo_ = e.after;
    replay_ = -1;
    ++version_;
  }
  Say("redid " + e.label);
  undo_.push_back(std::move(e));
  return true;
}

void TerrainSession::Say(std::string text, bool error) {
  last_message_ = {text, error};
  messages_.push_back({std::move(text), error});
  if (messages_.size() > 20) messages_.erase(messages_.begin());
}

// ---- coordinates ----

Vec2 TerrainSession::ToWorld(tr::Point p) const {
  return {static_cast<float>(p.x / map_.cell_size), static_cast<float>(p.y / map_.cell_size)};
}
tr::Point TerrainSession::ToMetres(Vec2 w) const { return {w.x * map_.cell_size, w.y * map_.cell_size}; }

std::array<Vec2, 2> TerrainSession::Bounds() const {
  return {Vec2{0, 0}, Vec2{static_cast<float>(map_.width), static_cast<float>(map_.height)}};
}

// ---- tools and pointer ----

void TerrainSession::SetTool(TerrainTool t) {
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

tr::Brush TerrainSession::MakeBrush(tr::Point c) {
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

void TerrainSession::Dab(tr::Point c) {
  if (terrain_history_.Brush(&map_, MakeBrush(c), TerrainToolName(tool_))) MapChanged();
  last_dab_ = c;
}

tr::Primitive TerrainSession::MakePrimitive(tr::Point a, tr::Point b) const {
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

void TerrainSession::PointerDown(Vec2 w, const KeyInput&) {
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

void TerrainSession::PointerDrag(Vec2 w, const KeyInput&) {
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

void TerrainSession::PointerUp(Vec2 w, const KeyInput& keys) {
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

Status TerrainSession::AddWaypoint(tr::Point p) {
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

bool TerrainSession::RemoveLastWaypoint() {
  if (demo_.body_path.empty()) return false;
  if (!demo_.labels.empty()) {
    Say("this path has " + std::to_string(demo_.labels.size()) + " footstep labels: Clear path to draw a new one", true);
    return true;  // handled (refused with a message)
  }
  tr::Demonstration d = demo_;
  d.body_path.pop_back();
  d.labels.clear();
  EditDemo("remove waypoint", d);
  return true;
}

void TerrainSession::ClearPath() {
  if (demo_.body_path.empty() && demo_.labels.empty()) return;
  CancelLabelling();
  tr::Demonstration d = demo_;
  d.body_path.clear();
  d.labels.clear();
  EditDemo("clear body path", d);
}

// ---- labelling ----

Status TerrainSession::BeginLabelling() {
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

Status TerrainSession::LabelAt(tr::Point p) {
  if (!map_.Contains(p)) return Error{"that point is off the map: no label"};
  return LabelCell(map_.CellOf(p));
}

Status TerrainSession::LabelCell(tr::CellIndex c) {
  if (!labeling_) return Error{"not labelling (Demonstrate tab ▸ Label footsteps)"};
  if (labeling_->Finished()) return Error{"every step is done: press Finish to keep the labels"};
  const tr::NominalStep step = labeling_->Current();
  const int r = q_.search_radius;
  if (std::abs(c.i - step.nominal.i) > r || std::abs(c.j - step.nominal.j) > r)
    return Error{"cell (" + std::to_string(c.i) + ", " + std::to_string(c.j) + ") is outside the search area (± " +
                 std::to_string(r) + " cells around (" + std::to_string(step.nominal.i) + ", " +
                 std::to_string(step.nominal.j) + ")): no label"};
  return labeling_->Label(c);
}

bool TerrainSession::SkipStep() { return labeling_ && labeling_->Skip(); }
bool TerrainSession::UnlabelStep() { return labeling_ && labeling_->Undo(); }

Status TerrainSession::FinishLabelling() {
  if (!labeling_) return Error{"not labelling"};
  tr::Demonstration d = labeling_->ToDemonstration(map_.name);
  d.search_radius = q_.search_radius;
  labeling_.reset();
  tool_ = TerrainTool::kPath;
  EditDemo("label footsteps", d);
  Say("stored " + std::to_string(d.labels.size()) + " footstep labels");
  return Status::Ok();
}

void TerrainSession::CancelLabelling() {
  if (!labeling_) return;
  labeling_.reset();
  if (tool_ == TerrainTool::kLabel) tool_ = TerrainTool::kPath;
}

std::string TerrainSession::LabelCounter() const {
  if (!labeling_) return "";
  const size_t steps = labeling_->Steps().size();
  const size_t at = std::min(labeling_->Index() + 1, steps);
  return "label " + std::to_string(labeling_->NumLabels() + (labeling_->Finished() ? 0 : 1)) + " of ~20 · step " +
         std::to_string(at) + " of " + std::to_string(steps) + (labeling_->Finished() ? " · done: press Finish" : "");
}

void TerrainSession::SetReplay(int k) {
  replay_ = demo_.labels.empty() ? -1 : std::clamp(k, -1, static_cast<int>(demo_.labels.size()) - 1);
}

const std::vector<tr::NominalStep>& TerrainSession::DemoSteps() {
  if (demo_steps_version_ != version_) {
    demo_steps_version_ = version_;
    demo_steps_.clear();
    if (demo_.body_path.size() >= 2) demo_steps_ = tr::SteppingSequence(q_, map_, tr::BodyPath(demo_.body_path));
  }
  return demo_steps_;
}

const std::vector<tr::ProfileSample>& TerrainSession::Profile() {
  if (profile_version_ != version_) {
    profile_version_ = version_;
    profile_.clear();
    if (demo_.body_path.size() >= 2) profile_ = tr::ElevationProfile(map_, demo_.body_path, map_.cell_size);
  }
  return profile_;
}

// ---- drawing ----

void TerrainSession::Draw(engine::DrawList* out) {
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
    tr::DrawBodyPath(map_, demo_.body_path, PackRgba(255, 60, 200), out);
    for (const tr::Point& p : demo_.body_path) out->discs.push_back({ToWorld(p), 2.2f, PackRgba(255, 60, 200), PackRgba(0, 0, 0), 1.0f});
    for (const tr::FootstepLabel& l : demo_.labels) {
      const Vec2 n{l.nominal.i + 0.5f, l.nominal.j + 0.5f}, c{l.chosen.i + 0.5f, l.chosen.j + 0.5f};
      out->segments.push_back({n, c, PackRgba(0, 0, 0), 2.0f});
      out->discs.push_back({n, r_foot * 0.7f, PackRgba(255, 255, 255), PackRgba(0, 0, 0), 1.0f});
      out->discs.push_back({c, r_foot, PackRgba(255, 140, 0), PackRgba(0, 0, 0), 1.5f});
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
    tr::DrawBodyPath(map_, demo_.body_path, PackRgba(255, 60, 200), out);
    const tr::Demonstration so_far = labeling_->ToDemonstration(map_.name);
    for (const tr::FootstepLabel& l : so_far.labels)
      out->discs.push_back({{l.chosen.i + 0.5f, l.chosen.j + 0.5f}, r_foot, PackRgba(255, 140, 0), PackRgba(0, 0, 0), 1.5f});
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
                            ex.verdict.bad ? PackRgba(230, 30, 30) : PackRgba(255, 150, 30), PackRgba(0, 0, 0),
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
                              ex.verdict.bad ? PackRgba(230, 30, 30) : PackRgba(60, 140, 255), PackRgba(0, 0, 0), 1.0f});
      }
      tr::DrawExecution(*model_, q_, c.execution, k, out);
    }
  }
  if (tool_ == TerrainTool::kCross || CrossingCurrent()) {
    std::optional<tr::Point> s = cross_start_, g = cross_goal_;
    if (CrossingCurrent()) s = crossing_->start, g = crossing_->goal;
    if (s) out->discs.push_back({ToWorld(*s), 3.0f, PackRgba(40, 200, 60), PackRgba(0, 0, 0), 2.0f});
    if (g) out->discs.push_back({ToWorld(*g), 3.0f, PackRgba(230, 40, 40), PackRgba(0, 0, 0), 2.0f});
  }
  // tool previews
  if (hover_ && IsBrush(tool_))
    out->polylines.push_back(Circle(*hover_, static_cast<float>(brush_.radius / map_.cell_size), PackRgba(255, 255, 255), 2.0f));
  if (rect_a_ && rect_b_) {
    const Vec2 a = ToWorld(*rect_a_), b = ToWorld(*rect_b_);
    out->polylines.push_back({{a, {b.x, a.y}, b, {a.x, b.y}}, PackRgba(255, 255, 255), 2.0f, true});
  }
}

std::vector<LegendEntry> TerrainSession::Legend(bool learned) const {
  std::vector<LegendEntry> out;
  if ((show_demo_ || labeling_) && !demo_.body_path.empty()) out.push_back({PackRgba(255, 60, 200), "body path"});
  if (show_demo_ && !labeling_ && !demo_.labels.empty()) {
    out.push_back({PackRgba(255, 255, 255), "nominal foot", true});
    out.push_back({PackRgba(255, 140, 0), "labelled foothold", true});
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
    out.push_back({PackRgba(60, 140, 255), "foothold", true});
    out.push_back({PackRgba(230, 30, 30), "bad foothold", true});
  }
  if (previous_ && previous_->map_version == map_version_) out.push_back({PackRgba(255, 150, 30), name(*previous_)});
  if (crossing || tool_ == TerrainTool::kCross) {
    out.push_back({PackRgba(40, 200, 60), "start", true});
    out.push_back({PackRgba(230, 40, 40), "goal", true});
  }
  return out;
}

void TerrainSession::DrawLearned(const LearnerRun& run, const RecordPtr& record, engine::DrawList* out) {
  if (!record || record->weights.size() != tr::kNumWeights) return;
  auto data = std::static_pointer_cast<const RunData>(run.task_data);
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

std::string TerrainSession::Caption() const {
  const auto [lo, hi] = map_.Range();
  std::string s = map_.name + " · " + Fixed(map_.WidthMetres()) + " × " + Fixed(map_.HeightMetres()) + " m · " +
                  std::to_string(map_.width) + " × " + std::to_string(map_.height) + " cells";
  if (labeling_) return s + " · " + LabelCounter();
  s += " · heights " + Fixed(lo) + " to " + Fixed(hi) + " m";
  if (!demo_.body_path.empty())
    s += " · " + std::to_string(demo_.labels.size()) + (demo_.labels.size() == 1 ? " label" : " labels");
  return s;
}

std::string TerrainSession::StatusText() const {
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

void TerrainSession::Keys(const KeyInput& input, double) {
  for (int key : input.pressed) {
    if (labeling_) {
      if (key == 'N') {
        if (!SkipStep()) Say("every step is done: press Finish (Enter)");
        continue;
      }
      if (key == keys::kBackspace) {
        if (!UnlabelStep()) Say("at the first step: nothing to undo");
        continue;
      }
      if (key == keys::kEnter || key == keys::kKeypadEnter) {
        (void)FinishLabelling();
        continue;
      }
      if (key == keys::kEscape) {
        CancelLabelling();
        Say("labelling cancelled: the document's labels are unchanged");
        continue;
      }
    }
    if (key == keys::kBackspace && tool_ == TerrainTool::kPath) {
      if (!RemoveLastWaypoint()) Say("the body path is empty");
      continue;
    }
    if (key == keys::kSpace && crossing_) {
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

void TerrainSession::Tick(double dt) {
  if (!crossing_ || !crossing_->playing) return;
  // the robot walks about eight footsteps a second
  const double n = static_cast<double>(crossing_->execution.steps.size());
  crossing_->position = std::min(n, crossing_->position + 8.0 * std::clamp(dt, 0.0, 0.1));
  if (crossing_->position >= n) crossing_->playing = false;
}

std::vector<std::pair<std::string, std::string>> TerrainSession::KeyHelp() const {
  return {{"R E F M O", "brushes: raise, lower, flatten, smooth, noise"},
          {"T Y U B G", "primitives: step, stairs, ramp, rocks, gap (drag a rectangle)"},
          {"P", "body path: click waypoints; Backspace removes the last"},
          {"J", "label footsteps: click in the yellow square"},
          {"N / Backspace / Enter", "labelling: skip / undo / finish"},
          {"X", "cross: click start and goal, X crosses"},
          {"Space", "play / pause the crossing"},
          {"C", "contour lines on / off"}};
}

// ---- learning ----

std::vector<ln::LearnerInfo> TerrainSession::Learners() const {
  auto params = [](int iterations) {
    std::vector<ln::ParamSpec> p;
    p.push_back({"iterations", "iterations", ln::ParamKind::kInt, static_cast<double>(iterations), 1, 2000, true, {},
                 "Projected-subgradient steps; the best w (lowest objective) is kept."});
    p.push_back({"rate", "step size α", ln::ParamKind::kDouble, 2.0, 0.01, 50, true, {},
                 "α_t = rate / √t: larger moves the weights faster and less steadily."});
    p.push_back({"regularization", "regularization λ", ln::ParamKind::kDouble, 0.01, 0.0, 1.0, false, {},
                 "(λ/2)‖w‖²: larger keeps the weights small (and the costs closer to flat)."});
    p.push_back({"path_loss", "path loss", ln::ParamKind::kDouble, 0.5, 0.0, 5.0, false, {},
                 "Loss per metre off the demonstrated body path (Maximum Margin Planning's loss augmentation)."});
    return p;
  };
  return {
      {"hal", "HAL: body path + footsteps",
       "Kolter, Abbeel & Ng 2007: one weight vector under both the body-path and the footstep max-margin constraints.", params(150), false},
      {"hal-footsteps", "HAL: footstep labels only", "The footstep constraints alone (C_b = 0).", params(150), false},
      {"hal-body", "HAL: body path only", "The body-path constraints alone (C_f = 0), as Maximum Margin Planning.",
       params(150), false},
  };
}

std::shared_ptr<const tr::TerrainModel> TerrainSession::Model() {
  if (!model_ || model_version_ != map_version_) {
    model_ = std::make_shared<const tr::TerrainModel>(tr::TerrainModel::Build(map_));
    model_version_ = map_version_;
  }
  return model_;
}

Result<BuiltRun> TerrainSession::BuildRun(const ln::LearnerInfo& info, const ln::ParamValues& params) {
  if (Status s = ln::CheckParams(info, params); !s) return s.error();
  const tr::HalVariant variant = VariantOf(info.id);
  if (demo_.body_path.size() < 2)
    return Error{"no body path to learn from: draw one (Demonstrate tab, Path tool P), or open the training preset"};
  if (variant != tr::HalVariant::kBodyOnly && demo_.labels.empty())
    return Error{"no footstep labels to learn from: label some (Demonstrate tab ▸ Label footsteps), or choose hal-body"};
  auto param = [&](const char* name) {
    auto it = params.find(name);
    return it != params.end() ? it->second : info.Param(name)->default_value;
  };
  tr::HalOptions options = tr::HalOptions::For(variant);
  options.iterations = static_cast<int>(param("iterations"));
  options.rate = param("rate");
  options.regularization = param("regularization");
  options.path_loss = param("path_loss");
  auto data = std::make_shared<RunData>();
  data->model = Model();
  Result<tr::HalProblem> problem = tr::BuildProblem(*data->model, demo_, options.path_loss);
  if (!problem) return problem.error();
  const Eigen::VectorXd phi = problem->demo_phi;
  Result<std::unique_ptr<tr::HalLearner>> hal = tr::HalLearner::Create(std::move(*problem), options);
  if (!hal) return hal.error();
  BuiltRun built;
  built.run = std::make_unique<LearnerRun>();
  LearnerRun& run = *built.run;
  run.learner_id = info.id;
  run.params = params;
  run.feature_names = tr::FeatureNames();
  // the records' μ is Φ(P*) / length (features per metre of the planned path): μ_E likewise
  run.mu_expert = phi / std::max(1e-12, phi[tr::kBias]);
  run.scaled = true;
  run.budget = options.iterations;
  run.document_version = version_;
  run.task_data = data;
  built.learner = std::make_unique<PublishingLearner>(std::move(*hal), info.id, map_.name, learned_);
  learned_cache_.record = nullptr;
  return built;
}

// ---- crossing ----

Eigen::VectorXd TerrainSession::LearnedWeights(std::string* name) const {
  const LearnedBox::Value v = learned_->Get();
  if (name)
    *name = "learned (" + v.learner + ", " + std::to_string(v.iterations) + " iterations on " + v.terrain + ")";
  return v.weights;
}

Status TerrainSession::Cross(bool learned, int pair) {
  std::string name = "flat";
  Eigen::VectorXd w = tr::FlatWeights();
  if (learned) {
    w = LearnedWeights(&name);
    if (w.size() != tr::kNumWeights) return Error{"nothing learned yet: learn on the training board first (Learn tab)"};
  }
  tr::Point start, goal;
  if (cross_start_ && cross_goal_) {
    start = *cross_start_, goal = *cross_goal_;
  } else {
    const auto pairs = tr::EvaluationPairs(map_);
    if (pair < 0 || pair >= static_cast<int>(pairs.size()))
      return Error{"start/goal pair " + std::to_string(pair) + " does not exist (0.." + std::to_string(pairs.size() - 1) + ")"};
    start = pairs[static_cast<size_t>(pair)].first, goal = pairs[static_cast<size_t>(pair)].second;
  }
  TerrainCrossing c;
  c.weights_name = name;
  c.weights = w;
  c.start = start, c.goal = goal;
  c.execution = tr::Execute(*Model(), q_, w, start, goal);
  c.map_version = map_version_;
  c.playing = !c.execution.steps.empty();
  if (CrossingCurrent() && crossing_->weights_name != c.weights_name) previous_ = std::move(crossing_);
  else if (!(previous_ && previous_->map_version == map_version_ && previous_->weights_name != c.weights_name)) previous_.reset();
  crossing_ = std::move(c);
  Say(std::string("crossing with the ") + name + " weights: " + CrossingResult(), !crossing_->execution.success);
  return Status::Ok();
}

Status TerrainSession::CompareCrossings() {
  std::string name;
  const Eigen::VectorXd learned = LearnedWeights(&name);
  std::vector<std::pair<std::string, Eigen::VectorXd>> sets;
  const LearnedBox::Value v = learned_->Get();
  if (learned.size() == tr::kNumWeights) sets.push_back({"learned (" + v.learner + ")", learned});
  sets.push_back({"flat", tr::FlatWeights()});
  auto model = Model();
  comparison_.clear();
  for (const auto& [n, w] : sets) {
    CrossingSummary row{n};
    for (const auto& [s, g] : tr::EvaluationPairs(map_)) {
      const tr::Execution e = tr::Execute(*model, q_, w, s, g);
      ++row.crossings;
      row.successes += e.success;
      row.bad_footholds += e.bad_footholds;
      row.falls += e.fell;
    }
    comparison_.push_back(row);
  }
  comparison_version_ = map_version_;
  return Status::Ok();
}

void TerrainSession::SetCrossingPosition(double k) {
  if (!crossing_) return;
  crossing_->position = std::clamp(k, 0.0, static_cast<double>(crossing_->execution.steps.size()));
  crossing_->playing = false;
}

void TerrainSession::SetCrossingPlaying(bool on) {
  if (!crossing_) return;
  if (on && crossing_->position >= static_cast<double>(crossing_->execution.steps.size())) crossing_->position = 0;
  crossing_->playing = on;
}

void TerrainSession::FinishCrossingAnimation() {
  if (!crossing_) return;
  crossing_->position = static_cast<double>(crossing_->execution.steps.size());
  crossing_->playing = false;
}

void TerrainSession::ClearCrossEnds() { cross_start_.reset(), cross_goal_.reset(); }

std::string TerrainSession::PreviousResult() const {
  if (!previous_ || previous_->map_version != map_version_) return "";
  const tr::Execution& e = previous_->execution;
  if (!e.planned) return previous_->weights_name + ": no body path found";
  return previous_->weights_name + ": " + (e.success ? "crossed" : "failed") + ", " + (e.fell ? "fell, " : "") +
         std::to_string(e.bad_footholds) + " bad foothold" + (e.bad_footholds == 1 ? "" : "s");
}

std::string TerrainSession::CrossingResult() const {
  if (!crossing_) return "no crossing yet";
  const tr::Execution& e = crossing_->execution;
  std::string s;
  if (!e.planned) return "no body path found" + (e.failure.empty() ? "" : ": " + e.failure);
  s = e.success ? "crossed" : "failed";
  s += ": " + std::string(e.fell ? "fell" : "no fall") + ", " + std::to_string(e.bad_footholds) + " bad foothold" +
       (e.bad_footholds == 1 ? "" : "s") + " (2 allowed), " + std::to_string(e.steps.size()) + " steps";
  if (e.fell && !e.failure.empty()) s += " — " + e.failure;  // where it fell
  return s;
}

// ---- scripts and report ----

std::optional<Status> TerrainSession::Command(const std::vector<std::string>& w, const CommandPaths& paths) {
  if (w.empty() || w[0] != "terrain") return std::nullopt;
  return CommandImpl(w, paths);
}

Status TerrainSession::CommandImpl(const std::vector<std::string>& w, const CommandPaths& paths) {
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
    return c == "label" ? LabelAt({x, y}) : LabelCell({static_cast<int>(x), static_cast<int>(y)});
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
    return Cross(w[2] == "learned", static_cast<int>(pair));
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
  if (c == "compare") return CompareCrossings();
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

engine::Json TerrainSession::Report() const {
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

std::unique_ptr<TaskSession> MakeTerrainSession() { return std::make_unique<TerrainSession>(); }

}  // namespace apprentice::gui
