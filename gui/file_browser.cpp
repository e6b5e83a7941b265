// The workbench's own file chooser (file_browser.h).

#include "gui/file_browser.h"

#include <imgui.h>
#include <imgui_internal.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <system_error>
#include <utility>

#include "gui/platform/keys.h"
#include "tasks/task.h"

namespace apprentice::gui {

namespace fs = std::filesystem;

namespace {

std::string Home() {
  const char* h = std::getenv("HOME");
  return h && *h ? h : "/";
}

bool EndsWith(const std::string& s, const std::string& end) {
  return s.size() >= end.size() && std::equal(end.rbegin(), end.rend(), s.rbegin(),
                                               [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}

}  // namespace

std::vector<std::pair<std::string, std::string>> FilePlaces(const std::vector<std::string>& recent) {
  std::vector<std::pair<std::string, std::string>> out = {{"Home", Home()}};
  std::error_code ec;
  const fs::path assets = fs::weakly_canonical(tasks::AssetPath(""), ec);
  if (!ec && fs::is_directory(assets, ec)) out.push_back({"Assets", assets.string()});
  for (const std::string& r : recent) {
    const std::string dir = fs::absolute(r, ec).parent_path().string();
    if (ec || !fs::is_directory(dir, ec)) continue;
    if (std::none_of(out.begin(), out.end(), [&](const auto& p) { return p.second == dir; }))
      out.push_back({fs::path(dir).filename().string() + "/", dir});
  }
  return out;
}

void FileBrowser::Begin(Options options) {
  options_ = std::move(options);
  error_.clear(), replacing_.clear(), save_name_.clear();
  SetField("");
  refocus_ = true;
  std::error_code ec;
  std::string folder = fs::current_path(ec).string();
  if (!options_.start.empty()) {
    const fs::path start = fs::absolute(options_.start, ec);
    if (fs::is_directory(start, ec)) {
      folder = start.string();
    } else {
      if (fs::is_directory(start.parent_path(), ec)) folder = start.parent_path().string();
      if (options_.mode == Mode::kSave) save_name_ = start.filename().string();
    }
  }
  if (!SetFolder(folder)) (void)SetFolder(Home());
  error_.clear();
}

Status FileBrowser::SetFolder(const std::string& folder) {
  std::error_code ec;
  const fs::path dir = fs::weakly_canonical(fs::absolute(folder, ec), ec);
  if (ec || !fs::is_directory(dir, ec)) return Error{"no folder " + folder};
  std::vector<FileEntry> folders, files;
  fs::directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec);
  if (ec) return Error{"cannot read the folder " + dir.string() + ": " + ec.message()};
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) break;
    const std::string name = it->path().filename().string();
    if (name.empty() || name[0] == '.') continue;  // hidden, as the desktop's chooser does
    std::error_code e2;
    if (it->is_directory(e2)) folders.push_back({name, true});
    else if (Accepts(name)) files.push_back({name, false});
  }
  auto by_name = [](const FileEntry& a, const FileEntry& b) { return a.name < b.name; };
  std::sort(folders.begin(), folders.end(), by_name);
  std::sort(files.begin(), files.end(), by_name);
  folders.insert(folders.end(), files.begin(), files.end());
  entries_ = std::move(folders);
  folder_ = dir.string();
  selected_ = -1;
  error_.clear();
  SetField(options_.mode == Mode::kSave ? save_name_ : std::string());
  refocus_ = true;
  return Status::Ok();
}

Status FileBrowser::Parent() {
  const fs::path p(folder_);
  if (!p.has_parent_path() || p.parent_path() == p) return Error{"no folder above " + folder_};
  return SetFolder(p.parent_path().string());
}

void FileBrowser::Select(int index) {
  if (entries_.empty()) return;
  selected_ = std::clamp(index, 0, static_cast<int>(entries_.size()) - 1);
  const FileEntry& e = entries_[static_cast<size_t>(selected_)];
  SetField(e.folder ? e.name + "/" : e.name);
  if (!e.folder && options_.mode == Mode::kSave) save_name_ = e.name;
}

void FileBrowser::Move(int delta) { Select(selected_ < 0 ? (delta > 0 ? 0 : static_cast<int>(entries_.size()) - 1) : selected_ + delta); }

std::string FileBrowser::Resolve(const std::string& text) const {
  std::string t = text;
  if (t == "~" || t.rfind("~/", 0) == 0) t = Home() + t.substr(1);
  const fs::path p(t);
  return (p.is_absolute() ? p : fs::path(folder_) / p).lexically_normal().string();
}

bool FileBrowser::Accepts(const std::string& name) const {
  if (options_.extensions.empty()) return true;
  return std::any_of(options_.extensions.begin(), options_.extensions.end(), [&](const std::string& e) { return EndsWith(name, e); });
}

std::optional<std::string> FileBrowser::Enter() {
  if (!replacing_.empty()) return ConfirmReplace();
  std::string text = field_;
  if (text.empty() && selected_ >= 0) text = entries_[static_cast<size_t>(selected_)].name;
  if (text.empty()) {
    SetError(options_.mode == Mode::kSave ? "type a file name" : "choose a file, or type its path");
    return std::nullopt;
  }
  std::string path = Resolve(text);
  while (path.size() > 1 && path.back() == '/') path.pop_back();
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    if (Status s = SetFolder(path); !s) SetError(s.error().message);
    return std::nullopt;
  }
  if (options_.mode == Mode::kOpen) {
    if (!fs::exists(path, ec)) {
      SetError("no file " + path);
      return std::nullopt;
    }
    return path;
  }
  // Save: a file that exists is replaced only when the person says so
  if (fs::exists(path, ec)) {
    replacing_ = path;
    return std::nullopt;
  }
  return path;
}

