// The terrain task's autosave (tasks/task.h "autosave", gui/autosave.h): the height map and the
// demonstration; while labelling, the labels placed so far stand in for the document's (what
// Finish would store), so a crash half-way through labelling keeps them up to the last autosave.

#include "tasks/terrain/session.h"

#include "engine/hash.h"
#include "engine/json_io.h"
#include "tasks/terrain/session_internal.h"

namespace apprentice::tasks::terrain {

namespace {
bool Placing(const std::optional<tr::LabelSession>& labeling) { return labeling && labeling->NumLabels() > 0; }
}  // namespace

bool TerrainTask::HasUnsavedWork() const { return Dirty() || Placing(labeling_); }

uint64_t TerrainTask::RecoveryVersion() const { return version_ + (label_serial_ << 32); }

Status TerrainTask::WriteRecoveryCopy(const std::string& world_path, const std::string& demos_path) const {
  if (Status s = tr::SaveTerrain(world_path, map_); !s) return s;
  tr::Demonstration d = demo_;
  if (Placing(labeling_)) {
    d = labeling_->ToDemonstration(map_.name);
    d.search_radius = q_.search_radius;
  }
  d.terrain = map_.name;
  if (d.body_path.size() < 2) {  // no demonstration yet (a file needs a body path of two waypoints)
    std::error_code ec;
    std::filesystem::remove(demos_path, ec);
    return Status::Ok();
  }
  // unvalidated: a demonstration the map no longer holds is still written, and reported on recovery
  return engine::WriteFileAtomic(demos_path, tr::SerializeDemonstration(d));
}

Status TerrainTask::OpenRecovered(const std::string& world_path, const std::string& demos_path,
                                  const std::string& original_path) {
  Result<tr::HeightMap> map = tr::LoadTerrain(world_path);
  if (!map) return map.error();
  std::optional<tr::Demonstration> demo;
  std::string note;
  std::error_code ec;
  if (std::filesystem::exists(demos_path, ec)) {
    // the map is the larger part of the work: it is recovered even when the demonstration is not
    Result<tr::Demonstration> d = tr::LoadDemonstration(demos_path, *map);
    if (d) demo = std::move(*d);
    else note = " (its demonstration could not be recovered: " + d.error().message + ")";
  }
  ResetDocument(std::move(*map), original_path);
  if (demo) demo_ = std::move(*demo);
  saved_terrain_ = ~0ull;  // unsaved until saved: the map always, the demonstration when there is one
  saved_demo_ = demo ? ~0ull : 0;
  Say("recovered unsaved work" + (path_.empty() ? std::string() : " of " + path_) + ": save it to keep it" + note,
      !note.empty());
  return Status::Ok();
}

std::string TerrainTask::Summary() const {
  const tr::Demonstration& d = demo_;
  return map_.name + " · " + std::to_string(d.body_path.size()) + " waypoint(s), " + std::to_string(d.labels.size()) +
         " footstep label(s)";
}

std::optional<uint64_t> TerrainTask::ContentHash() const {
  // what Save writes, the map and the demonstration: the heights by their bits (a brush stroke
  // changes the document every frame; serialising a large map each time would cost milliseconds)
  engine::Fnv1a h;
  h.AddBytes(map_.name);
  h.AddWord(static_cast<uint64_t>(map_.width)), h.AddWord(static_cast<uint64_t>(map_.height));
  h.AddDouble(map_.cell_size);
  for (float z : map_.heights) h.AddDouble(z);
  h.AddBytes(tr::SerializeDemonstration(demo_));
  return h.Value();
}

}  // namespace apprentice::tasks::terrain
