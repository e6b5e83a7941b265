#pragma once
// The document plumbing every task shares: an undo stack of whole-document snapshots with labels,
// the document's version (every change increments it; learning runs built from an older one go
// stale) and dirty tracking per part (a world and its demonstrations are saved to separate files).
// Written once here so a task's session holds only what is its own. UI thread only.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace apprentice::tasks {

/// Undo and redo over whole snapshots of a document `Doc` (worlds are small: a lot, a height map
/// of 100² cells, a grid). At most `limit` steps are kept; the oldest go first.
template <typename Doc>
class UndoStack {
 public:
  explicit UndoStack(size_t limit = 200) : limit_(limit) {}

  /// Records `before` (the document before an edit named `label`) and forgets what was undone.
  void Push(Doc before, std::string label) {
    undo_.push_back({std::move(before), std::move(label)});
    if (undo_.size() > limit_) undo_.erase(undo_.begin());
    redo_.clear();
  }
  /// Steps back: `current` goes onto the redo stack and the document to restore is returned with
  /// its label; nullopt when there is nothing to undo.
  std::optional<std::pair<Doc, std::string>> Undo(Doc current) { return Move(undo_, redo_, std::move(current)); }
  std::optional<std::pair<Doc, std::string>> Redo(Doc current) { return Move(redo_, undo_, std::move(current)); }
  void Clear() { undo_.clear(), redo_.clear(); }

  bool CanUndo() const { return !undo_.empty(); }
  bool CanRedo() const { return !redo_.empty(); }
  std::string UndoLabel() const { return undo_.empty() ? "" : undo_.back().label; }
  std::string RedoLabel() const { return redo_.empty() ? "" : redo_.back().label; }
  size_t UndoDepth() const { return undo_.size(); }

 private:
  struct Entry {
    Doc doc;
    std::string label;
  };
  static std::optional<std::pair<Doc, std::string>> Move(std::vector<Entry>& from, std::vector<Entry>& to, Doc current) {
    if (from.empty()) return std::nullopt;
    Entry e = std::move(from.back());
    from.pop_back();
    to.push_back({std::move(current), e.label});
    return std::make_pair(std::move(e.doc), std::move(e.label));
  }
  size_t limit_;
  std::vector<Entry> undo_, redo_;
};

/// Change counters of a document with a world and its demonstrations: every edit of a part gives
/// it a new id (ids never repeat, so undoing back to the saved state is clean again), `version`
/// counts every change of either, and the saved ids say what the files hold.
struct DocumentIds {
  uint64_t world = 0, demos = 0;
  bool operator==(const DocumentIds&) const = default;
};

class DocumentVersions {
 public:
  /// A fresh id for a part that changed (store it in the document, so undo restores it).
  uint64_t NewId() { return next_id_++; }
  /// Counts one change of the document (edit, undo, redo, open).
  void Changed() { ++version_; }
  uint64_t version() const { return version_; }
  /// What was last opened or saved.
  void SavedWorld(uint64_t id) { saved_.world = id; }
  void SavedDemos(uint64_t id) { saved_.demos = id; }
  void Saved(DocumentIds ids) { saved_ = ids; }
  bool Dirty(DocumentIds now) const { return !(now == saved_); }

 private:
  uint64_t next_id_ = 1;
  uint64_t version_ = 1;
  DocumentIds saved_;
};

}  // namespace apprentice::tasks
