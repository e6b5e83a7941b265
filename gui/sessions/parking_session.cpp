// The parking-lot session (parking_session.h): the lot + demonstrations document with whole-
// snapshot undo, the edit tools, driving the Box2D car from the keys at its fixed physics step,
// replay, learning runs whose planned behaviours are published from the learner thread, and the
// learned cost planned in another lot on a background thread (Abbeel, Dolgov, Ng & Thrun 2008:
// learn the cost in one lot, plan with it in another).

#include "gui/sessions/parking_session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "gui/platform/keys.h"
#include "engine/learners/mmp.h"
#include "gui/task_registry.h"
#include "tasks/parking_lot/hybrid_astar.h"
#include "tasks/parking_lot/lot_draw.h"

namespace apprentice::gui {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kSnapMetres = 0.5;
constexpr double kSnapAngle = 15.0 * kDeg;
constexpr double kSampleRate = 10.0;  // Hz, as the shipped demonstrations

engine::Vec2 V(const pk::Vec2& p) { return {static_cast<float>(p.x()), static_cast<float>(p.y())}; }
pk::Vec2 P(engine::Vec2 v) { return {v.x, v.y}; }

std::string Fixed(double v, int digits = 1) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::vector<pk::Vec2> Footprint(const pk::CarShape& car, const pk::Pose& pose) {
  const auto c = car.FootprintAt(pose).Corners();
  return {c.begin(), c.end()};
}

pk::Vec2 Centroid(const std::vector<pk::Vec2>& pts) {
  pk::Vec2 c = pk::Vec2::Zero();
  for (const pk::Vec2& p : pts) c += p;
  return pts.empty() ? c : pk::Vec2(c / static_cast<double>(pts.size()));
}

pk::Vec2 Rotate(const pk::Vec2& v, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// the reverse share of a behaviour's paths: reverse length / length, over every goal
double ReverseShare(const Eigen::VectorXd& mu) {
  return mu.size() > pk::kReverseLength && mu[pk::kLength] > 0 ? mu[pk::kReverseLength] / mu[pk::kLength] : 0.0;
}

engine::Json FeaturesJson(const Eigen::VectorXd& phi) {
  engine::Json j = engine::Json::object();
  const auto& names = pk::FeatureNames();
  for (int k = 0; k < phi.size() && k < static_cast<int>(names.size()); ++k) j[names[k]] = phi[k];
  return j;
}

bool SameVector(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() && (a.size() == 0 || (a.array() == b.array()).all());
}

}  // namespace

// ---- the published store ----

ParkingBehaviourPtr FindRecordBehaviour(const std::vector<ParkingBehaviourPtr>& behaviours,
                                        const learners::IterationRecord& record, const Eigen::VectorXd& mu_demo) {
  if (record.mu.size() == 0) return ClosestBehaviour(behaviours, mu_demo);
  ParkingBehaviourPtr by_mu;
  for (const ParkingBehaviourPtr& b : behaviours) {
    if (!SameVector(b->planned.mu, record.mu)) continue;
    if (SameVector(b->weights, record.weights)) return b;
    if (!by_mu) by_mu = b;  // π(0): the record's w is zero, the random cost has none
  }
  return by_mu;
}

ParkingBehaviourPtr ClosestBehaviour(const std::vector<ParkingBehaviourPtr>& behaviours, const Eigen::VectorXd& mu_demo) {
  ParkingBehaviourPtr best;
  double best_d = 0.0;
  for (const ParkingBehaviourPtr& b : behaviours) {
    if (b->kind == ParkingBehaviour::Kind::kLossAugmented) continue;  // plans to leave the demonstration
    if (b->kind == ParkingBehaviour::Kind::kRandom && behaviours.size() > 1) continue;
    if (b->planned.mu.size() != mu_demo.size()) continue;
    const double d = (b->planned.mu - mu_demo).norm();
    if (!best || d < best_d) best = b, best_d = d;
  }
  return best;
}

void PublishingPlanner::PublishLast(ParkingBehaviour::Kind kind, const Eigen::VectorXd& w) const {
  // the learner thread, right after the inner planner appended: the only reader of Behaviours()
  const auto& all = inner_->Behaviours();
  if (all.empty()) return;
  auto b = std::make_shared<ParkingBehaviour>();
  b->kind = kind;
  b->weights = w;
  b->planned = all.back();
  data_->Publish(std::move(b));
}

Result<learners::BestResponse> PublishingPlanner::Solve(const Eigen::VectorXd& w, std::stop_token stop) {
  const size_t before = inner_->Behaviours().size();
  Result<learners::BestResponse> r = inner_->Solve(w, stop);
  if (r && inner_->Behaviours().size() > before) PublishLast(ParkingBehaviour::Kind::kSolve, w);
  return r;
}

Result<learners::BestResponse> PublishingPlanner::SolveLossAugmented(const Eigen::VectorXd& w,
                                                                     const Eigen::VectorXd& state_loss,
                                                                     std::stop_token stop) {
  const size_t before = inner_->Behaviours().size();
  Result<learners::BestResponse> r = inner_->SolveLossAugmented(w, state_loss, stop);
  if (r && inner_->Behaviours().size() > before) PublishLast(ParkingBehaviour::Kind::kLossAugmented, w);
  return r;
}

engine::Policy PublishingPlanner::RandomBehaviour(uint64_t seed) const {
  const size_t before = inner_->Behaviours().size();
  engine::Policy p = inner_->RandomBehaviour(seed);
  if (inner_->Behaviours().size() > before) PublishLast(ParkingBehaviour::Kind::kRandom, Eigen::VectorXd());
  return p;
}

pk::PlannerOptions ParkingLearnOptions() {
  // the style experiment's learn_planner (tasks/parking_lot/README.md "Hybrid A*"): hybrid A*,
  // 5000 expansions and up to 3 more without any path, no clock, so a run is reproducible
  return pk::PlannerOptions{};
}

// ---- the session ----

ParkingSession::ParkingSession() {
  if (Status s = OpenPreset("training"); !s) Say(s.error().message, true);
}

ParkingSession::~ParkingSession() {
  if (plan_future_.valid()) plan_future_.wait();  // the planning thread refers to nothing of ours, but finish it
}

std::vector<TaskPreset> ParkingSession::Presets() const {
  return {{"training", "Training lot"},         {"training-2", "Training lot 2"},
          {"test-aisle", "Test lot: aisle"},    {"test-angled", "Test lot: angled"},
          {"test-behind", "Test lot: behind"}};
}

void ParkingSession::ReplaceDocument(Doc doc) {
  CancelDrive();
  doc.lot_id = next_id_++;
  doc.demos_id = next_id_++;
  doc_ = std::move(doc);
  saved_lot_id_ = doc_.lot_id;
  saved_demos_id_ = doc_.demos_id;
  undo_.clear();
  redo_.clear();
  selection_ = {};
  island_.clear();
  selected_demo_ = doc_.demos.empty() ? -1 : 0;
  replay_t_ = 0.0;
  playing_ = false;
  Changed();
}

Status ParkingSession::OpenPreset(const std::string& id) {
  bool known = false;
  for (const TaskPreset& p : Presets()) known = known || p.id == id;
  if (!known) {
    std::string ids;
    for (const TaskPreset& p : Presets()) ids += (ids.empty() ? "" : ", ") + p.id;
    return Error{"no parking-lot preset \"" + id + "\" (" + ids + ")"};
  }
  Result<pk::Lot> lot = pk::LoadLot(AssetPath("parking_lot/" + id + ".json"));
  if (!lot) return lot.error();
  Doc doc;
  doc.lot = std::move(*lot);
  // a chosen style follows the user to the other training lot; test lots start without demos
  std::vector<pk::Demonstration> demos;
  if (!style_.empty() && LoadStyleDemos(style_, &demos, doc.lot)) {
    doc.demos = std::move(demos);
    doc.demos_label = style_ + " demonstrations";
  }
  ReplaceDocument(std::move(doc));
  path_.clear();
  demos_path_.clear();
  Say("opened the preset " + id);
  return Status::Ok();
}

Status ParkingSession::Open(const std::string& path) {
  Result<pk::Lot> lot = pk::LoadLot(path);
  if (!lot) return lot.error();
  Doc doc;
  doc.lot = std::move(*lot);
  ReplaceDocument(std::move(doc));
  path_ = path;
  demos_path_.clear();
  Say("opened " + path);
  return Status::Ok();
}

Status ParkingSession::Save(const std::string& path) {
  if (Status s = pk::SaveLot(path, doc_.lot); !s) return s;  // validates, then writes atomically
  path_ = path;
  saved_lot_id_ = doc_.lot_id;
  Say("saved the lot to " + path);
  return Status::Ok();
}

Status ParkingSession::OpenDemonstrations(const std::string& path) {
  Result<std::vector<pk::Demonstration>> demos = pk::LoadDemonstrations(path, doc_.lot);
  if (!demos) return demos.error();  // the document stays as it was
  Doc before = doc_;
  doc_.demos = std::move(*demos);
  doc_.demos_label = std::to_string(doc_.demos.size()) + " from " + std::filesystem::path(path).filename().string();
  Commit(std::move(before), "open demonstrations", false, true);
  demos_path_ = path;
  saved_demos_id_ = doc_.demos_id;
  selected_demo_ = doc_.demos.empty() ? -1 : 0;
  return Status::Ok();
}

Status ParkingSession::SaveDemonstrations(const std::string& path) {
  if (doc_.demos.empty()) return Error{"no demonstrations to save: drive one (Demos tab) or load a style"};
  if (Status s = pk::SaveDemonstrations(path, doc_.lot.name, doc_.demos); !s) return s;
  demos_path_ = path;
  saved_demos_id_ = doc_.demos_id;
  Say("saved " + std::to_string(doc_.demos.size()) + " demonstration(s) to " + path);
  return Status::Ok();
}

void ParkingSession::Commit(Doc before, std::string label, bool lot_changed, bool demos_changed) {
  if (lot_changed) doc_.lot_id = next_id_++;
  if (demos_changed) doc_.demos_id = next_id_++;
  Say(label);  // the status names the last edit (the actions that say more overwrite it)
  undo_.push_back({std::move(before), std::move(label)});
  if (undo_.size() > 200) undo_.erase(undo_.begin());
  redo_.clear();
  Changed();
}

bool ParkingSession::Undo() {
  if (undo_.empty() || driving()) return false;
  gesture_before_.reset();  // Ctrl+Z in the middle of a drag: the drag's release must not commit
  Snapshot s = std::move(undo_.back());
  undo_.pop_back();
  redo_.push_back({std::move(doc_), s.label});
  doc_ = std::move(s.doc);
  selection_ = {};
  if (selected_demo_ >= static_cast<int>(doc_.demos.size())) selected_demo_ = static_cast<int>(doc_.demos.size()) - 1;
  Changed();
  Say("undid " + s.label);
  return true;
}

bool ParkingSession::Redo() {
  if (redo_.empty() || driving()) return false;
  gesture_before_.reset();
  Snapshot s = std::move(redo_.back());
  redo_.pop_back();
  undo_.push_back({std::move(doc_), s.label});
  doc_ = std::move(s.doc);
  selection_ = {};
  if (selected_demo_ >= static_cast<int>(doc_.demos.size())) selected_demo_ = static_cast<int>(doc_.demos.size()) - 1;
  Changed();
  Say("redid " + s.label);
  return true;
}

const Status& ParkingSession::Validity() const {
  if (validity_version_ != version_) {
    validity_ = doc_.lot.Validate();
    validity_version_ = version_;
  }
  return validity_;
}

std::array<engine::Vec2, 2> ParkingSession::Bounds() const {
  if (doc_.lot.boundary.size() < 3) return {engine::Vec2{0, 0}, engine::Vec2{40, 30}};
  const auto b = doc_.lot.Bounds();
  return {V(b[0]), V(b[1])};
}

// ---- features ----

const pk::FeatureMap& ParkingSession::Features() const {
  if (!features_ || features_version_ != doc_.lot_id) {
    features_.reset();
    field_ = std::make_unique<pk::DistanceField>(doc_.lot, 0.2);
    features_ = std::make_unique<pk::FeatureMap>(doc_.lot, *field_);
    features_version_ = doc_.lot_id;
    demo_features_.clear();
  }
  return *features_;
}

Eigen::VectorXd ParkingSession::PathFeatures(const pk::Path& path) const {
  if (doc_.lot.boundary.size() < 3) return Eigen::VectorXd::Zero(pk::kNumFeatures);
  return Features().Compute(path);
}

Eigen::VectorXd ParkingSession::DemoFeatures(int i) const {
  if (i < 0 || i >= static_cast<int>(doc_.demos.size())) return {};
  if (doc_.lot.boundary.size() < 3) return Eigen::VectorXd::Zero(pk::kNumFeatures);
  const pk::FeatureMap& map = Features();
  // cleared with the map (a lot edit); a demonstrations edit changes demos_id
  if (demo_features_.size() != doc_.demos.size() || demo_features_id_ != doc_.demos_id) {
    demo_features_.clear();
    for (const pk::Demonstration& d : doc_.demos) demo_features_.push_back(map.Compute(d.ToPath()));
    demo_features_id_ = doc_.demos_id;
  }
  return demo_features_[static_cast<size_t>(i)];
}

Eigen::VectorXd ParkingSession::DemoMean() const {
  if (doc_.demos.empty() || doc_.lot.boundary.size() < 3) return {};
  return pk::DemonstrationFeatures(Features(), doc_.demos);
}

// ---- styles ----

Status ParkingSession::LoadStyleDemos(const std::string& style, std::vector<pk::Demonstration>* out,
                                      const pk::Lot& lot) const {
  if (std::find(pk::StyleNames().begin(), pk::StyleNames().end(), style) == pk::StyleNames().end())
    return Error{"no style \"" + style + "\" (nice, sloppy, reverse)"};
  std::string file;
  if (lot.name == "training") file = "demos-" + style + ".json";
  else if (lot.name == "training-2") file = "demos-" + style + "-training-2.json";
  else
    return Error{"the " + style + " demonstrations ship for the training lots only (training, training-2); \"" +
                 lot.name + "\" has none: drive one here (Demos tab) or open a training lot"};
  Result<std::vector<pk::Demonstration>> demos = pk::LoadDemonstrations(AssetPath("parking_lot/" + file), lot);
  if (!demos) return demos.error();
  *out = std::move(*demos);
  return Status::Ok();
}

Status ParkingSession::ChooseStyle(const std::string& style) {
  if (driving()) return Error{"finish the drive first (Enter keeps it, Escape cancels)"};
  std::vector<pk::Demonstration> demos;
  if (Status s = LoadStyleDemos(style, &demos, doc_.lot); !s) return s;
  Doc before = doc_;
  doc_.demos = std::move(demos);
  doc_.demos_label = style + " demonstrations";
  style_ = style;
  Commit(std::move(before), style + " demonstrations", false, true);
  selected_demo_ = 0;
  replay_t_ = 0.0;
  Say("loaded the shipped " + style + " demonstrations (" + std::to_string(doc_.demos.size()) + ")");
  return Status::Ok();
}

void ParkingSession::SelectDemo(int i) {
  selected_demo_ = i >= 0 && i < static_cast<int>(doc_.demos.size()) ? i : -1;
  replay_t_ = 0.0;
  playing_ = false;
}

Status ParkingSession::DeleteDemo(int i) {
  if (i < 0 || i >= static_cast<int>(doc_.demos.size()))
    return Error{"no demonstration " + std::to_string(i + 1) + " (1.." + std::to_string(doc_.demos.size()) + ")"};
  Doc before = doc_;
  doc_.demos.erase(doc_.demos.begin() + i);
  doc_.demos_label = std::to_string(doc_.demos.size()) + " demonstration(s)";
  Commit(std::move(before), "delete demonstration " + std::to_string(i + 1), false, true);
  if (selected_demo_ >= static_cast<int>(doc_.demos.size())) selected_demo_ = static_cast<int>(doc_.demos.size()) - 1;
  return Status::Ok();
}

// ---- tools ----

const char* ParkingSession::ToolName(Tool t) {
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

std::optional<ParkingSession::Tool> ParkingSession::ParseTool(const std::string& name) {
  for (Tool t : {Tool::kSelect, Tool::kCar, Tool::kIsland, Tool::kLane, Tool::kStart, Tool::kGoal})
    if (name == ToolName(t)) return t;
  return std::nullopt;
}

void ParkingSession::SetTool(Tool t) {
  tool_ = t;
  if (t != Tool::kIsland) island_.clear();
}

pk::Vec2 ParkingSession::Snap(const pk::Vec2& p, const KeyInput& keys) const {
  if (keys.shift) return p;
  return {std::round(p.x() / kSnapMetres) * kSnapMetres, std::round(p.y() / kSnapMetres) * kSnapMetres};
}

double ParkingSession::SnapAngle(double a, const KeyInput& keys) const {
  return keys.shift ? a : std::round(a / kSnapAngle) * kSnapAngle;
}

ParkingSession::Selection ParkingSession::HitTest(const pk::Vec2& p) const {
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

pk::Vec2 ParkingSession::SelectionAnchor() const {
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

void ParkingSession::MoveSelectionTo(const pk::Vec2& p) {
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

std::optional<double> ParkingSession::SelectionHeading() const {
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

Status ParkingSession::RotateSelection(double degrees) {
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

Status ParkingSession::SetSelectionHeading(double degrees) {
  const std::optional<double> now = SelectionHeading();
  if (!now) return Error{"the selection has no heading (select a parked car, a goal, the start or a lane)"};
  // one undo step per slider gesture would need the gesture's start; a step per change is honest
  return RotateSelection(degrees - *now);
}

Status ParkingSession::DuplicateSelection() {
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

Status ParkingSession::DeleteSelection() {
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

void ParkingSession::SetLaneTwoWay(bool two_way) {
  lane_two_way_ = two_way;
  if (selection_.kind == Selection::Kind::kLane && doc_.lot.lanes[selection_.index].two_way != two_way) {
    Doc before = doc_;
    doc_.lot.lanes[selection_.index].two_way = two_way;
    Commit(std::move(before), two_way ? "two-way lane" : "one-way lane", true, false);
  }
}

Status ParkingSession::CloseIsland() {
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

void ParkingSession::PointerDown(engine::Vec2 pv, const KeyInput& keys) {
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

void ParkingSession::PointerDrag(engine::Vec2 pv, const KeyInput& keys) {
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

void ParkingSession::PointerUp(engine::Vec2 pv, const KeyInput& keys) {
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

// ---- keys and driving ----

void ParkingSession::Keys(const KeyInput& keys, double dt) {
  (void)dt;  // Tick steps the physics; Keys only takes the keys
  held_ = keys;
  if (driving()) {
    if (keys.Pressed('R')) ToggleReverse();
    if (keys.Pressed(keys::kEnter) || keys.Pressed(keys::kKeypadEnter)) {
      if (Status s = EndDrive(); !s) Say(s.error().message, true);
    }
    if (keys.Pressed(keys::kEscape)) {
      CancelDrive();
      Say("drive cancelled");
    }
    return;
  }
  static const std::pair<int, Tool> kToolKeys[] = {{'V', Tool::kSelect}, {'C', Tool::kCar},   {'I', Tool::kIsland},
                                                   {'N', Tool::kLane},   {'T', Tool::kStart}, {'G', Tool::kGoal}};
  for (const auto& [key, t] : kToolKeys)
    if (keys.Pressed(key)) SetTool(t);
  if (keys.Pressed('Q') || keys.Pressed('E')) {
    if (Status s = RotateSelection(keys.Pressed('Q') ? 15.0 : -15.0); !s) Say(s.error().message, true);
  }
  if (keys.Pressed(keys::kDelete)) {
    if (Status s = DeleteSelection(); !s) Say(s.error().message, true);
  }
  if (tool_ == Tool::kIsland) {
    if (keys.Pressed(keys::kEnter) || keys.Pressed(keys::kKeypadEnter)) {
      if (Status s = CloseIsland(); !s) Say(s.error().message, true);
    }
    if (keys.Pressed(keys::kBackspace) && !island_.empty()) island_.pop_back();
    if (keys.Pressed(keys::kEscape)) island_.clear();
  } else if (keys.Pressed(keys::kEscape)) {
    selection_ = {};
  }
  if (keys.Pressed(keys::kSpace) && selected_demo_ >= 0) SetPlaying(!playing_);
}

Status ParkingSession::BeginDrive() {
  if (driving()) return Error{"already driving: Enter ends the drive, Escape cancels it"};
  if (const Status& v = Validity(); !v) return Error{"fix the lot first: " + v.error().message};
  drive_ = std::make_unique<Drive>();
  drive_->sim = std::make_unique<pk::CarSim>(doc_.lot);
  drive_->demo.style = "driven";
  drive_->demo.rate = kSampleRate;
  playing_ = false;
  SampleDrive(false);
  Say("driving: ↑/W throttle, ↓/S brake, ←/→ or A/D steer, R reverse gear, Enter ends, Escape cancels");
  return Status::Ok();
}

void ParkingSession::SampleDrive(bool touched) {
  Drive& d = *drive_;
  pk::DemoSample s;
  s.t = d.sim->time();
  s.pose = d.sim->pose();
  s.speed = d.sim->speed();
  s.controls = d.controls;
  s.collision = touched;
  d.demo.samples.push_back(s);
  d.next_sample = static_cast<double>(d.demo.samples.size()) / kSampleRate;
}

void ParkingSession::ToggleReverse() {
  if (!drive_) return;
  drive_->controls.reverse = !drive_->controls.reverse;
}

void ParkingSession::Tick(double dt) {
  PollPlan();
  if (drive_ && !drive_->ended) {
    Drive& d = *drive_;
    // the keys set the controls; steering eases towards the held direction so a tap is not full lock
    const double target = (held_.left ? 1.0 : 0.0) - (held_.right ? 1.0 : 0.0);
    const double rate = 2.5;  // of full lock per second
    const double step = rate * std::min(dt, 0.1);
    d.controls.steer += std::clamp(target - d.controls.steer, -step, step);
    d.controls.throttle = held_.up ? 1.0 : 0.0;
    d.controls.brake = held_.down ? 1.0 : 0.0;
    // the physics runs at its fixed step whatever the frame rate (an accumulator, at most 0.25 s a frame)
    d.accumulator += std::min(dt, 0.25);
    while (d.accumulator >= d.sim->dt() - 1e-9) {  // the tolerance: 60 frames of 1/60 s are 60 steps
      d.sim->Step(d.controls);
      d.accumulator -= d.sim->dt();
      d.touched_since_sample = d.touched_since_sample || d.sim->touching();
      if (d.sim->time() + 1e-9 >= d.next_sample) {
        SampleDrive(d.touched_since_sample);
        d.touched_since_sample = false;
      }
    }
  }
  if (playing_ && !driving()) {
    replay_t_ += dt;
    if (replay_t_ >= ReplayLength()) {
      replay_t_ = ReplayLength();
      playing_ = false;
    }
  }
}

Eigen::VectorXd ParkingSession::DriveFeatures() const {
  if (!drive_) return Eigen::VectorXd::Zero(pk::kNumFeatures);
  return PathFeatures(drive_->demo.ToPath());
}

Status ParkingSession::EndDrive() {
  if (!drive_) return Error{"not driving: press \"Drive a demonstration\" first"};
  if (drive_->demo.samples.size() < 2) return Error{"drive a little first (hold ↑ or W)"};
  if (drive_->demo.Collided() || drive_->sim->ever_collided()) {
    drive_->ended = true;
    Say("the car touched something: keep the drive with the collision flagged, or discard it", true);
    return Status::Ok();
  }
  FinishDrive(true);
  return Status::Ok();
}

Status ParkingSession::KeepDrive() {
  if (!drive_) return Error{"not driving"};
  if (drive_->demo.samples.size() < 2) return Error{"drive a little first (hold ↑ or W)"};
  FinishDrive(true);
  return Status::Ok();
}

void ParkingSession::DiscardDrive() {
  if (!drive_) return;
  drive_.reset();
  Say("drive discarded");
}

void ParkingSession::CancelDrive() { drive_.reset(); }

void ParkingSession::FinishDrive(bool keep) {
  if (!keep || !drive_) return DiscardDrive();
  pk::Demonstration demo = std::move(drive_->demo);
  const bool flagged = demo.Collided() || drive_->sim->ever_collided();
  if (flagged && !demo.Collided()) demo.samples.back().collision = true;  // the contact fell between samples' flags
  drive_.reset();
  // its goal: the nearest spot to where the car stopped; reached when parked within 1 m and 20°
  const pk::Pose end = demo.samples.back().pose;
  double best = 1e300;
  for (int g = 0; g < static_cast<int>(doc_.lot.goals.size()); ++g) {
    const double d = (doc_.lot.goals[g].pose.Position() - end.Position()).norm();
    if (d < best) best = d, demo.goal = g;
  }
  if (!doc_.lot.goals.empty()) {
    const double dth = std::abs(pk::WrapAngle(end.theta - doc_.lot.goals[demo.goal].pose.theta));
    demo.reached_goal = best < 1.0 && (dth < 20 * kDeg || std::abs(dth - kPi) < 20 * kDeg);
  }
  Doc before = doc_;
  doc_.demos.push_back(std::move(demo));
  doc_.demos_label = std::to_string(doc_.demos.size()) + " demonstration(s)";
  Commit(std::move(before), "drive a demonstration", false, true);
  selected_demo_ = static_cast<int>(doc_.demos.size()) - 1;
  replay_t_ = 0.0;
  Say(flagged ? "drive kept with its collision flagged" : "drive kept");
}

// ---- replay ----

double ParkingSession::ReplayLength() const {
  if (selected_demo_ < 0 || selected_demo_ >= static_cast<int>(doc_.demos.size())) return 0.0;
  const auto& s = doc_.demos[selected_demo_].samples;
  return s.empty() ? 0.0 : s.back().t - s.front().t;
}

void ParkingSession::SetReplayTime(double t) { replay_t_ = std::clamp(t, 0.0, ReplayLength()); }

void ParkingSession::SetPlaying(bool on) {
  if (on && selected_demo_ < 0) on = false;
  if (on && replay_t_ >= ReplayLength()) replay_t_ = 0.0;
  playing_ = on;
}

// ---- drawing ----

namespace {

void Outline(const std::vector<pk::Vec2>& pts, uint32_t color, float width, engine::DrawList* out) {
  engine::Polyline l;
  for (const pk::Vec2& p : pts) l.points.push_back(V(p));
  l.color = color;
  l.width = width;
  l.closed = true;
  out->polylines.push_back(std::move(l));
}

// the replayed pose at time t (linear between samples, the heading the short way round)
pk::DemoSample SampleAt(const pk::Demonstration& d, double t) {
  const auto& s = d.samples;
  if (s.empty()) return {};
  const double at = s.front().t + t;
  if (at <= s.front().t) return s.front();
  for (size_t i = 1; i < s.size(); ++i) {
    if (s[i].t < at) continue;
    const double u = (at - s[i - 1].t) / std::max(1e-9, s[i].t - s[i - 1].t);
    pk::DemoSample r = s[i - 1];
    r.pose.x += u * (s[i].pose.x - r.pose.x);
    r.pose.y += u * (s[i].pose.y - r.pose.y);
    r.pose.theta += u * pk::WrapAngle(s[i].pose.theta - r.pose.theta);
    return r;
  }
  return s.back();
}

constexpr uint32_t kSelection = engine::PackRgba(255, 140, 0);
constexpr uint32_t kFaintPath = engine::PackRgba(90, 90, 110, 150);
constexpr uint32_t kLearnedCar = engine::PackRgba(130, 40, 170);
constexpr uint32_t kPlanCar = engine::PackRgba(0, 130, 120);

}  // namespace

void ParkingSession::Draw(engine::DrawList* out) {
  const pk::Lot& lot = doc_.lot;
  if (lot.boundary.size() >= 3) pk::DrawLot(lot, out);
  // the demonstrations: the selected one in the path colours (forward blue, reverse red, cusps
  // yellow), the others as faint lines so the lot stays readable
  for (int i = 0; i < static_cast<int>(doc_.demos.size()); ++i) {
    if (i == selected_demo_ || driving()) continue;
    engine::Polyline l;
    for (const pk::DemoSample& s : doc_.demos[i].samples) l.points.push_back(V(s.pose.Position()));
    l.color = kFaintPath;
    l.width = 2.0f;
    out->polylines.push_back(std::move(l));
  }
  if (!driving() && selected_demo_ >= 0 && selected_demo_ < static_cast<int>(doc_.demos.size())) {
    const pk::Demonstration& d = doc_.demos[selected_demo_];
    pk::DrawPath(d.ToPath(), out);
    const pk::DemoSample s = SampleAt(d, replay_t_);
    pk::DrawCar(lot.car, s.pose, s.collision ? engine::PackRgba(220, 40, 40) : engine::PackRgba(30, 100, 220), out,
                s.controls.steer);
  }
  // the learned plan in this lot
  if (learned_plan_ && learned_plan_->document_version == doc_.lot_id && learned_plan_->result) {
    for (const pk::PlanResult& plan : learned_plan_->result->plans) {
      pk::DrawPath(plan.path, out);
      if (!plan.path.empty()) pk::DrawCar(lot.car, plan.path.back().pose, kPlanCar, out);
    }
  }
  // the selection and the tool previews
  if (selection_.kind == Selection::Kind::kObstacle && selection_.index < static_cast<int>(lot.obstacles.size()))
    Outline(lot.obstacles[selection_.index].Outline(), kSelection, 3.0f, out);
  else if (selection_.kind == Selection::Kind::kGoal && selection_.index < static_cast<int>(lot.goals.size()))
    Outline(Footprint(lot.car, lot.goals[selection_.index].pose), kSelection, 3.0f, out);
  else if (selection_.kind == Selection::Kind::kStart)
    Outline(Footprint(lot.car, lot.start), kSelection, 3.0f, out);
  else if (selection_.kind == Selection::Kind::kLane && selection_.index < static_cast<int>(lot.lanes.size()))
    out->segments.push_back({V(lot.lanes[selection_.index].from), V(lot.lanes[selection_.index].to), kSelection, 4.0f});
  if (tool_ == Tool::kIsland && !island_.empty()) {
    engine::Polyline l;
    for (const pk::Vec2& p : island_) l.points.push_back(V(p));
    if (hover_) l.points.push_back(*hover_);
    l.color = kSelection;
    l.width = 2.5f;
    out->polylines.push_back(l);
    for (const pk::Vec2& p : island_) out->discs.push_back({V(p), 0.25f, kSelection});
  }
  if (tool_ == Tool::kLane && gesture_label_ == "add lane" && (gesture_now_ - gesture_start_).norm() > 0.5)
    out->segments.push_back({V(gesture_start_), V(gesture_now_), kSelection, 3.0f});
  // the car being driven, its trail, and a label over it (speed and gear)
  if (drive_) {
    pk::DrawPath(drive_->demo.ToPath(), out);
    const pk::Pose pose = drive_->sim->pose();
    pk::DrawCar(lot.car, pose, drive_->sim->touching() ? engine::PackRgba(220, 40, 40) : engine::PackRgba(30, 100, 220),
                out, drive_->controls.steer);
    // the HUD over the car: gear, speed, time, then the driven path's features a teacher reads
    const Eigen::VectorXd phi = DriveFeatures();
    const double length = phi[pk::kLength] * (doc_.lot.Bounds()[1] - doc_.lot.Bounds()[0]).sum();  // × L_ref
    const double reverse = phi[pk::kLength] > 0 ? 100.0 * phi[pk::kReverseLength] / phi[pk::kLength] : 0.0;
    double top = pose.y;  // just over the car's highest corner, whatever its heading
    for (const pk::Vec2& c : Footprint(lot.car, pose)) top = std::max(top, c.y());
    engine::Text t;
    t.anchor = {static_cast<float>(pose.x), static_cast<float>(top + 1.9)};
    t.text = std::string(drive_->controls.reverse ? "R" : "D") + "  " + Fixed(std::abs(drive_->sim->speed())) + " m/s  " +
             Fixed(drive_->sim->time()) + " s";
    t.color = engine::PackRgba(20, 20, 20);
    out->texts.push_back(t);
    t.anchor.y -= 1.15f;
    const long cusps = std::lround(phi[pk::kCusps] * 10.0);  // the feature counts cusps per 10
    t.text = Fixed(length) + " m · " + Fixed(reverse, 0) + " % reverse · " + std::to_string(cusps) + (cusps == 1 ? " cusp" : " cusps");
    t.size = 0.85f;
    out->texts.push_back(t);
  }
}

ParkingBehaviourPtr ParkingSession::RecordBehaviour(const LearnerRun& run, const learners::IterationRecord& record) const {
  auto data = std::static_pointer_cast<ParkingRunData>(run.task_data);
  if (!data) return nullptr;
  return FindRecordBehaviour(data->Snapshot(), record, data->mu_demo);
}

void ParkingSession::DrawLearned(const LearnerRun& run, const RecordPtr& record, engine::DrawList* out) {
  if (!record) return;
  ParkingBehaviourPtr b = RecordBehaviour(run, *record);
  if (!b) return;
  for (const pk::PlanResult& plan : b->planned.plans) {
    pk::DrawPath(plan.path, out);
    if (!plan.path.empty()) pk::DrawCar(doc_.lot.car, plan.path.back().pose, kLearnedCar, out);
  }
}

std::vector<LegendEntry> ParkingSession::Legend(bool learned) const {
  const pk::LotDrawStyle style;
  std::vector<LegendEntry> out = {{style.lane, "lane, one way"}, {style.goal, "goal spot"}};
  const bool selected = !driving() && selected_demo_ >= 0 && selected_demo_ < static_cast<int>(doc_.demos.size());
  const bool plan_here = learned_plan_ && learned_plan_->document_version == doc_.lot_id && learned_plan_->result;
  if (selected || driving() || learned || plan_here) {
    out.push_back({style.forward, "forward"});
    out.push_back({style.reverse, "reverse"});
    out.push_back({style.cusp, "cusp", true});
  }
  const bool others = !driving() && static_cast<int>(doc_.demos.size()) > (selected ? 1 : 0);
  if (others) out.push_back({kFaintPath, selected ? "other demonstrations" : "demonstrations"});
  if (learned) out.push_back({kLearnedCar, "plan at the timeline's iteration", true});
  if (plan_here) out.push_back({kPlanCar, "planned here, learned cost", true});
  return out;
}

std::string ParkingSession::Caption() const {
  std::string c = doc_.lot.name;
  if (doc_.lot.boundary.size() >= 3) {
    const auto b = doc_.lot.Bounds();
    c += " · " + Fixed(b[1].x() - b[0].x(), 0) + "×" + Fixed(b[1].y() - b[0].y(), 0) + " m";
  }
  c += " · " + (doc_.demos.empty() ? std::string("no demonstrations") : doc_.demos_label);
  if (driving()) c += " · driving";
  if (planning()) c += " · planning…";
  if (learned_plan_ && learned_plan_->document_version == doc_.lot_id && learned_plan_->result)
    c += " · planned with the learned " + learned_plan_->style + " cost";
  return c;
}

std::string ParkingSession::StatusText() const {
  if (const Status& v = Validity(); !v) return "invalid lot: " + v.error().message;
  if (driving()) return message_;
  std::string s = std::string("tool: ") + ToolName(tool_);
  if (hover_) s += " · (" + Fixed(hover_->x) + ", " + Fixed(hover_->y) + ") m";
  if (!message_.empty()) s += " · " + message_;
  return s;
}

std::vector<std::pair<std::string, std::string>> ParkingSession::KeyHelp() const {
  return {{"↑ / W, ↓ / S", "throttle, brake (driving)"},
          {"← → / A D", "steer (driving)"},
          {"R", "reverse gear on / off (driving)"},
          {"Enter, Esc", "end the drive, cancel it; close an island"},
          {"V C I N T G", "tools: select, car, island, lane, start, goal"},
          {"Q / E", "rotate the selection by 15°"},
          {"Delete", "delete the selection"},
          {"Shift", "no snapping (0.5 m, 15°)"},
          {"Space", "play / pause the replay"}};
}

// ---- learning ----

std::vector<learners::LearnerInfo> ParkingSession::Learners() const {
  // The Abbeel & Ng learners work on any learners::Planner. MWAL assumes features where more is
  // better (w ≥ 0); every parking feature is a cost, so CostFromReward would turn each of its w
  // into the length-only cost: left out. MaxEnt needs a tabular MDP. The registry marks MMP
  // tabular (its per-cell loss); here it is built on the parking planner's path-level loss.
  std::vector<learners::LearnerInfo> out;
  const learners::LearnerInfo* mmp = nullptr;
  for (const learners::LearnerInfo& info : learners::Learners()) {
    if (info.id == "mmp") mmp = &info;
    if (info.needs_tabular || info.id == "mwal") continue;
    out.push_back(info);
  }
  std::stable_partition(out.begin(), out.end(), [](const learners::LearnerInfo& i) { return i.id == "projection"; });
  if (mmp) {
    learners::LearnerInfo m = *mmp;
    m.needs_tabular = false;
    m.description = "Subgradient descent on the structured hinge: plan with a loss for driving off the demonstrated path, step w towards μ_E.";
    for (learners::ParamSpec& p : m.params)
      if (p.name == "rate") p.default_value = 1.0;  // the style experiment's α_t = 1/√t
    learners::ParamSpec loss;
    loss.name = "loss";
    loss.label = "loss ℓ";
    loss.kind = learners::ParamKind::kDouble;
    loss.default_value = 0.1;
    loss.min = 0.0;
    loss.max = 10.0;
    loss.tooltip = "Loss per normalised metre driven farther than 1.5 m from the demonstration of that goal.";
    m.params.push_back(loss);
    out.push_back(std::move(m));
  }
  return out;
}

std::shared_ptr<const pk::LotPlanner> ParkingSession::LotPlannerNow() {
  // the distance field and the collision checker take a moment: one per lot, kept while the lot is
  if (!lot_planner_ || lot_planner_id_ != doc_.lot_id) {
    auto planner = std::make_shared<const pk::LotPlanner>(doc_.lot);
    // GoalDistance is the planner's only lazily filled cache: filling it here leaves nothing for
    // two runs on this lot (Compare beside the current run) to race on, and hybrid A* sets no
    // process-wide state, so concurrent Plan calls are then safe
    for (int g = 0; g < static_cast<int>(doc_.lot.goals.size()); ++g) (void)planner->GoalDistance(g);
    lot_planner_ = std::move(planner);
    lot_planner_id_ = doc_.lot_id;
  }
  return lot_planner_;
}

Result<BuiltRun> ParkingSession::BuildRun(const learners::LearnerInfo& info, const learners::ParamValues& params) {
  if (driving()) return Error{"finish the drive first (Enter keeps it, Escape cancels it)"};
  if (const Status& v = Validity(); !v) return Error{"the lot is not valid: " + v.error().message};
  if (doc_.demos.empty()) return Error{"no demonstrations to learn from: drive one (Demos tab) or load a style"};
  if (Status s = learners::CheckParams(info, params); !s) return s.error();
  auto data = std::make_shared<ParkingRunData>();
  data->lot_planner = LotPlannerNow();
  // a walled-in spot fails every plan: say so now rather than from the learner thread
  for (int g = 0; g < static_cast<int>(doc_.lot.goals.size()); ++g)
    if (data->lot_planner->GoalDistance(g).Unreachable(doc_.lot.start.Position()))
      return Error{"goal " + std::to_string(g + 1) + " \"" + doc_.lot.goals[g].name +
                   "\" cannot be reached from the start: no way there keeps the car's centre half its width clear of "
                   "obstacles (the spot is walled in); move an obstacle or the goal (Edit tab)"};
  data->demos = doc_.demos;
  data->mu_demo = pk::DemonstrationFeatures(data->lot_planner->features(), data->demos);
  data->lot_name = doc_.lot.name;
  auto inner = std::make_unique<pk::ParkingLotPlanner>(*data->lot_planner, ParkingLearnOptions());
  auto get = [&](const std::string& name) {
    auto it = params.find(name);
    if (it != params.end()) return it->second;
    const learners::ParamSpec* p = info.Param(name);
    return p ? p->default_value : 0.0;
  };
  if (info.id == "mmp") {
    if (Status s = inner->SetDemonstrations(data->demos); !s)
      return Error{"Maximum Margin Planning needs a demonstration of every goal: " + s.error().message};
  }
  auto run = std::make_unique<LearnerRun>();
  run->learner_id = info.id;
  run->params = params;
  run->feature_names = pk::FeatureNames();
  run->mu_expert = data->mu_demo;
  run->scaled = true;
  run->budget = static_cast<int>(get("iterations"));
  run->document_version = DocumentVersion();
  run->task_data = data;
  run->planner = std::make_unique<PublishingPlanner>(std::move(inner), data);
  BuiltRun built;
  if (info.id == "mmp") {
    // as LearnStyleMmp (tasks/parking_lot/learning.cpp), on this one lot
    const double l = get("loss");
    const learners::MmpOptions mo = pk::ParkingMmpOptions(get("rate"), get("lambda"), run->budget, l);
    learners::MmpWorld world;
    world.planner = run->planner.get();
    world.mu_expert = run->mu_expert;
    world.state_loss = Eigen::VectorXd::Constant(1, l);
    auto learner = learners::MmpLearner::Create({world}, mo);
    if (!learner) return learner.error();
    built.learner = std::move(*learner);
  } else {
    Result<std::unique_ptr<learners::Learner>> learner = BuildRegistryLearner(*run);
    if (!learner) return learner.error();
    built.learner = std::move(*learner);
  }
  last_run_ = data;
  built.run = std::move(run);
  return built;
}

// ---- the learned cost in this lot ----

Status ParkingSession::PlanLearned() {
  if (plan_future_.valid()) return Error{"already planning: wait for it"};
  if (!last_run_) return Error{"nothing learned yet: learn in a lot with demonstrations first (Learn tab)"};
  ParkingBehaviourPtr best = ClosestBehaviour(last_run_->Snapshot(), last_run_->mu_demo);
  if (!best) return Error{"the learning run has not planned anything yet: let it run an iteration"};
  if (const Status& v = Validity(); !v) return Error{"the lot is not valid: " + v.error().message};
  LearnedPlan job;
  job.lot_name = doc_.lot.name;
  job.document_version = doc_.lot_id;
  job.cost = best->planned.cost;
  // the style of the demonstrations it learned from (one name when they share it)
  job.style = last_run_->demos.empty() ? "demonstrated" : last_run_->demos.front().style;
  for (const pk::Demonstration& d : last_run_->demos)
    if (d.style != job.style) job.style = "mixed";
  const pk::Lot lot = doc_.lot;
  // a fresh LotPlanner on the worker thread: LotPlanner is not thread safe and a learning run may
  // still be planning with the cached one
  plan_future_ = std::async(std::launch::async, [lot, job]() mutable {
    const auto t0 = std::chrono::steady_clock::now();
    pk::LotPlanner planner(lot);
    pk::ParkingLotPlanner lp(planner, ParkingLearnOptions());  // the experiment's test_planner is the same
    job.result = lp.PlanAll(job.cost);
    job.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return job;
  });
  Say("planning " + doc_.lot.name + " with the learned weights…");
  return Status::Ok();
}

void ParkingSession::PollPlan() {
  if (!plan_future_.valid() || plan_future_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
  learned_plan_ = plan_future_.get();
  if (learned_plan_->result)
    Say("planned " + learned_plan_->lot_name + " with the learned weights");  // the time is in the report
  else
    Say("planning with the learned weights failed: " + learned_plan_->result.error().message, true);
}

Status ParkingSession::WaitPlan(double seconds) {
  if (!plan_future_.valid()) return learned_plan_ ? Status::Ok() : Error{"no plan was started (parking plan-learned)"};
  if (plan_future_.wait_for(std::chrono::duration<double>(seconds)) != std::future_status::ready)
    return Error{"the plan did not finish within " + Fixed(seconds, 0) + " s"};
  PollPlan();
  if (!learned_plan_->result) return learned_plan_->result.error();
  return Status::Ok();
}

// ---- scripts and the report ----

std::optional<Status> ParkingSession::Command(const std::vector<std::string>& w, const CommandPaths& paths) {
  if (w.empty() || w[0] != "parking") return std::nullopt;
  auto usage = [](const std::string& u) { return Status(Error{"usage: parking " + u}); };
  if (w.size() < 2)
    return usage("tool|style|preset|open|save|drive|gear|replay|select|demo|rotate|heading|duplicate|delete|two-way|close|plan-learned|wait-plan|expect …");
  const std::string& c = w[1];
  auto arg = [&](size_t i) -> std::string { return i < w.size() ? w[i] : ""; };
  if (c == "tool") {
    auto t = ParseTool(arg(2));
    if (!t) return usage("tool select|car|island|lane|start|goal");
    SetTool(*t);
    return Status::Ok();
  }
  if (c == "style") return ChooseStyle(arg(2));
  if (c == "preset") return OpenPreset(arg(2));
  if (c == "open" || c == "save") {
    if (w.size() < 4 || (w[2] != "lot" && w[2] != "demos")) return usage(c + " lot|demos FILE");
    if (c == "open") return w[2] == "lot" ? Open(paths.input(w[3])) : OpenDemonstrations(paths.input(w[3]));
    return w[2] == "lot" ? Save(paths.output(w[3])) : SaveDemonstrations(paths.output(w[3]));
  }
  if (c == "drive") {
    const std::string a = arg(2);
    if (a == "begin") return BeginDrive();
    if (a == "end") return EndDrive();
    if (a == "keep") return KeepDrive();
    if (a == "discard") return DiscardDrive(), Status::Ok();
    if (a == "cancel") return CancelDrive(), Status::Ok();
    return usage("drive begin|end|keep|discard|cancel");
  }
  if (c == "gear") {
    if (!drive_) return Status(Error{"not driving (parking drive begin)"});
    if (arg(2) != "reverse" && arg(2) != "forward") return usage("gear reverse|forward");
    drive_->controls.reverse = arg(2) == "reverse";
    return Status::Ok();
  }
  if (c == "replay") {
    if (selected_demo_ < 0) return Status(Error{"no demonstration is selected"});
    if (arg(2) == "play" || arg(2) == "pause") return SetPlaying(arg(2) == "play"), Status::Ok();
    Result<double> t = ParseNumber(arg(2));
    if (!t) return usage("replay SECONDS|play|pause");
    playing_ = false;
    SetReplayTime(*t);
    return Status::Ok();
  }
  if (c == "demo") {
    Result<double> i = ParseNumber(arg(3));
    if ((arg(2) != "select" && arg(2) != "delete") || !i) return usage("demo select|delete N (from 1)");
    const int k = static_cast<int>(*i) - 1;
    if (k < 0 || k >= static_cast<int>(doc_.demos.size()))
      return Status(Error{"no demonstration " + arg(3) + " (1.." + std::to_string(doc_.demos.size()) + ")"});
    if (arg(2) == "select") return SelectDemo(k), Status::Ok();
    return DeleteDemo(k);
  }
  if (c == "select") {
    static const std::pair<const char*, Selection::Kind> kKinds[] = {
        {"obstacle", Selection::Kind::kObstacle}, {"goal", Selection::Kind::kGoal},
        {"lane", Selection::Kind::kLane},         {"start", Selection::Kind::kStart},
        {"none", Selection::Kind::kNone}};
    for (const auto& [name, kind] : kKinds) {
      if (arg(2) != name) continue;
      int idx = 0;
      if (kind != Selection::Kind::kStart && kind != Selection::Kind::kNone) {
        Result<double> i = ParseNumber(arg(3));
        if (!i) return usage("select obstacle|goal|lane N (from 1) | select start|none");
        idx = static_cast<int>(*i) - 1;
        const int n = static_cast<int>(kind == Selection::Kind::kObstacle ? doc_.lot.obstacles.size()
                                       : kind == Selection::Kind::kGoal   ? doc_.lot.goals.size()
                                                                          : doc_.lot.lanes.size());
        if (idx < 0 || idx >= n) return Status(Error{"no " + arg(2) + " " + arg(3) + " (1.." + std::to_string(n) + ")"});
      }
      selection_ = {kind, kind == Selection::Kind::kNone ? -1 : idx};
      return Status::Ok();
    }
    return usage("select obstacle|goal|lane N | select start|none");
  }
  if (c == "rotate" || c == "heading") {
    Result<double> d = ParseNumber(arg(2));
    if (!d) return usage(c + " DEGREES");
    return c == "rotate" ? RotateSelection(*d) : SetSelectionHeading(*d);
  }
  if (c == "duplicate") return DuplicateSelection();
  if (c == "delete") return DeleteSelection();
  if (c == "two-way") {
    if (arg(2) != "on" && arg(2) != "off") return usage("two-way on|off");
    SetLaneTwoWay(arg(2) == "on");
    return Status::Ok();
  }
  if (c == "close") return CloseIsland();
  if (c == "plan-learned") return PlanLearned();
  if (c == "wait-plan") {
    Result<double> t = w.size() > 2 ? ParseNumber(arg(2)) : Result<double>(60.0);
    if (!t || *t <= 0) return usage("wait-plan SECONDS");
    return WaitPlan(*t);
  }
  if (c == "expect") {
    const std::string what = arg(2), want = arg(3);
    if (what.empty() || want.empty())
      return usage("expect demos|obstacles|goals|lanes|valid|driving|dirty|tool|collided|learned-reverse VALUE");
    std::string actual;
    if (what == "demos") actual = std::to_string(doc_.demos.size());
    else if (what == "obstacles") actual = std::to_string(doc_.lot.obstacles.size());
    else if (what == "goals") actual = std::to_string(doc_.lot.goals.size());
    else if (what == "lanes") actual = std::to_string(doc_.lot.lanes.size());
    else if (what == "valid") actual = Validity() ? "true" : "false";
    else if (what == "driving") actual = driving() ? "true" : "false";
    else if (what == "dirty") actual = Dirty() ? "true" : "false";
    else if (what == "tool") actual = ToolName(tool_);
    else if (what == "collided") actual = doc_.demos.empty() ? "none" : doc_.demos.back().Collided() ? "true" : "false";
    else if (what == "learned-reverse") {
      // "above X" / "below X": the learned plan's reverse share in this lot
      if (!learned_plan_ || !learned_plan_->result) return Status(Error{"no learned plan in this lot (parking plan-learned)"});
      Result<double> x = ParseNumber(arg(4));
      if ((want != "above" && want != "below") || !x) return usage("expect learned-reverse above|below SHARE");
      const double share = ReverseShare(learned_plan_->result->mu);
      if (want == "above" ? share > *x : share < *x) return Status::Ok();
      return Status(Error{"expected the learned plan's reverse share " + want + " " + arg(4) + ", found " + Fixed(share, 3)});
    } else return Status(Error{"unknown parking expectation \"" + what + "\""});
    if (actual != want) return Status(Error{"expected " + what + " " + want + ", found " + actual});
    return Status::Ok();
  }
  return Status(Error{"unknown parking command \"" + c + "\" (docs/workbench-parking.md)"});
}

engine::Json ParkingSession::Report() const {
  engine::Json r;
  r["lot"] = doc_.lot.name;
  r["obstacles"] = doc_.lot.obstacles.size();
  r["goals"] = doc_.lot.goals.size();
  r["lanes"] = doc_.lot.lanes.size();
  const Status& v = Validity();
  r["valid"] = v.ok();
  if (!v) r["invalid"] = v.error().message;
  r["dirty"] = Dirty();
  r["tool"] = ToolName(tool_);
  r["style"] = style_;
  r["driving"] = driving();
  if (drive_) {
    r["drive"] = {{"samples", drive_->demo.samples.size()},
                  {"time", drive_->sim->time()},
                  {"x", drive_->sim->pose().x},
                  {"y", drive_->sim->pose().y},
                  {"reverse_gear", drive_->controls.reverse},
                  {"collided", drive_->sim->ever_collided()}};
  }
  engine::Json demos = engine::Json::array();
  for (int i = 0; i < static_cast<int>(doc_.demos.size()); ++i) {
    const pk::Demonstration& d = doc_.demos[i];
    demos.push_back({{"style", d.style},
                     {"goal", d.goal},
                     {"samples", d.samples.size()},
                     {"duration", d.samples.empty() ? 0.0 : d.samples.back().t - d.samples.front().t},
                     {"collided", d.Collided()},
                     {"reached_goal", d.reached_goal},
                     {"features", FeaturesJson(DemoFeatures(i))}});
  }
  r["demonstrations"] = demos;
  if (last_run_) {
    const auto behaviours = last_run_->Snapshot();
    engine::Json run = {{"lot", last_run_->lot_name}, {"behaviours", behaviours.size()}};
    if (ParkingBehaviourPtr best = ClosestBehaviour(behaviours, last_run_->mu_demo)) {
      run["closest_cost"] = std::vector<double>(best->planned.cost.data(), best->planned.cost.data() + best->planned.cost.size());
      run["closest_features"] = FeaturesJson(best->planned.mu);
      run["closest_distance"] = (best->planned.mu - last_run_->mu_demo).norm();
    }
    r["learning"] = run;
  }
  if (learned_plan_) {
    engine::Json p = {{"lot", learned_plan_->lot_name}, {"style", learned_plan_->style}, {"seconds", learned_plan_->seconds},
                      {"current", learned_plan_->document_version == doc_.lot_id}};
    if (learned_plan_->result) {
      p["features"] = FeaturesJson(learned_plan_->result->mu);
      p["reverse_share"] = ReverseShare(learned_plan_->result->mu);
      p["plans"] = learned_plan_->result->plans.size();
    } else {
      p["error"] = learned_plan_->result.error().message;
    }
    r["learned_plan"] = p;
  }
  return r;
}

std::unique_ptr<TaskSession> MakeParkingSession() { return std::make_unique<ParkingSession>(); }

}  // namespace apprentice::gui
