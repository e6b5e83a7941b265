// The parking-lot task's edit tools: selection, snapping, rotate/duplicate/delete, and the pointer
// gestures that place cars, islands, lanes, the start and the goals (session.h).

#include "tasks/parking_lot/session.h"

#include "tasks/parking_lot/session_internal.h"

namespace apprentice::tasks::parking {

using namespace detail;

// ---- tools ----

const char* ParkingTask::ToolName(Tool t) {
  switch (t) {
    case Tool::kSelect: return "select";
    case Tool::kCar: return "car";
    case Tool::kIsland: return "island";
    case Tool::kLane: return "lane";
    case Tool::kStart: return "start";
    case Tool::kGoal: return "goal";
  }
  return "select";
}

std::optional<ParkingTask::Tool> ParkingTask::ParseTool(const std::string& name) {
  for (Tool t : {Tool::kSelect, Tool::kCar, Tool::kIsland, Tool::kLane, Tool::kStart, Tool::kGoal})
    if (name == ToolName(t)) return t;
  return std::nullopt;
}

void ParkingTask::SetTool(Tool t) {
  tool_ = t;
  if (t != Tool::kIsland) island_.clear();
}

pk::Vec2 ParkingTask::Snap(const pk::Vec2& p, const KeyInput& keys) const {
  if (keys.shift) return p;
  return {std::round(p.x() / kSnapMetres) * kSnapMetres, std::round(p.y() / kSnapMetres) * kSnapMetres};
}

double ParkingTask::SnapAngle(double a, const KeyInput& keys) const {
  return keys.shift ? a : std::round(a / kSnapAngle) * kSnapAngle;
}

ParkingTask::Selection ParkingTask::HitTest(const pk::Vec2& p) const {
  const pk::Lot& lot = doc_.lot;
  // the small things first: goals and the start lie between the obstacles they are drawn over
  for (int g = 0; g < static_cast<int>(lot.goals.size()); ++g)
    if (pk::PointInPolygon(p, Footprint(lot.car, lot.goals[g].pose))) return {Selection::Kind::kGoal, g};
  if (pk::PointInPolygon(p, Footprint(lot.car, lot.start))) return {Selection::Kind::kStart, 0};
  for (int i = static_cast<int>(lot.obstacles.size()) - 1; i >= 0; --i)
    if (pk::PointInPolygon(p, lot.obstacles[i].Outline())) return {Selection::Kind::kObstacle, i};
  for (int i = 0; i < static_cast<int>(lot.lanes.size()); ++i)
    if (pk::PointSegmentDistance(p, lot.lanes[i].from, lot.lanes[i].to) < 0.8) return {Selection::Kind::kLane, i};
  return {};
}

pk::Vec2 ParkingTask::SelectionAnchor() const {
  const pk::Lot& lot = doc_.lot;
  switch (selection_.kind) {
    case Selection::Kind::kObstacle: {
      const pk::Obstacle& o = lot.obstacles[selection_.index];
      return o.shape == pk::Obstacle::Shape::kBox ? o.box.center : Centroid(o.polygon);
    }
    case Selection::Kind::kGoal: return lot.goals[selection_.index].pose.Position();
    case Selection::Kind::kStart: return lot.start.Position();
    case Selection::Kind::kLane: return (lot.lanes[selection_.index].from + lot.lanes[selection_.index].to) / 2;
    case Selection::Kind::kNone: break;
  }
  return pk::Vec2::Zero();
}

void ParkingTask::MoveSelectionTo(const pk::Vec2& p) {
  pk::Lot& lot = doc_.lot;
  const pk::Vec2 d = p - SelectionAnchor();
  switch (selection_.kind) {
    case Selection::Kind::kObstacle: {
      pk::Obstacle& o = lot.obstacles[selection_.index];
      if (o.shape == pk::Obstacle::Shape::kBox) o.box.center += d;
      else
        for (pk::Vec2& v : o.polygon) v += d;
      break;
    }
    case Selection::Kind::kGoal:
      lot.goals[selection_.index].pose.x = p.x(), lot.goals[selection_.index].pose.y = p.y();
      break;
    case Selection::Kind::kStart: lot.start.x = p.x(), lot.start.y = p.y(); break;
    case Selection::Kind::kLane:
      lot.lanes[selection_.index].from += d;
      lot.lanes[selection_.index].to += d;
      break;
    case Selection::Kind::kNone: break;
  }
}

std::optional<double> ParkingTask::SelectionHeading() const {
  const pk::Lot& lot = doc_.lot;
  switch (selection_.kind) {
    case Selection::Kind::kObstacle:
      if (lot.obstacles[selection_.index].shape == pk::Obstacle::Shape::kBox)
        return lot.obstacles[selection_.index].box.heading / kDeg;
      return std::nullopt;
    case Selection::Kind::kGoal: return lot.goals[selection_.index].pose.theta / kDeg;
    case Selection::Kind::kStart: return lot.start.theta / kDeg;
    case Selection::Kind::kLane: {
      const pk::Vec2 d = lot.lanes[selection_.index].to - lot.lanes[selection_.index].from;
      return std::atan2(d.y(), d.x()) / kDeg;
    }
    case Selection::Kind::kNone: break;
  }
  return std::nullopt;
}

Status ParkingTask::RotateSelection(double degrees) {
  if (selection_.kind == Selection::Kind::kNone) return Error{"nothing is selected: click an obstacle, a goal or the start"};
  Doc before = doc_;
  pk::Lot& lot = doc_.lot;
  const double a = degrees * kDeg;
  switch (selection_.kind) {
    case Selection::Kind::kObstacle: {
      pk::Obstacle& o = lot.obstacles[selection_.index];
      if (o.shape == pk::Obstacle::Shape::kBox) {
        o.box.heading = pk::WrapAngle(o.box.heading + a);
      } else {
        const pk::Vec2 c = Centroid(o.polygon);
        for (pk::Vec2& v : o.polygon) v = c + Rotate(v - c, a);
      }
      break;
    }
    case Selection::Kind::kGoal: lot.goals[selection_.index].pose.theta = pk::WrapAngle(lot.goals[selection_.index].pose.theta + a); break;
    case Selection::Kind::kStart: lot.start.theta = pk::WrapAngle(lot.start.theta + a); break;
    case Selection::Kind::kLane: {
      pk::Lane& l = lot.lanes[selection_.index];
      const pk::Vec2 c = (l.from + l.to) / 2;
      l.from = c + Rotate(l.from - c, a);
      l.to = c + Rotate(l.to - c, a);
      break;
    }
    case Selection::Kind::kNone: break;
  }
  Commit(std::move(before), "rotate", true, false);
  return Status::Ok();
}

Status ParkingTask::SetSelectionHeading(double degrees) {
  const std::optional<double> now = SelectionHeading();
  if (!now) return Error{"the selection has no heading (select a parked car, a goal, the start or a lane)"};
  // one undo step per slider gesture would need the gesture's start; a step per change is honest
  return RotateSelection(degrees - *now);
}

Status ParkingTask::DuplicateSelection() {
  if (selection_.kind != Selection::Kind::kObstacle && selection_.kind != Selection::Kind::kGoal &&
      selection_.kind != Selection::Kind::kLane)
    return Error{"select an obstacle, a goal or a lane to duplicate"};
  Doc before = doc_;
  pk::Lot& lot = doc_.lot;
  const pk::Vec2 shift(2.5, 0.0);  // beside the original, one parking pitch away
  if (selection_.kind == Selection::Kind::kObstacle) {
    pk::Obstacle o = lot.obstacles[selection_.index];
    if (o.shape == pk::Obstacle::Shape::kBox) o.box.center += shift;
    else
      for (pk::Vec2& v : o.polygon) v += shift;
    lot.obstacles.push_back(o);
    selection_.index = static_cast<int>(lot.obstacles.size()) - 1;
  } else if (selection_.kind == Selection::Kind::kGoal) {
    pk::GoalSpot g = lot.goals[selection_.index];
    g.pose.x += shift.x();
    g.name += "-copy";
    lot.goals.push_back(g);
    selection_.index = static_cast<int>(lot.goals.size()) - 1;
  } else {
    pk::Lane l = lot.lanes[selection_.index];
    l.from += pk::Vec2(0, 7), l.to += pk::Vec2(0, 7);
    lot.lanes.push_back(l);
    selection_.index = static_cast<int>(lot.lanes.size()) - 1;
  }
  Commit(std::move(before), "duplicate", true, false);
  return Status::Ok();
}

Status ParkingTask::DeleteSelection() {
  pk::Lot& lot = doc_.lot;
  switch (selection_.kind) {
    case Selection::Kind::kNone: return Error{"nothing is selected"};
    case Selection::Kind::kStart: return Error{"the start cannot be deleted (move it with the start tool)"};
    default: break;
  }
  Doc before = doc_;
  bool demos_changed = false;
  std::string label = "delete";
  if (selection_.kind == Selection::Kind::kObstacle) {
    lot.obstacles.erase(lot.obstacles.begin() + selection_.index);
    label = "delete obstacle";
  } else if (selection_.kind == Selection::Kind::kLane) {
    lot.lanes.erase(lot.lanes.begin() + selection_.index);
    label = "delete lane";
  } else {
    // a goal: its demonstrations go with it, and the later goals' demonstrations are renumbered
    const int g = selection_.index;
    lot.goals.erase(lot.goals.begin() + g);
    std::vector<pk::Demonstration> kept;
    for (pk::Demonstration d : doc_.demos) {
      if (d.goal == g) continue;
      if (d.goal > g) --d.goal;
      kept.push_back(std::move(d));
    }
    demos_changed = kept.size() != doc_.demos.size() || g < static_cast<int>(lot.goals.size());
    doc_.demos = std::move(kept);
    label = "delete goal";
  }
  selection_ = {};
  Commit(std::move(before), label, true, demos_changed);
  if (selected_demo_ >= static_cast<int>(doc_.demos.size())) selected_demo_ = static_cast<int>(doc_.demos.size()) - 1;
  return Status::Ok();
}

void ParkingTask::SetLaneTwoWay(bool two_way) {
  lane_two_way_ = two_way;
  if (selection_.kind == Selection::Kind::kLane && doc_.lot.lanes[selection_.index].two_way != two_way) {
    Doc before = doc_;
    doc_.lot.lanes[selection_.index].two_way = two_way;
    Commit(std::move(before), two_way ? "two-way lane" : "one-way lane", true, false);
  }
}

Status ParkingTask::CloseIsland() {
  if (island_.size() < 3)
    return Error{"an island needs at least 3 vertices (it has " + std::to_string(island_.size()) + "): click more"};
  if (!pk::IsSimplePolygon(island_)) return Error{"the island's edges cross: undo a vertex (Backspace) or start again (Escape)"};
  Doc before = doc_;
  pk::Obstacle o;
  o.kind = "island";
  o.shape = pk::Obstacle::Shape::kPolygon;
  o.polygon = island_;
  doc_.lot.obstacles.push_back(std::move(o));
  island_.clear();
  selection_ = {Selection::Kind::kObstacle, static_cast<int>(doc_.lot.obstacles.size()) - 1};
  Commit(std::move(before), "add island", true, false);
  return Status::Ok();
}

void ParkingTask::PointerDown(engine::Vec2 pv, const KeyInput& keys) {
  if (driving()) return;
  const pk::Vec2 p = P(pv);
  const pk::Vec2 s = Snap(p, keys);
  gesture_before_.reset();
  gesture_moved_ = false;
  gesture_start_ = s;
  gesture_now_ = s;
  switch (tool_) {
    case Tool::kSelect: {
      selection_ = HitTest(p);
      if (selection_.kind != Selection::Kind::kNone) {
        gesture_before_ = doc_;
        gesture_label_ = "move";
        gesture_offset_ = SelectionAnchor() - p;
      }
      break;
    }
    case Tool::kCar: {
      gesture_before_ = doc_;
      pk::Obstacle o;
      o.kind = "car";
      o.box = {s, kPi / 2, 4.8, 2.0};  // the shipped lots' parked cars: 4.8 × 2.0 m, nose north
      doc_.lot.obstacles.push_back(o);
      selection_ = {Selection::Kind::kObstacle, static_cast<int>(doc_.lot.obstacles.size()) - 1};
      gesture_label_ = "add parked car";
      gesture_offset_ = pk::Vec2::Zero();
      gesture_moved_ = true;
      Changed();
      break;
    }
    case Tool::kIsland: island_.push_back(s); break;
    case Tool::kLane: gesture_label_ = "add lane"; break;
    case Tool::kStart:
      gesture_before_ = doc_;
      gesture_label_ = "move the start";
      doc_.lot.start.x = s.x(), doc_.lot.start.y = s.y();
      selection_ = {Selection::Kind::kStart, 0};
      gesture_moved_ = true;
      Changed();
      break;
    case Tool::kGoal: {
      gesture_before_ = doc_;
      const Selection hit = HitTest(p);
      if (hit.kind == Selection::Kind::kGoal) {
        gesture_goal_ = hit.index;
        gesture_label_ = "move goal";
      } else {
        pk::GoalSpot g;
        g.name = "spot-" + std::to_string(doc_.lot.goals.size() + 1);
        g.pose = {s.x(), s.y(), kPi / 2};
        doc_.lot.goals.push_back(g);
        gesture_goal_ = static_cast<int>(doc_.lot.goals.size()) - 1;
        gesture_label_ = "add goal";
      }
      doc_.lot.goals[gesture_goal_].pose.x = s.x(), doc_.lot.goals[gesture_goal_].pose.y = s.y();
      selection_ = {Selection::Kind::kGoal, gesture_goal_};
      gesture_moved_ = true;
      Changed();
      break;
    }
  }
}

void ParkingTask::PointerDrag(engine::Vec2 pv, const KeyInput& keys) {
  if (driving()) return;
  const pk::Vec2 p = P(pv);
  gesture_now_ = Snap(p, keys);
  switch (tool_) {
    case Tool::kSelect:
    case Tool::kCar:
      if (gesture_before_ && selection_.kind != Selection::Kind::kNone) {
        const pk::Vec2 target = Snap(p + gesture_offset_, keys);
        if ((target - SelectionAnchor()).norm() > 1e-9) {
          MoveSelectionTo(target);
          gesture_moved_ = true;
          Changed();
        }
      }
      break;
    case Tool::kStart:
    case Tool::kGoal: {
      // the drag sets the heading: from the press point towards the pointer
      const pk::Vec2 d = p - gesture_start_;
      if (d.norm() < 0.5) break;
      const double a = SnapAngle(std::atan2(d.y(), d.x()), keys);
      if (tool_ == Tool::kStart) doc_.lot.start.theta = pk::WrapAngle(a);
      else if (gesture_goal_ >= 0 && gesture_goal_ < static_cast<int>(doc_.lot.goals.size()))
        doc_.lot.goals[gesture_goal_].pose.theta = pk::WrapAngle(a);
      Changed();
      break;
    }
    default: break;
  }
}

void ParkingTask::PointerUp(engine::Vec2 pv, const KeyInput& keys) {
  if (driving()) return;
  const pk::Vec2 p = Snap(P(pv), keys);
  if (tool_ == Tool::kLane) {
    if ((p - gesture_start_).norm() >= 1.0) {
      Doc before = doc_;
      pk::Lane l;
      l.from = gesture_start_;
      l.to = p;
      l.width = 6.0;
      l.two_way = lane_two_way_;
      doc_.lot.lanes.push_back(l);
      selection_ = {Selection::Kind::kLane, static_cast<int>(doc_.lot.lanes.size()) - 1};
      Commit(std::move(before), "add lane", true, false);
    } else {
      Say("drag from the lane's start to its end (one-way lanes drive from → to)");
    }
    gesture_start_ = gesture_now_ = p;
    return;
  }
  if (gesture_before_ && gesture_moved_) {
    Doc before = std::move(*gesture_before_);
    // the live edits already bumped the version; Commit records the step and a new lot id
    Commit(std::move(before), gesture_label_, true, false);
  }
  gesture_before_.reset();
  gesture_goal_ = -1;
}

}  // namespace apprentice::tasks::parking

