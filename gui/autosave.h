#pragma once
// Autosave and crash recovery (docs/workbench.md "Autosave and recovery"). While a task's document
// has unsaved work (Task::HasUnsavedWork) — every task visited, shown or not — the workbench has
// the task write a recovery copy (Task::WriteRecoveryCopy) every few seconds into
//
//     DIR/<task id>/latest/   scenario.json, scenario.demos.json, then info.json (the marker)
//     DIR/<task id>/prev/     the copy before it (moved there, whole, before each write)
//
// so a crash in the middle of a write still leaves the generation before. Saving a task's document,
// or a clean exit, removes its copies. On the next start the workbench offers each task's newest
// copy that opens (Task::OpenRecovered). A copy that does not open — malformed JSON, a truncated
// file, invalid values, or one whose opening never finished (the start before died in it, which the
// marker file `opening` tells) — is moved aside to DIR/damaged/<task id>-<generation>-<time>/ and
// reported, never opened again: no crash loop. No ImGui here. UI thread only.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/result.h"
#include "tasks/task.h"

namespace apprentice::gui {

class Workspace;

/// $XDG_STATE_HOME/apprentice/recovery, else $HOME/.local/state/apprentice/recovery.
std::string DefaultRecoveryDir();

/// What an autosave holds: a new instance of its task with the recovered document open (unsaved).
struct Recovery {
  std::unique_ptr<tasks::Task> session;
  std::string task_id;
  std::string path;       ///< the scenario file the work belonged to ("" when never saved)
  int64_t saved_at = 0;   ///< seconds since the Unix epoch
  bool older = false;     ///< the generation before the newest (which was damaged)
  /// "2026-12-13 21:04" (local time), for the question to the user.
  std::string When() const;
};

/// What a start found in the recovery folder.
struct RecoveryScan {
  std::vector<Recovery> found;           ///< at most one per task, in the registry's order
  std::vector<std::string> moved_aside;  ///< one line per damaged copy moved to DIR/damaged
};

/// Writes `task`'s recovery copy into DIR/<id>/latest, moving the complete copy there before to
/// DIR/<id>/prev (an incomplete one, left by a crash during a write, is dropped: prev stays).
Status WriteRecovery(const std::string& dir, const tasks::Task& task, int64_t unix_seconds);
/// Opens every task's newest copy that opens into a new instance of its task; moves damaged ones
/// aside (`unix_now` names them). An autosave of the layout before generations (DIR/info.json) is
/// taken as its task's newest copy.
RecoveryScan ScanRecoveries(const std::string& dir, int64_t unix_now);
/// Removes one task's copies (no error when there are none).
void RemoveRecovery(const std::string& dir, const std::string& task_id);
/// Removes every task's copies, and DIR when it is empty then; DIR/damaged stays.
void RemoveAllRecoveries(const std::string& dir);

/// Autosaves every visited task of a workspace, each every `interval_seconds` at most, while it has
/// unsaved work that changed since its last copy; removes a task's copies once its work is saved.
class Autosaver {
 public:
  Autosaver(std::string dir, double interval_seconds) : dir_(std::move(dir)), interval_(interval_seconds) {}
  /// Call once per frame with a steady clock; returns an error when a write failed (once per task
  /// until one succeeds again).
  Status Tick(const Workspace& ws, double now_seconds);
  /// A clean exit: the work was saved or deliberately discarded.
  void Clean();
  /// The user declined to recover `task_id`'s work.
  void Discard(const std::string& task_id);
  const std::string& dir() const { return dir_; }

 private:
  struct TaskState {
    double last_save = -1e300;
    std::optional<uint64_t> saved_version;  // the RecoveryVersion of the last copy written
    std::optional<bool> has_files;          // looked up on disk the first time
    bool failed = false;
  };
  std::string dir_;
  double interval_;
  std::map<std::string, TaskState> state_;
};

}  // namespace apprentice::gui
