// The parking-lot task's autosave (tasks/task.h "autosave", gui/autosave.h): the lot is written as
// it is, valid or not (SaveLot refuses an invalid lot, and half-edited work is still work), the
// demonstrations beside it with the drive in progress appended as an unfinished one, so a crash
// while driving keeps the drive up to the last autosave.

#include "tasks/parking_lot/session.h"

#include "engine/hash.h"
#include "tasks/parking_lot/session_internal.h"

namespace apprentice::tasks::parking {

using namespace detail;

namespace {
// the style of a drive that was in progress when the autosave was written
constexpr const char* kUnfinishedStyle = "driven (unfinished, recovered)";
}  // namespace

bool ParkingTask::HasUnsavedWork() const { return Dirty() || (drive_ && drive_->demo.samples.size() >= 2); }

uint64_t ParkingTask::RecoveryVersion() const {
  // the document's version, and how far the drive in progress got (its samples only grow)
  const uint64_t drive = drive_ ? static_cast<uint64_t>(drive_->demo.samples.size()) + 1 : 0;
  return versions_.version() + (drive << 32);
}

std::optional<uint64_t> ParkingTask::ContentHash() const {
  // what Save writes, the lot and its demonstrations (the drive in progress is not the document yet)
  engine::Fnv1a h;
  h.AddBytes(pk::LotToJson(doc_.lot).dump());
  h.AddBytes(pk::DemonstrationsToJson(doc_.lot.name, doc_.demos).dump());
  return h.Value();
}

Status ParkingTask::WriteRecoveryCopy(const std::string& world_path, const std::string& demos_path) const {
  if (Status s = engine::SaveJson(world_path, pk::LotToJson(doc_.lot)); !s) return s;
  std::vector<pk::Demonstration> demos = doc_.demos;
  if (drive_ && drive_->demo.samples.size() >= 2) {
    demos.push_back(DriveSoFar());
    demos.back().style = kUnfinishedStyle;
  }
  if (demos.empty()) {  // the demonstrations file holds at least one
    std::error_code ec;
    std::filesystem::remove(demos_path, ec);
    return Status::Ok();
  }
  return pk::SaveDemonstrations(demos_path, doc_.lot.name, demos);
}

Status ParkingTask::OpenRecovered(const std::string& world_path, const std::string& demos_path,
                                  const std::string& original_path) {
  Result<pk::Lot> lot = pk::LoadLot(world_path);
  if (!lot) return lot.error();
  Doc doc;
  doc.lot = std::move(*lot);
  std::string note;
  std::error_code ec;
  if (std::filesystem::exists(demos_path, ec)) {
    // the lot is the larger part of the work: it is recovered even when its demonstrations are not
    Result<std::vector<pk::Demonstration>> demos = pk::LoadDemonstrations(demos_path, doc.lot);
    if (demos) {
      doc.demos = std::move(*demos);
      doc.demos_label = std::to_string(doc.demos.size()) + " recovered";
    } else {
      note = " (its demonstrations could not be recovered: " + demos.error().message + ")";
    }
  }
  ReplaceDocument(std::move(doc));
  // unsaved until saved: the lot always, the demonstrations when there are any
  versions_.Saved({0, doc_.demos.empty() ? doc_.demos_id : 0});
  path_ = original_path;
  demos_path_.clear();
  Say("recovered unsaved work" + (path_.empty() ? std::string() : " of " + path_) + ": save it to keep it" + note,
      !note.empty());
  return Status::Ok();
}

std::string ParkingTask::Summary() const {
  std::string s = doc_.lot.name + " · " + std::to_string(doc_.demos.size()) + " demonstration(s)";
  for (const pk::Demonstration& d : doc_.demos)
    if (d.style == kUnfinishedStyle) return s + ", one of them an unfinished drive";
  return s;
}

}  // namespace apprentice::tasks::parking
