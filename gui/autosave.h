#pragma once
// Autosave and crash recovery (docs/workbench.md "Autosave"): while the active task's document
// (world + demonstrations) has unsaved changes, the task writes a copy every few seconds to a
// recovery folder under $XDG_STATE_HOME/apprentice (default ~/.local/state/apprentice;
// Task::WriteRecoveryCopy), with info.json naming the task; a clean exit, or saving, removes it. On
// the next start the workbench offers "Recover unsaved work from <time>?" and the task opens the
// copy (Task::OpenRecovered). Tasks that keep no autosave (Task::Autosaves) are skipped. No ImGui
// here. UI thread only.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "engine/result.h"
#include "tasks/task.h"

namespace apprentice::gui {

class Workspace;

/// $XDG_STATE_HOME/apprentice/recovery, else $HOME/.local/state/apprentice/recovery.
std::string DefaultRecoveryDir();

/// What an autosave holds: a new instance of its task with the recovered document open (unsaved).
struct Recovery {
  std::unique_ptr<tasks::Task> session;
  std::string path;       ///< the scenario file the work belonged to ("" when never saved)
  int64_t saved_at = 0;   ///< seconds since the Unix epoch
  /// "2026-12-13 21:04" (local time), for the question to the user.
  std::string When() const;
};

/// Writes `task`'s document into `dir`: scenario.json and scenario.demos.json (each atomically),
/// then info.json last, so a crash half-way leaves either the previous autosave or none.
Status WriteRecovery(const std::string& dir, const tasks::Task& task, const std::string& path, int64_t unix_seconds);
/// Reads an autosave into a new instance of its task (the first registered one when info.json
/// names none): nullopt when there is none; an Error when it is unreadable (it is left in place).
std::optional<Result<Recovery>> ReadRecovery(const std::string& dir);
/// Removes the autosave (no error when there is none).
void RemoveRecovery(const std::string& dir);

/// Autosaves a workspace every `interval_seconds` while it is dirty and has changed since the
/// last autosave; removes the files once the document is saved (no longer dirty).
class Autosaver {
 public:
  Autosaver(std::string dir, double interval_seconds) : dir_(std::move(dir)), interval_(interval_seconds) {}
  /// Call once per frame with a steady clock; returns an error when a write failed (reported once).
  Status Tick(const Workspace& ws, double now_seconds);
  /// A clean exit: the work was saved or deliberately discarded.
  void Clean() { RemoveRecovery(dir_); }
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  double interval_;
  double last_save_ = -1e300;
  uint64_t saved_version_ = 0;
  bool has_files_ = false;
  bool failed_ = false;
};

}  // namespace apprentice::gui