// ---- edits without a pointer (Task::ApplyEdit) ----

namespace apprentice::tasks::parking {

namespace {

// splitmix64: the seeded places an edit tries, in [0, 1)
double Unit(uint64_t seed, uint64_t k) {
  uint64_t z = seed * 0x9e3779b97f4a7c15ull + k * 0xbf58476d1ce4e5b9ull + 0x94d049bb133111ebull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
}

}  // namespace

std::vector<std::string> ParkingTask::EditKinds() const {
  return {"add-parked-car", "move-start", "add-goal", "choose-style", "delete-demonstration"};
}

Status ParkingTask::ApplyEdit(const std::string& kind, uint64_t seed) {
  if (driving()) return Error{"finish the drive first (Enter keeps it, Escape cancels)"};
  if (kind == "choose-style") return ChooseStyle(pk::StyleNames()[seed % pk::StyleNames().size()]);
  if (kind == "delete-demonstration") {
    if (doc_.demos.empty()) return Error{"delete-demonstration: the lot has no demonstrations"};
    return DeleteDemo(static_cast<int>(seed % doc_.demos.size()));
  }
  const auto known = EditKinds();
  if (std::find(known.begin(), known.end(), kind) == known.end())
    return Error{"no parking-lot edit \"" + kind + "\" (add-parked-car, move-start, add-goal, choose-style, delete-demonstration)"};
  if (doc_.lot.boundary.size() < 3) return Error{kind + ": the lot has no boundary"};
  // the seeded places, snapped as the tools snap, until one keeps the lot valid (what a person
  // placing it would do: the tools let an invalid lot be drawn, but an edit to test should not)
  const auto [lo, hi] = doc_.lot.Bounds();
  for (uint64_t k = 0; k < 64; ++k) {
    const pk::Vec2 p(lo.x() + Unit(seed, 2 * k) * (hi.x() - lo.x()), lo.y() + Unit(seed, 2 * k + 1) * (hi.y() - lo.y()));
    const pk::Vec2 s = Snap(p, {});
    pk::Lot lot = doc_.lot;
    std::string label;
    if (kind == "add-parked-car") {
      pk::Obstacle o;
      o.kind = "car";
      o.box = {s, kPi / 2, 4.8, 2.0};  // as the car tool places it
      lot.obstacles.push_back(o);
      label = "add parked car";
    } else if (kind == "move-start") {
      if ((s - lot.start.Position()).norm() < kSnapMetres) continue;
      lot.start.x = s.x(), lot.start.y = s.y();
      label = "move the start";
    } else {
      pk::GoalSpot g;
      g.name = "spot-" + std::to_string(lot.goals.size() + 1);
      g.pose = {s.x(), s.y(), kPi / 2};
      lot.goals.push_back(g);
      label = "add goal";
    }
    if (!lot.Validate()) continue;
    Doc before = doc_;
    doc_.lot = std::move(lot);
    selection_ = {};
    Commit(std::move(before), label, true, false);
    return Status::Ok();
  }
  return Error{kind + ": no place in the lot keeps it valid"};
}

}  // namespace apprentice::tasks::parking
