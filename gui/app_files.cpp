// The workbench's file dialogs (app.h): the desktop's chooser (gui/desktop_chooser.h) in an
// interactive window that has one, else the workbench's own browser (gui/file_browser.h) in a
// modal popup; what a chosen file does; and the check of a scenario before unsaved work is
// discarded for it (issue 20: a bad file shows its error and discards nothing).

#include <imgui.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <utility>
#include <vector>

#include "gui/app.h"
#include "tasks/registry.h"

namespace apprentice::gui {

namespace {

const std::vector<std::string>& FileDialogNames() {
  static const std::vector<std::string> kNames = {"Open scenario",     "Save scenario as",         "Open demonstrations",
                                                  "Save demonstrations as", "Export screenshot", "Export iteration records",
                                                  "Save learning result"};
  return kNames;
}

}  // namespace

Status App::CheckScenario(const std::string& path) const {
  // a fresh instance of the task loads the file: the document open stays as it is
  const tasks::TaskInfo* info = tasks::FindTask(ws_.TaskId());
  if (!info || !info->make) return Status::Ok();
  std::unique_ptr<tasks::Task> probe = info->make();
  return probe->Open(path);
}

void App::OpenScenarioChecked(const std::string& path) {
  if (ws_.Dirty()) {
    if (Status s = CheckScenario(path); !s) return ReportError(s.error().message);
  }
  ConfirmDiscard("open " + path, [this, path] {
    if (Status r = ws_.OpenScenario(path); !r) ReportError(r.error().message);
  });
}

bool App::BeginFileDialog(const std::string& name) {
  if (std::find(FileDialogNames().begin(), FileDialogNames().end(), name) == FileDialogNames().end()) return false;
  const bool open = name.rfind("Open", 0) == 0;
  const bool demos = name.find("demonstrations") != std::string::npos;
  std::vector<std::string> extensions = name == "Export screenshot"          ? std::vector<std::string>{".png"}
                                        : name == "Export iteration records" ? std::vector<std::string>{".csv"}
                                        : name == "Save learning result"     ? std::vector<std::string>{".json"}
                                                                             : ws_.active().FileExtensions(demos);
  std::string start = name == "Export screenshot"          ? ws_.DocumentName() + ".png"
                      : name == "Export iteration records" ? ws_.DocumentName() + ".iterations.csv"
                      : name == "Save learning result"     ? ws_.DocumentName() + ".result.json"
                      : name == "Save scenario as"         ? (ws_.path().empty() ? ws_.DocumentName() + ".json" : ws_.path())
                      : name == "Save demonstrations as"
                          ? (ws_.demos_path().empty() ? ws_.DocumentName() + ".demos.json" : ws_.demos_path())
                          : std::string();
  if (open) {  // the folder of the document, else of the newest recent file
    const std::string near = demos && !ws_.demos_path().empty() ? ws_.demos_path()
                             : !ws_.path().empty()              ? ws_.path()
                             : !ws_.recent().empty()            ? ws_.recent().front()
                                                                : std::string();
    if (!near.empty()) start = std::filesystem::path(near).parent_path().string();
  }
  file_dialog_ = name;
  // the desktop's chooser in a person's window; scripts and headless runs use the browser
  if (!scripted_ && !platform_.Headless() && DesktopChooser::Available()) {
    if (Status s = desktop_chooser_.Start(name, !open, extensions, start); s) return true;
    ws_.Say("the desktop's file chooser did not start: the workbench's own is used", true);
  }
  std::vector<std::string> recent(ws_.recent().begin(), ws_.recent().end());
  browser_.Begin({open ? FileBrowser::Mode::kOpen : FileBrowser::Mode::kSave, std::move(extensions), start, FilePlaces(recent)});
  return false;
}

void App::PollDesktopChooser() {
  if (!desktop_chooser_.Running()) return;
  const std::optional<std::string> chosen = desktop_chooser_.Poll();
  if (!chosen) return;  // still open
  const std::string name = std::exchange(file_dialog_, std::string());
  if (!desktop_chooser_.error().empty()) return ReportError(desktop_chooser_.error());
  if (chosen->empty()) return;  // cancelled
  bool closes = true;
  if (Status s = FileChosen(name, *chosen, &closes); !s) ReportError(s.error().message);
}

Status App::FileChosen(const std::string& name, const std::string& path, bool* closes) {
  *closes = true;
  if (name == "Open scenario") {
    if (!ws_.Dirty()) return ws_.OpenScenario(path);
    // unsaved work: the file is checked first, and only a good one asks to discard it
    if (Status s = CheckScenario(path); !s) return s;
    ConfirmDiscard("open " + path, [this, path] {
      if (Status r = ws_.OpenScenario(path); !r) ReportError(r.error().message);
    });
    return Status::Ok();
  }
  if (name == "Save scenario as") return ws_.SaveScenario(path);
  if (name == "Export screenshot") {
    export_path_ = path;  // written after the next frame is rendered, without this dialog
    return Status::Ok();
  }
  if (name == "Export iteration records") {
    Status s = ws_.ExportIterations(path);
    if (s) ws_.Say("exported the iteration records to " + path);
    return s;
  }
  if (name == "Save learning result") {
    Status s = ws_.SaveLearningResult(path);
    if (s) ws_.Say("saved the learning result to " + path);
    return s;
  }
  if (name == "Open demonstrations") return ws_.OpenDemonstrations(path);
  return ws_.SaveDemonstrations(path);
}

void App::ShowFileDialogs() {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  const float em = ImGui::GetFontSize();
  bool any = false;
  for (const std::string& name : FileDialogNames()) {
    ImGui::SetNextWindowPos(ImVec2(display.x * 0.5f, display.y * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowSize(ImVec2(std::min(display.x * 0.9f, em * 50), 0));
    if (!ImGui::BeginPopupModal(name.c_str(), nullptr, ImGuiWindowFlags_NoSavedSettings)) continue;
    popup_open_ = any = true;
    file_dialog_ = name;
    bool cancelled = false;
    if (const std::optional<std::string> chosen = browser_.Draw(&cancelled)) {
      bool closes = true;
      if (Status s = FileChosen(name, *chosen, &closes); !s) {
        browser_.SetError(s.error().message);  // the dialog stays open, the field keeps the keyboard: nothing is lost
        ws_.Say(s.error().message, true);
        last_error_ = s.error().message;
      } else if (closes) {
        ImGui::CloseCurrentPopup();
        file_dialog_.clear();
      }
    }
    if (cancelled) {
      ImGui::CloseCurrentPopup();
      file_dialog_.clear();
    }
    ImGui::EndPopup();
  }
  if (!any && !desktop_chooser_.Running()) file_dialog_.clear();
}

}  // namespace apprentice::gui
