#include "tasks/gridworld/gridworld_editor.h"

#include <algorithm>
#include <deque>

namespace apprentice::tasks::gridworld {

namespace {

bool SameTrajectories(const std::vector<engine::Trajectory>& a, const std::vector<engine::Trajectory>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].states != b[i].states || a[i].actions != b[i].actions) return false;
  return true;
}

void EnsureTerrain(GridWorld* world) {
  if (world->terrain.empty()) world->terrain.assign(world->NumCells(), 0);
}

bool ValidTerrain(const GridWorld& world, int terrain) {
  return terrain >= 0 && terrain < static_cast<int>(world.terrains.size());
}

}  // namespace

bool SameDocument(const Document& a, const Document& b) {
  return a.world.name == b.world.name && a.world.description == b.world.description &&
         Digest(a.world) == Digest(b.world) && a.demos.source == b.demos.source &&
         SameTrajectories(a.demos.trajectories, b.demos.trajectories);
}

void EditHistory::Push(EditCommand command) {
  if (SameDocument(command.before, command.after)) return;
  undo_revisions_.push_back(revision_);
  undo_.push_back(std::move(command));
  redo_.clear();
  redo_revisions_.clear();
  revision_ = next_revision_++;
  if (undo_.size() > kMaxUndo) {
    undo_.erase(undo_.begin());
    undo_revisions_.erase(undo_revisions_.begin());
  }
}

bool EditHistory::Undo(Document* doc) {
  if (undo_.empty()) return false;
  *doc = undo_.back().before;
  redo_revisions_.push_back(revision_);
  redo_.push_back(std::move(undo_.back()));
  undo_.pop_back();
  revision_ = undo_revisions_.back();
  undo_revisions_.pop_back();
  return true;
}

bool EditHistory::Redo(Document* doc) {
  if (redo_.empty()) return false;
  *doc = redo_.back().after;
  undo_revisions_.push_back(revision_);
  undo_.push_back(std::move(redo_.back()));
  redo_.pop_back();
  revision_ = redo_revisions_.back();
  redo_revisions_.pop_back();
  return true;
}

void EditHistory::Clear() {
  undo_.clear();
  redo_.clear();
  undo_revisions_.clear();
  redo_revisions_.clear();
  revision_ = next_revision_++;
}

bool PaintCell(GridWorld* world, Cell cell, int terrain) {
  if (!world->Contains(cell) || !ValidTerrain(*world, terrain)) return false;
  EnsureTerrain(world);
  uint8_t& t = world->terrain[world->StateOf(cell)];
  if (t == terrain) return false;
  t = static_cast<uint8_t>(terrain);
  return true;
}

bool FillRect(GridWorld* world, Cell a, Cell b, int terrain) {
  bool changed = false;
  const int x0 = std::max(0, std::min(a.x, b.x)), x1 = std::min(world->width - 1, std::max(a.x, b.x));
  const int y0 = std::max(0, std::min(a.y, b.y)), y1 = std::min(world->height - 1, std::max(a.y, b.y));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) changed |= PaintCell(world, {x, y}, terrain);
  return changed;
}

int FloodFill(GridWorld* world, Cell seed, int terrain) {
  if (!world->Contains(seed) || !ValidTerrain(*world, terrain)) return 0;
  EnsureTerrain(world);
  const int from = world->TerrainAt(seed);
  if (from == terrain) return 0;
  int changed = 0;
  std::deque<Cell> queue{seed};
  world->terrain[world->StateOf(seed)] = static_cast<uint8_t>(terrain);
  while (!queue.empty()) {
    const Cell c = queue.front();
    queue.pop_front();
    ++changed;
    for (int a = 0; a < 4; ++a) {
      const Cell n = world->Move(c, a);
      if (n == c || world->TerrainAt(n) != from) continue;
      world->terrain[world->StateOf(n)] = static_cast<uint8_t>(terrain);
      queue.push_back(n);
    }
  }
  return changed;
}

bool ToggleStart(GridWorld* world, Cell cell) {
  if (!world->Contains(cell)) return false;
  auto it = std::find(world->starts.begin(), world->starts.end(), cell);
  if (it != world->starts.end())
    world->starts.erase(it);
  else
    world->starts.push_back(cell);
  return true;
}

bool SetGoal(GridWorld* world, Cell cell) {
  if (!world->Contains(cell)) return false;
  if (world->goal && *world->goal == cell)
    world->goal.reset();
  else
    world->goal = cell;
  return true;
}

