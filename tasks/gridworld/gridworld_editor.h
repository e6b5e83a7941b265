#pragma once
// How input becomes edits and demonstrations in the gridworld: terrain tools (brush, rectangle,
// flood fill), start and goal cells, resize; undo/redo of every edit as commands; laying a
// demonstration by clicking cells (each click extends the path along a shortest route) or by
// driving with the arrow keys; a generated expert demonstration. No GL, no ImGui.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/policy.h"
#include "engine/result.h"
#include "engine/trajectory.h"
#include "tasks/gridworld/gridworld.h"

namespace apprentice::tasks::gridworld {

/// What the user edits and saves: the world and the demonstrations recorded in it.
/// Thread contract: a value.
struct Document {
  GridWorld world;
  DemonstrationSet demos;
};

/// One undoable edit: the document before and after it (a gridworld document is small — a
/// 128 × 128 world is 16 KiB of terrain — so whole states are the simplest exact command).
struct EditCommand {
  std::string label;  ///< "paint rocks", "delete demonstration 2", ...
  Document before;
  Document after;
};

/// Linear undo/redo history. `Revision()` changes on every push, undo and redo, so "unsaved" is
/// `Revision() != revision_at_last_save`. Not thread safe (UI thread only).
class EditHistory {
 public:
  /// Records an applied edit (drops the redo branch). Edits that change nothing are ignored; the
  /// oldest edits are forgotten beyond kMaxUndo.
  void Push(EditCommand command);
  static constexpr size_t kMaxUndo = 500;
  bool CanUndo() const { return undo_.size() > 0; }
  bool CanRedo() const { return redo_.size() > 0; }
  /// Labels of the next undo / redo ("" when none).
  std::string UndoLabel() const { return CanUndo() ? undo_.back().label : ""; }
  std::string RedoLabel() const { return CanRedo() ? redo_.back().label : ""; }
  /// Restores the state before the last edit into `doc`; false when there is nothing to undo.
  bool Undo(Document* doc);
  /// Re-applies the last undone edit; false when there is nothing to redo.
  bool Redo(Document* doc);
  void Clear();
  size_t UndoDepth() const { return undo_.size(); }
  size_t RedoDepth() const { return redo_.size(); }
  /// A number that identifies the current state in the history.
  int64_t Revision() const { return revision_; }

 private:
  std::vector<EditCommand> undo_;
  std::vector<EditCommand> redo_;
  std::vector<int64_t> undo_revisions_;  // revision before each undo_ entry
  std::vector<int64_t> redo_revisions_;  // revision after each redo_ entry
  int64_t revision_ = 0;
  int64_t next_revision_ = 1;
};

/// True when the two documents hold the same world and demonstrations.
bool SameDocument(const Document& a, const Document& b);

// ---- terrain and cell edits (each returns true when something changed) ----

/// Sets one cell's terrain.
bool PaintCell(GridWorld* world, Cell cell, int terrain);
/// Fills the rectangle spanned by two corner cells (clipped to the grid).
bool FillRect(GridWorld* world, Cell a, Cell b, int terrain);
/// 4-connected flood fill of the region of `seed`'s terrain; returns the number of cells changed.
int FloodFill(GridWorld* world, Cell seed, int terrain);
/// Adds `cell` to the start cells, or removes it when it is one.
bool ToggleStart(GridWorld* world, Cell cell);
/// Makes `cell` the goal (a second click on the goal removes it).
bool SetGoal(GridWorld* world, Cell cell);
/// Resizes the grid keeping the overlapping terrain (new cells get terrain 0); start cells and
/// the goal outside are dropped, demonstrations leaving the grid are dropped, and true weights
/// are dropped when the number of features changes. Fails on a size out of range.
Status Resize(Document* doc, int width, int height);

// ---- demonstrations ----

/// The action that moves from `a` to the neighbouring cell `b` (nullopt when not adjacent;
/// equal cells give nullopt too).
std::optional<int> ActionBetween(Cell a, Cell b);

/// A shortest 4-connected route from `from` to `to` (both inclusive). Ties are broken by
/// preferring horizontal moves first, so the route is the same every time.
std::vector<Cell> ShortestRoute(const GridWorld& world, Cell from, Cell to);

/// A demonstration being laid, cell by cell. Not thread safe (UI thread only).
class PathRecorder {
 public:
  /// Starts at `cell` when empty; otherwise extends the path along a shortest route to `cell`.
  /// Returns the number of cells added. Nothing is added once the path has reached a terminal goal.
  int Click(const GridWorld& world, Cell cell);
  /// One move from the end of the path (starting at the first start cell, or (0, 0), when
  /// empty); a move off the grid is ignored. Returns true when the path grew.
  bool Step(const GridWorld& world, int action);
  /// Removes the last cell (Backspace); false when empty.
  bool Pop();
  void Clear() { cells_.clear(); }
  bool Empty() const { return cells_.empty(); }
  const std::vector<Cell>& Cells() const { return cells_; }
  /// True when the path ends on the goal of a world whose goal is terminal.
  bool ReachedGoal(const GridWorld& world) const;
  /// States and actions (one fewer action than states).
  engine::Trajectory ToTrajectory(const GridWorld& world) const;

 private:
  std::vector<Cell> cells_;
};

/// Where a generated expert demonstration starts: the first start cell, else (0, 0).
Cell DefaultStart(const GridWorld& world);

/// Follows a deterministic greedy policy from `start` with the intended moves (no slip) until it
/// reaches a terminal goal, revisits a cell, or has `max_states` states.
engine::Trajectory GreedyPath(const GridWorld& world, const engine::Policy& policy, Cell start,
                              int max_states);

}  // namespace apprentice::tasks::gridworld
