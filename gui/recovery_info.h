#pragma once
// The marker of an autosave generation, DIR/<task id>/<generation>/info.json (gui/autosave.h):
// which task the copy is of, the scenario file the work belonged to, and when it was written. Its
// own unit, with no task and no ImGui, so that the fuzz harness fuzz_autosave_info reads it exactly
// as a start of the workbench does (the copy's documents are the tasks' own loaders, fuzzed by
// theirs).

#include <cstdint>
#include <string>

#include "engine/json_io.h"
#include "engine/result.h"

namespace apprentice::gui {

inline constexpr const char* kRecoveryInfoFormat = "apprentice.recovery";

struct RecoveryInfo {
  std::string task_id;   ///< the task the copy is of
  std::string path;      ///< the scenario file the work belonged to ("" when never saved)
  int64_t saved_at = 0;  ///< seconds since the Unix epoch
};

/// Reads an info.json. `default_task` is taken when the file names no task (autosaves from before
/// info.json named it); `folder_task`, when not empty, is the task whose folder holds the copy, and
/// a copy of another task is refused. Every failure, an escaped exception included, is an Error
/// naming the file.
Result<RecoveryInfo> ReadRecoveryInfo(const std::string& file, const std::string& default_task,
                                      const std::string& folder_task);

/// The document WriteRecovery saves (atomically, through engine::SaveJson).
engine::Json RecoveryInfoJson(const RecoveryInfo& info);

}  // namespace apprentice::gui
