// The App's part of crash recovery (gui/autosave.h, docs/workbench.md "Autosave and recovery"):
// the scan of the recovery folder when autosave is turned on, and the "Recover unsaved work"
// question, asked once per task that left work behind.

#include <imgui.h>

#include <chrono>

#include "gui/app.h"
#include "gui/platform/keys.h"
#include "tasks/registry.h"

namespace apprentice::gui {

void App::EnableAutosave(const std::string& dir, double interval_seconds) {
  autosaver_ = std::make_unique<Autosaver>(dir, interval_seconds);
  const int64_t unix_now =
      std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  RecoveryScan scan = ScanRecoveries(dir, unix_now);
  recoveries_.clear();
  for (Recovery& r : scan.found) recoveries_.push_back(std::move(r));
  recovered_.clear();
  recovery_problems_.clear();
  for (const std::string& line : scan.moved_aside) recovery_problems_ += (recovery_problems_.empty() ? "" : "\n") + line;
  if (!recoveries_.empty()) {
    pending_popup_ = "Recover unsaved work";
    if (!recovery_problems_.empty()) last_error_ = recovery_problems_, ws_.Say(recovery_problems_, true);
  } else if (!recovery_problems_.empty()) {
    ReportError(recovery_problems_);
  }
}

void App::ShowRecoveryPopup() {
  if (ImGui::BeginPopupModal("Recover unsaved work", nullptr, ImGuiWindowFlags_NoSavedSettings)) {
    popup_open_ = true;
    if (!recoveries_.empty()) {
      const Recovery& r = recoveries_.front();
      const tasks::TaskInfo* info = tasks::FindTask(r.task_id);
      ImGui::TextWrapped("The workbench did not exit cleanly. Recover the unsaved work of %s from %s?",
                         info ? info->label.c_str() : r.task_id.c_str(), r.When().c_str());
      ImGui::TextDisabled("%s%s", r.session->Summary().c_str(), r.path.empty() ? "" : (" · " + r.path).c_str());
      if (r.older) ImGui::TextWrapped("(The newest autosave was damaged: this is the one before it.)");
      if (recoveries_.size() > 1) ImGui::TextDisabled("%zu more task(s) to ask about after this one", recoveries_.size() - 1);
    }
    if (!recovery_problems_.empty()) {
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.8f, 0.05f, 0.05f, 1.0f));
      ImGui::TextWrapped("%s", recovery_problems_.c_str());
      ImGui::PopStyleColor();
    }
    const bool recover = ImGui::Button("Recover (Enter)") || ImGui::IsKeyPressed(keys::kEnter);
    ImGui::SameLine();
    const bool discard = ImGui::Button("Discard it") && !recover;
    if ((recover || discard) && !recoveries_.empty()) {
      Recovery r = std::move(recoveries_.front());
      recoveries_.pop_front();
      if (recover) {
        // the first task recovered is shown; the others wait in the Task menu
        if (recovered_.empty()) AdoptTask(std::move(r.session));
        else ws_.KeepTask(std::move(r.session));
        recovered_.push_back(r.task_id);
        std::string names;
        for (const std::string& id : recovered_) names += (names.empty() ? "" : ", ") + id;
        ws_.Say("recovered unsaved work (" + names + ")" + (r.path.empty() ? std::string() : " of " + r.path) +
                ": save it to keep it");
      } else if (autosaver_) {
        autosaver_->Discard(r.task_id);
      }
    }
    if (recoveries_.empty()) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
}

}  // namespace apprentice::gui
