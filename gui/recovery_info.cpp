#include "gui/recovery_info.h"

#include <exception>

namespace apprentice::gui {

Result<RecoveryInfo> ReadRecoveryInfo(const std::string& file, const std::string& default_task,
                                      const std::string& folder_task) {
  RecoveryInfo info;
  info.task_id = default_task;
  Status st = Status::Ok();
  try {
    st = engine::LoadJsonDocument(file, [&](const engine::JsonCursor& root) {
      engine::CheckHeader(root, kRecoveryInfoFormat, 1);
      info.saved_at = root["saved_at"].Int(0, INT64_MAX);
      info.path = root["path"].String();
      if (auto task = root.Find("task")) info.task_id = task->String();
    });
  } catch (const std::exception& e) {  // a loader's escaped exception must not make every start abort
    st = Error{file + ": " + e.what()};
  }
  if (!st) return st.error();
  if (!folder_task.empty() && info.task_id != folder_task)
    return Error{file + ": the copy is of the task \"" + info.task_id + "\", in the folder of \"" + folder_task + "\""};
  return info;
}

engine::Json RecoveryInfoJson(const RecoveryInfo& info) {
  return engine::Json{{"format", kRecoveryInfoFormat}, {"version", 1}, {"saved_at", info.saved_at},
                      {"path", info.path}, {"task", info.task_id}};
}

}  // namespace apprentice::gui