std::optional<std::string> FileBrowser::ConfirmReplace() {
  if (replacing_.empty()) return std::nullopt;
  return std::exchange(replacing_, std::string());
}

std::optional<std::string> FileBrowser::Draw(bool* cancelled) {
  std::optional<std::string> chosen;
  const float em = ImGui::GetFontSize();
  const ImGuiStyle& style = ImGui::GetStyle();
  // the folder and the places
  ImGui::TextDisabled("Folder:");
  ImGui::SameLine();
  ImGui::TextUnformatted(folder_.c_str());
  if (ImGui::Button("Parent")) {
    if (Status s = Parent(); !s) SetError(s.error().message);
  }
  for (const auto& [label, dir] : options_.places) {
    ImGui::SameLine();
    // the row wraps before a button that would leave the window
    const float w = ImGui::CalcTextSize(label.c_str()).x + 2 * style.FramePadding.x;
    if (ImGui::GetCursorPosX() + w > ImGui::GetWindowContentRegionMax().x) ImGui::NewLine();
    if (ImGui::Button(label.c_str())) {
      if (Status s = SetFolder(dir); !s) SetError(s.error().message);
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", dir.c_str());
  }
  // the listing: folders first, then the files this dialog takes
  const float list_height = std::max(5 * em, ImGui::GetIO().DisplaySize.y * 0.62f - 11 * em);
  ImGui::BeginChild("##listing", ImVec2(0, list_height), true);
  bool open_selected = false;
  for (int i = 0; i < static_cast<int>(entries_.size()); ++i) {
    const FileEntry& e = entries_[static_cast<size_t>(i)];
    const std::string label = (e.folder ? "[folder]  " + e.name + "/" : "          " + e.name) + "##" + std::to_string(i);
    if (ImGui::Selectable(label.c_str(), i == selected_, ImGuiSelectableFlags_AllowDoubleClick)) {
      Select(i);
      if (ImGui::IsMouseDoubleClicked(0)) open_selected = true;
    }
    if (i == selected_ && scroll_to_selection_) ImGui::SetScrollHereY(0.5f), scroll_to_selection_ = false;
  }
  if (entries_.empty()) ImGui::TextDisabled("(no folders and no matching files here)");
  ImGui::EndChild();
  std::string shown;
  for (const std::string& e : options_.extensions) shown += (shown.empty() ? "" : ", ") + ("*" + e);
  ImGui::TextDisabled("Showing folders and %s", shown.empty() ? "every file" : shown.c_str());
  // the path field keeps the keyboard: on opening, and again after an error
  ImGui::TextUnformatted(options_.mode == Mode::kSave ? "File name:" : "File:");
  ImGui::SetNextItemWidth(-1);
  // ImGui edits its own copy of an active field: a text set from outside replaces it
  if (field_changed_ && ImGui::GetActiveID() == ImGui::GetID("##path")) ImGui::ClearActiveID(), refocus_ = true;
  field_changed_ = false;
  if (refocus_ && replacing_.empty()) ImGui::SetKeyboardFocusHere(), refocus_ = false;
  const bool typed_enter = ImGui::InputText("##path", &field_, ImGuiInputTextFlags_EnterReturnsTrue);
  if (ImGui::IsItemEdited()) {
    error_.clear(), selected_ = -1;
    if (options_.mode == Mode::kSave) save_name_ = field_;
  }
  if (typed_enter) refocus_ = true;  // Enter ends ImGui's editing: the field takes the keyboard back
  if (!error_.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.8f, 0.05f, 0.05f, 1.0f));
    ImGui::TextWrapped("%s", error_.c_str());
    ImGui::PopStyleColor();
  }
  const bool modal_top = ImGui::IsWindowFocused(ImGuiFocusedFlags_RootAndChildWindows);
  if (!replacing_.empty()) {
    ImGui::TextWrapped("%s exists. Replace it?", fs::path(replacing_).filename().string().c_str());
    if (ImGui::Button("Replace", ImVec2(8 * em, 0)) || (modal_top && ImGui::IsKeyPressed(keys::kEnter))) chosen = ConfirmReplace();
    ImGui::SameLine();
    if (ImGui::Button("Keep it", ImVec2(8 * em, 0)) || (modal_top && ImGui::IsKeyPressed(keys::kEscape))) CancelReplace();
    return chosen;
  }
  // the keys: ↑ ↓ walk the listing, Backspace in an empty field goes up, Escape cancels
  if (modal_top) {
    if (ImGui::IsKeyPressed(keys::kUp)) Move(-1), scroll_to_selection_ = true;
    if (ImGui::IsKeyPressed(keys::kDown)) Move(+1), scroll_to_selection_ = true;
    if (ImGui::IsKeyPressed(keys::kBackspace) && field_.empty() && !backspace_edited_) {
      if (Status s = Parent(); !s) SetError(s.error().message);
    }
    if (ImGui::IsKeyPressed(keys::kEscape)) *cancelled = true;
  }
  backspace_edited_ = !field_.empty();  // a Backspace that emptied the field this frame is no "go up"
  const bool open_mode = options_.mode == Mode::kOpen;
  const bool ok = ImGui::Button(open_mode ? "Open" : "Save", ImVec2(8 * em, 0));
  ImGui::SameLine();
  if (ImGui::Button("Cancel", ImVec2(8 * em, 0))) *cancelled = true;
  // Enter also when the field did not take it (inactive, or activated only this frame)
  if (ok || typed_enter || open_selected || (modal_top && ImGui::IsKeyPressed(keys::kEnter))) {
    chosen = Enter();
    if (!chosen) refocus_ = true;
  }
  return chosen;
}

}  // namespace apprentice::gui
