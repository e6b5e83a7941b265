// The marker of an autosave generation (DIR/<task>/<generation>/info.json) through
// gui::ReadRecoveryInfo, as every start of the workbench reads it (a crash here would be a crash
// loop); what it accepts is written back by RecoveryInfoJson and must read back the same.
#include "fuzz_input.h"
#include "gui/recovery_info.h"

using namespace apprentice;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = fuzz::WriteInput(data, size, ".json");
  // the folder's task is known at a start; an empty one is the layout before generations
  const std::string folder = size % 2 ? "gridworld" : "";
  auto info = gui::ReadRecoveryInfo(path, "gridworld", folder);
  if (!info) {
    fuzz::CheckMessage(info.error());
    return 0;
  }
  if (info->saved_at < 0 || (!folder.empty() && info->task_id != folder)) std::abort();
  const std::string again = fuzz::InputPath(".again.json");
  if (!engine::SaveJson(again, gui::RecoveryInfoJson(*info))) std::abort();
  auto back = gui::ReadRecoveryInfo(again, "other", "");
  if (!back || back->task_id != info->task_id || back->path != info->path || back->saved_at != info->saved_at)
    std::abort();
  return 0;
}
