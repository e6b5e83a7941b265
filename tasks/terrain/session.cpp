// The terrain session (docs/workbench-terrain.md).
//
// One undo history over the whole document: height edits live in tasks::terrain::TerrainHistory
// (region snapshots; a drag's dabs are one stroke), demonstration edits as before/after copies
// (they are small); the session's own stack says which of the two each step was, so Ctrl+Z walks
// back through both in the order they were made.
//
// Nothing expensive runs per dab: the features (TerrainModel::Build, ~20 ms on 256²) are built
// only when learning or a crossing needs them, once per map version.

#include "tasks/terrain/session.h"

#include "tasks/terrain/session_internal.h"

namespace apprentice::tasks::terrain {

namespace tr = tasks::terrain;
namespace ln = learners;
using engine::PackRgba;
using engine::Vec2;

using namespace detail;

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

TerrainTask::TerrainTask() {
  if (Status s = OpenPreset("training"); !s) {
    ResetDocument(tr::HeightMap::Flat(256, 256, 0.02), "");
    map_.name = "flat";
    Say(s.error().message, true);
  }
}

// ---- document ----

std::vector<TaskPreset> TerrainTask::Presets() const {
  std::vector<TaskPreset> out;
  for (const std::string& name : tr::PresetNames()) out.push_back({name, name});
  return out;
}

void TerrainTask::ResetDocument(tr::HeightMap map, std::string path) {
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

Status TerrainTask::OpenPreset(const std::string& id) {
  const auto& names = tr::PresetNames();
  if (std::find(names.begin(), names.end(), id) == names.end()) {
    std::string all;
    for (const std::string& n : names) all += (all.empty() ? "" : ", ") + n;
    return Error{"unknown terrain preset \"" + id + "\" (" + all + ")"};
  }
  Result<tr::HeightMap> map = tr::LoadTerrain(AssetPath("terrain/" + id + ".json"));
  if (!map) return map.error();
  // a training board comes with its shipped demonstration (the hidden teacher's path and labels)
  std::optional<tr::Demonstration> demo;
  if (const auto boards = tr::TrainingPresetNames(); std::find(boards.begin(), boards.end(), id) != boards.end()) {
    const std::string demo_file = AssetPath("terrain/" + tr::DemonstrationFileOf(id));
    Result<tr::Demonstration> d = tr::LoadDemonstration(demo_file, *map);
    if (!d) return d.error();
    demo = std::move(*d);
  }
  ResetDocument(std::move(*map), "");
  if (demo) demo_ = std::move(*demo);
  Say("opened preset " + id + (demo ? " with its demonstration (" + std::to_string(demo_.labels.size()) + " labels)" : ""));
  return Status::Ok();
}

Status TerrainTask::Open(const std::string& path) {
  Result<tr::HeightMap> map = EndsWith(path, ".png") ? tr::ImportPng(path) : tr::LoadTerrain(path);
  if (!map) return map.error();
  if (map->name.empty()) map->name = std::filesystem::path(path).stem().string();
  const bool png = EndsWith(path, ".png");
  ResetDocument(std::move(*map), png ? "" : path);
  if (png) saved_terrain_ = ~0ull;  // an import is unsaved until saved as JSON
  Say((png ? "imported " : "opened ") + path);
  return Status::Ok();
}

Status TerrainTask::Save(const std::string& path) {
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

Status TerrainTask::OpenDemonstrations(const std::string& path) {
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

Status TerrainTask::SaveDemonstrations(const std::string& path) {
  tr::Demonstration d = demo_;
  d.terrain = map_.name;
  if (Status s = tr::SaveDemonstration(path, d, map_); !s) return s;
  demo_path_ = path;
  saved_demo_ = LastId(EntryKind::kDemo);
  Say("saved " + path);
  return Status::Ok();
}

bool TerrainTask::Dirty() const {
  return LastId(EntryKind::kTerrain) != saved_terrain_ || LastId(EntryKind::kDemo) != saved_demo_;
}

uint64_t TerrainTask::LastId(EntryKind kind) const {
  for (auto it = undo_.rbegin(); it != undo_.rend(); ++it)
    if (it->kind == kind) return it->id;
  return 0;
}

void TerrainTask::Push(Entry e) {
  e.id = next_id_++;
  undo_.push_back(std::move(e));
  if (undo_.size() > tr::TerrainHistory::kMaxUndo) undo_.erase(undo_.begin());
  redo_.clear();
  ++version_;
}

void TerrainTask::EditDemo(const std::string& label, const tr::Demonstration& after) {
  Entry e{EntryKind::kDemo, label, demo_, after};
  demo_ = after;
  replay_ = -1;
  Push(std::move(e));
}

void TerrainTask::MapChanged() {
  ++map_version_;
  ++version_;
}

bool TerrainTask::Undo() {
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

bool TerrainTask::Redo() {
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

void TerrainTask::Say(std::string text, bool error) {
  last_message_ = {text, error};
  messages_.push_back({std::move(text), error});
  if (messages_.size() > 20) messages_.erase(messages_.begin());
}

// ---- coordinates ----

Vec2 TerrainTask::ToWorld(tr::Point p) const {
  return {static_cast<float>(p.x / map_.cell_size), static_cast<float>(p.y / map_.cell_size)};
}
tr::Point TerrainTask::ToMetres(Vec2 w) const { return {w.x * map_.cell_size, w.y * map_.cell_size}; }

std::array<Vec2, 2> TerrainTask::Bounds() const {
  return {Vec2{0, 0}, Vec2{static_cast<float>(map_.width), static_cast<float>(map_.height)}};
}

}  // namespace apprentice::tasks::terrain
