#pragma once
// The workbench's own file chooser (issue 20: instead of a bare path field): a folder listing with
// folders first, then the files the current dialog takes (by ending), places to jump to (parent,
// home, the assets folder, recent folders), a path field that keeps the keyboard after an error
// and shows the error under it, keys (↑ ↓ select, Enter opens, Backspace in an empty field goes
// to the parent, Escape cancels), double-click, and in Save mode a file-name field and a question
// before replacing a file. The listing and navigation are plain C++ (scripts and tests drive them
// as the keys do); Draw lays them out with ImGui inside the current window. UI thread only.

#include <optional>
#include <string>
#include <vector>

#include "engine/result.h"

namespace apprentice::gui {

/// One entry of a folder's listing.
struct FileEntry {
  std::string name;
  bool folder = false;
};

/// See the file comment.
class FileBrowser {
 public:
  enum class Mode { kOpen, kSave };
  struct Options {
    Mode mode = Mode::kOpen;
    std::vector<std::string> extensions;  ///< ".json", ".demos.json"; empty: every file
    std::string start;                     ///< a file (its folder listed; Save: its name in the field) or a folder
    std::vector<std::pair<std::string, std::string>> places;  ///< {label, folder}: home, assets, recent folders
  };

  /// Starts a new choice (the listing of the start's folder, or of the working folder).
  void Begin(Options options);
  Mode mode() const { return options_.mode; }
  const std::string& folder() const { return folder_; }
  const std::vector<FileEntry>& entries() const { return entries_; }
  const std::vector<std::pair<std::string, std::string>>& places() const { return options_.places; }
  int selected() const { return selected_; }
  /// The path field (a name in the folder, or a path, relative or absolute; "~" is home).
  const std::string& field() const { return field_; }
  /// Replaces the field's text (a script's typing; the selection's name).
  void SetField(std::string text) { field_ = std::move(text), field_changed_ = true, error_.clear(); }
  /// What is wrong with the last choice, shown under the field ("" when nothing is).
  const std::string& error() const { return error_; }
  void SetError(std::string text) { error_ = std::move(text), refocus_ = true; }
  /// The file Save would replace, waiting for Replace (ConfirmReplace) or back (CancelReplace).
  const std::string& replacing() const { return replacing_; }

  /// Lists `folder` (it becomes the current one); fails, keeping the current one, when it is none.
  Status SetFolder(const std::string& folder);
  Status Parent();
  /// Moves the selection by `delta` (clamped) and puts its name in the field ("name/" for a folder).
  void Move(int delta);
  /// Selects entry `index` as a click does.
  void Select(int index);
  /// Enter: the field (else the selection) names a folder: it is opened; a file: it is the answer
  /// (Save: after ConfirmReplace when it exists). nullopt: no answer yet (error() may say why).
  std::optional<std::string> Enter();
  std::optional<std::string> ConfirmReplace();
  void CancelReplace() { replacing_.clear(), refocus_ = true; }

  /// The browser inside the current ImGui window; `cancelled` is set on Escape or Cancel. Returns
  /// the chosen file once.
  std::optional<std::string> Draw(bool* cancelled);

  /// The full path `text` names, relative to the current folder ("~/x" under home).
  std::string Resolve(const std::string& text) const;
  /// True when `name` ends with one of the extensions (or there are none).
  bool Accepts(const std::string& name) const;

 private:
  Options options_;
  std::string folder_;
  std::vector<FileEntry> entries_;
  int selected_ = -1;
  std::string field_;
  std::string save_name_;  // Save: the file name, kept while the selection walks over folders
  std::string error_;
  std::string replacing_;
  bool refocus_ = true;  // give the path field the keyboard next frame (opening, after an error)
  bool scroll_to_selection_ = false;
  bool field_changed_ = false;  // set from outside the field: ImGui's copy of an active field is dropped
  bool backspace_edited_ = false;  // the field had text last frame: a Backspace edits it, no "go up"
};

/// The folders a chooser offers as places: home, the shipped assets, the folders of `recent` files
/// (each once, existing ones only).
std::vector<std::pair<std::string, std::string>> FilePlaces(const std::vector<std::string>& recent);

}  // namespace apprentice::gui