Status Resize(Document* doc, int width, int height) {
  GridWorld& old = doc->world;
  if (width < 1 || height < 1 || width > 512 || height > 512)
    return Error{"the grid must be between 1×1 and 512×512 cells in the editor"};
  GridWorld next = old;
  next.width = width;
  next.height = height;
  next.terrain.assign(static_cast<size_t>(width) * height, 0);
  for (int y = 0; y < std::min(height, old.height); ++y)
    for (int x = 0; x < std::min(width, old.width); ++x)
      next.terrain[next.StateOf({x, y})] = static_cast<uint8_t>(old.TerrainAt({x, y}));
  std::erase_if(next.starts, [&](Cell c) { return !next.Contains(c); });
  if (next.goal && !next.Contains(*next.goal)) next.goal.reset();
  if (next.NumFeatures() != old.NumFeatures()) next.true_weights.resize(0);
  // demonstrations are kept (re-indexed) when every cell is still inside, else dropped
  std::vector<engine::Trajectory> kept;
  for (const engine::Trajectory& t : doc->demos.trajectories) {
    engine::Trajectory moved = t;
    bool inside = true;
    for (StateId& s : moved.states) {
      const Cell c = old.CellOf(s);
      if (!next.Contains(c)) {
        inside = false;
        break;
      }
      s = next.StateOf(c);
    }
    if (inside) kept.push_back(std::move(moved));
  }
  doc->demos.trajectories = std::move(kept);
  doc->world = std::move(next);
  return Status::Ok();
}

std::optional<int> ActionBetween(Cell a, Cell b) {
  const int dx = b.x - a.x, dy = b.y - a.y;
  if (dx == 1 && dy == 0) return 0;
  if (dx == 0 && dy == 1) return 1;
  if (dx == -1 && dy == 0) return 2;
  if (dx == 0 && dy == -1) return 3;
  return std::nullopt;
}

std::vector<Cell> ShortestRoute(const GridWorld& world, Cell from, Cell to) {
  if (!world.Contains(from) || !world.Contains(to)) return {};
  // on an open grid a shortest route is any monotone staircase: go horizontally, then vertically
  std::vector<Cell> route{from};
  Cell c = from;
  while (c.x != to.x) {
    c.x += to.x > c.x ? 1 : -1;
    route.push_back(c);
  }
  while (c.y != to.y) {
    c.y += to.y > c.y ? 1 : -1;
    route.push_back(c);
  }
  return route;
}

int PathRecorder::Click(const GridWorld& world, Cell cell) {
  if (!world.Contains(cell)) return 0;
  if (cells_.empty()) {
    cells_.push_back(cell);
    return 1;
  }
  if (ReachedGoal(world)) return 0;
  const std::vector<Cell> route = ShortestRoute(world, cells_.back(), cell);
  int added = 0;
  for (size_t i = 1; i < route.size(); ++i) {
    cells_.push_back(route[i]);
    ++added;
    if (ReachedGoal(world)) break;  // the episode ends on arrival
  }
  return added;
}

bool PathRecorder::Step(const GridWorld& world, int action) {
  if (cells_.empty()) {
    cells_.push_back(DefaultStart(world));
    return true;
  }
  if (ReachedGoal(world)) return false;
  const Cell next = world.Move(cells_.back(), action);
  if (next == cells_.back()) return false;
  cells_.push_back(next);
  return true;
}

bool PathRecorder::Pop() {
  if (cells_.empty()) return false;
  cells_.pop_back();
  return true;
}

bool PathRecorder::ReachedGoal(const GridWorld& world) const {
  return !cells_.empty() && world.goal && world.goal_terminal && cells_.back() == *world.goal;
}

engine::Trajectory PathRecorder::ToTrajectory(const GridWorld& world) const {
  engine::Trajectory t;
  for (size_t i = 0; i < cells_.size(); ++i) {
    t.states.push_back(world.StateOf(cells_[i]));
    if (i + 1 < cells_.size()) t.actions.push_back(ActionBetween(cells_[i], cells_[i + 1]).value_or(0));
  }
  return t;
}

Cell DefaultStart(const GridWorld& world) { return world.starts.empty() ? Cell{0, 0} : world.starts.front(); }

engine::Trajectory GreedyPath(const GridWorld& world, const engine::Policy& policy, Cell start,
                              int max_states) {
  engine::Trajectory t;
  if (!world.Contains(start) || policy.num_states() != world.NumCells() || !policy.IsDeterministic()) return t;
  std::vector<uint8_t> seen(world.NumCells(), 0);
  Cell c = start;
  while (static_cast<int>(t.states.size()) < max_states) {
    const StateId s = world.StateOf(c);
    t.states.push_back(s);
    if (world.goal && world.goal_terminal && *world.goal == c) break;
    if (seen[s]) break;
    seen[s] = 1;
    const int a = policy.Action(s);
    const Cell next = world.Move(c, a);
    if (static_cast<int>(t.states.size()) >= max_states) break;
    t.actions.push_back(a);
    c = next;
  }
  if (t.actions.size() >= t.states.size()) t.actions.resize(t.states.size() - 1);
  return t;
}

}  // namespace apprentice::tasks::gridworld
