#include "gui/autosave.h"

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>

#include "engine/json_io.h"
#include "gui/recovery_info.h"
#include "gui/workspace.h"
#include "tasks/registry.h"

namespace apprentice::gui {

namespace fs = std::filesystem;

namespace {

constexpr const char* kLatest = "latest";
constexpr const char* kPrev = "prev";
constexpr const char* kDamaged = "damaged";
// written into a copy before it is opened and removed after: found at a start, it says that the
// start before died while opening that copy
constexpr const char* kOpening = "opening";
const char* const kFiles[] = {"scenario.json", "scenario.demos.json", "info.json"};  // the marker last

std::string Stamp(int64_t unix_seconds) {
  const std::time_t t = static_cast<std::time_t>(unix_seconds);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
  return buf;
}

// Opens one generation folder; every failure, an exception included, is an Error.
Result<Recovery> OpenGeneration(const fs::path& gen, const std::string& folder_task) {
  std::error_code ec;
  if (fs::exists(gen / kOpening, ec))
    return Error{"the start before stopped while opening it (it is not opened again)"};
  { std::ofstream(gen / kOpening) << "opening\n"; }
  Recovery r;
  Status st = Status::Ok();
  try {
    // a copy from before info.json named its task is the first task's
    Result<RecoveryInfo> marker = ReadRecoveryInfo((gen / "info.json").string(), tasks::Tasks().front().id, folder_task);
    if (marker) {
      r.task_id = marker->task_id;
      r.path = marker->path;
      r.saved_at = marker->saved_at;
    } else {
      st = marker.error();
    }
    const tasks::TaskInfo* info = st ? tasks::FindTask(r.task_id) : nullptr;
    if (st && (!info || !info->make)) st = Error{"the autosave is of an unknown task \"" + r.task_id + "\""};
    if (st) {
      r.session = info->make();
      st = r.session->OpenRecovered((gen / "scenario.json").string(), (gen / "scenario.demos.json").string(), r.path);
    }
  } catch (const std::exception& e) {  // a loader's escaped exception must not make every start abort
    st = Error{gen.string() + ": " + e.what()};
  }
  fs::remove(gen / kOpening, ec);
  if (!st) return st.error();
  return r;
}

// Moves `gen` to DIR/damaged/NAME-TIME (-2, -3, … when taken); the destination, or "" when it
// could be neither moved nor removed.
std::string MoveAside(const fs::path& dir, const fs::path& gen, const std::string& name, int64_t unix_now) {
  std::error_code ec;
  const fs::path damaged = dir / kDamaged;
  fs::create_directories(damaged, ec);
  fs::path dest = damaged / (name + "-" + Stamp(unix_now));
  for (int k = 2; fs::exists(dest, ec) && k < 1000; ++k) dest = damaged / (name + "-" + Stamp(unix_now) + "-" + std::to_string(k));
  fs::rename(gen, dest, ec);
  if (!ec) return dest.string();
  fs::remove_all(gen, ec);  // it must not be offered again
  return "";
}

// The layout before generations kept one copy in DIR itself: it becomes its task's latest.
void MigrateLegacy(const fs::path& dir) {
  std::error_code ec;
  if (!fs::exists(dir / "info.json", ec)) return;
  std::string id = tasks::Tasks().front().id;
  try {
    (void)engine::LoadJsonDocument((dir / "info.json").string(), [&](const engine::JsonCursor& root) {
      if (auto task = root.Find("task")) id = task->String();
    });
  } catch (const std::exception&) {  // opened, and reported, as the task's copy
  }
  if (!tasks::FindTask(id) || fs::exists(dir / id / kLatest, ec)) id = "legacy";
  const fs::path latest = dir / id / kLatest;
  fs::create_directories(latest, ec);
  for (const char* f : kFiles)
    if (fs::exists(dir / f, ec)) fs::rename(dir / f, latest / f, ec);
}

}  // namespace

std::string DefaultRecoveryDir() {
  const char* state = std::getenv("XDG_STATE_HOME");
  fs::path base;
  if (state && *state && fs::path(state).is_absolute()) {
    base = state;
  } else {
    const char* home = std::getenv("HOME");
    base = fs::path(home && *home ? home : "/tmp") / ".local" / "state";
  }
  return (base / "apprentice" / "recovery").string();
}

std::string Recovery::When() const {
  const std::time_t t = static_cast<std::time_t>(saved_at);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M", &tm);
  return buf;
}

Status WriteRecovery(const std::string& dir, const tasks::Task& task, int64_t unix_seconds) {
  std::error_code ec;
  const fs::path t = fs::path(dir) / task.Id(), latest = t / kLatest, prev = t / kPrev;
  fs::create_directories(t, ec);
  if (ec) return Error{"autosave: cannot create " + t.string() + " (" + ec.message() + ")"};
  if (fs::exists(latest / "info.json", ec)) {
    // the complete copy becomes the one before (a crash from here on leaves it, or it and the new one)
    fs::remove_all(prev, ec);
    fs::rename(latest, prev, ec);
    if (ec) return Error{"autosave: cannot move " + latest.string() + " to " + prev.string() + " (" + ec.message() + ")"};
  } else {
    fs::remove_all(latest, ec);  // none, or one a crash interrupted: prev is still the newest complete copy
  }
  fs::create_directories(latest, ec);
  if (ec) return Error{"autosave: cannot create " + latest.string() + " (" + ec.message() + ")"};
  if (Status s = task.WriteRecoveryCopy((latest / "scenario.json").string(), (latest / "scenario.demos.json").string()); !s)
    return Error{"autosave: " + s.error().message};
  const engine::Json info = RecoveryInfoJson({task.Id(), task.Path(), unix_seconds});
  if (Status s = engine::SaveJson((latest / "info.json").string(), info); !s) return Error{"autosave: " + s.error().message};
  return Status::Ok();
}

RecoveryScan ScanRecoveries(const std::string& dir, int64_t unix_now) {
  RecoveryScan scan;
  const fs::path d(dir);
  std::error_code ec;
  if (!fs::is_directory(d, ec)) return scan;
  MigrateLegacy(d);
  std::vector<std::string> ids;
  for (const tasks::TaskInfo& info : tasks::Tasks()) ids.push_back(info.id);
  ids.push_back("legacy");  // a migrated copy whose task was unknown: reported as damaged
  for (const std::string& id : ids) {
    for (const char* generation : {kLatest, kPrev}) {
      const fs::path gen = d / id / generation;
      // a folder without its marker is a write a crash interrupted: nothing to open, nothing damaged
      if (!fs::exists(gen / "info.json", ec)) continue;
      Result<Recovery> r = id == "legacy" ? Result<Recovery>(Error{"an autosave of an unknown task"}) : OpenGeneration(gen, id);
      if (r) {
        r->older = std::string(generation) == kPrev;
        scan.found.push_back(std::move(*r));
        break;
      }
      const std::string dest = MoveAside(d, gen, id + "-" + generation, unix_now);
      scan.moved_aside.push_back("the autosave in " + gen.string() + " is damaged (" + r.error().message + "); " +
                                 (dest.empty() ? "it was removed" : "it was moved to " + dest));
    }
  }
  return scan;
}

void RemoveRecovery(const std::string& dir, const std::string& task_id) {
  std::error_code ec;
  fs::remove_all(fs::path(dir) / task_id, ec);
  fs::remove(dir, ec);  // only when empty
}

void RemoveAllRecoveries(const std::string& dir) {
  std::error_code ec;
  for (const tasks::TaskInfo& info : tasks::Tasks()) fs::remove_all(fs::path(dir) / info.id, ec);
  for (const char* f : kFiles) fs::remove(fs::path(dir) / f, ec);  // the layout before generations
  fs::remove(dir, ec);  // only when empty
}

Status Autosaver::Tick(const Workspace& ws, double now_seconds) {
  Status first_error = Status::Ok();
  for (const tasks::Task* task : ws.VisitedTasks()) {
    if (!task->Autosaves()) continue;
    const std::string id = task->Id();
    TaskState& st = state_[id];
    std::error_code ec;
    if (!st.has_files) st.has_files = fs::exists(fs::path(dir_) / id, ec);
    if (!task->HasUnsavedWork()) {
      if (*st.has_files) RemoveRecovery(dir_, id), st.has_files = false;
      st.saved_version.reset();
      continue;
    }
    const uint64_t version = task->RecoveryVersion();
    if (st.saved_version == version || now_seconds - st.last_save < interval_) continue;
    st.last_save = now_seconds;
    const int64_t unix_now =
        std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count();
    if (Status s = WriteRecovery(dir_, *task, unix_now); !s) {
      if (!st.failed && first_error) first_error = s;  // said once
      st.failed = true;
      continue;
    }
    st.failed = false;
    st.has_files = true;
    st.saved_version = version;
  }
  return first_error;
}

// the work's versions stay known: what was removed is not written again until the work changes
void Autosaver::Clean() {
  RemoveAllRecoveries(dir_);
  for (auto& [id, st] : state_) st.has_files = false;
}

void Autosaver::Discard(const std::string& task_id) {
  RemoveRecovery(dir_, task_id);
  state_[task_id].has_files = false;
}

}  // namespace apprentice::gui
