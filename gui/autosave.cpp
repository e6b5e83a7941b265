#include "gui/autosave.h"

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>

#include "engine/json_io.h"
#include "gui/workspace.h"
#include "tasks/registry.h"

namespace apprentice::gui {

namespace fs = std::filesystem;

namespace {
constexpr const char* kInfoFormat = "apprentice.recovery";
}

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

Status WriteRecovery(const std::string& dir, const tasks::Task& task, const std::string& path, int64_t unix_seconds) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Error{"autosave: cannot create " + dir + " (" + ec.message() + ")"};
  const fs::path d(dir);
  fs::remove(d / "info.json", ec);  // the marker goes first and comes back last
  if (Status s = task.WriteRecoveryCopy((d / "scenario.json").string(), (d / "scenario.demos.json").string()); !s)
    return Error{"autosave: " + s.error().message};
  const engine::Json info{{"format", kInfoFormat}, {"version", 1}, {"saved_at", unix_seconds}, {"path", path},
                          {"task", task.Id()}};
  if (Status s = engine::SaveJson((d / "info.json").string(), info); !s) return Error{"autosave: " + s.error().message};
  return Status::Ok();
}

std::optional<Result<Recovery>> ReadRecovery(const std::string& dir) {
  const fs::path d(dir);
  std::error_code ec;
  if (!fs::exists(d / "info.json", ec)) return std::nullopt;
  Recovery r;
  std::string id = tasks::Tasks().front().id;  // autosaves from before info.json named the task
  Status st = engine::LoadJsonDocument((d / "info.json").string(), [&](const engine::JsonCursor& root) {
    engine::CheckHeader(root, kInfoFormat, 1);
    r.saved_at = root["saved_at"].Int(0, INT64_MAX);
    r.path = root["path"].String();
    if (auto task = root.Find("task")) id = task->String();
  });
  if (!st) return Result<Recovery>(st.error());
  const tasks::TaskInfo* info = tasks::FindTask(id);
  if (!info || !info->make) return Result<Recovery>(Error{"the autosave is of an unknown task \"" + id + "\""});
  r.session = info->make();
  if (Status s = r.session->OpenRecovered((d / "scenario.json").string(), (d / "scenario.demos.json").string(), r.path); !s)
    return Result<Recovery>(s.error());
  return Result<Recovery>(std::move(r));
}

void RemoveRecovery(const std::string& dir) {
  std::error_code ec;
  const fs::path d(dir);
  fs::remove(d / "info.json", ec);
  fs::remove(d / "scenario.json", ec);
  fs::remove(d / "scenario.demos.json", ec);
  fs::remove(d, ec);  // only when empty
}

Status Autosaver::Tick(const Workspace& ws, double now_seconds) {
  if (!ws.active().Autosaves()) return Status::Ok();
  if (!ws.Dirty()) {
    if (has_files_) RemoveRecovery(dir_), has_files_ = false;
    return Status::Ok();
  }
  if (ws.document_version() == saved_version_ || now_seconds - last_save_ < interval_) return Status::Ok();
  last_save_ = now_seconds;
  const int64_t unix_now =
      std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  Status s = WriteRecovery(dir_, ws.active(), ws.path(), unix_now);
  if (!s) {
    if (failed_) return Status::Ok();  // said once
    failed_ = true;
    return s;
  }
  failed_ = false;
  has_files_ = true;
  saved_version_ = ws.document_version();
  return Status::Ok();
}

}  // namespace apprentice::gui
