// The parking-lot task (session.h; the other parts are session_*.cpp): the lot + demonstrations document with whole-
// snapshot undo, the edit tools, driving the Box2D car from the keys at its fixed physics step,
// replay, learning runs whose planned behaviours are published from the learner thread, and the
// learned cost planned in another lot on a background thread (Abbeel, Dolgov, Ng & Thrun 2008:
// learn the cost in one lot, plan with it in another).

#include "tasks/parking_lot/session.h"

#include "tasks/parking_lot/environment.h"
#include "tasks/parking_lot/session_internal.h"

namespace apprentice::tasks::parking {

using namespace detail;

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
  // 5000 expansions and up to 3 more without any path, no clock, so a run is reproducible; spots
  // parked either way round
  return pk::StylePlannerOptions();
}

// ---- the session ----

ParkingTask::ParkingTask() {
  if (Status s = OpenPreset("training"); !s) Say(s.error().message, true);
}

ParkingTask::~ParkingTask() = default;  // the plan worker joins (its job refers to nothing of ours)

std::vector<TaskPreset> ParkingTask::Presets() const {
  return {{"training", "Training lot"},         {"training-2", "Training lot 2"},
          {"test-aisle", "Test lot: aisle"},    {"test-angled", "Test lot: angled"},
          {"test-behind", "Test lot: behind"}};
}

void ParkingTask::ReplaceDocument(Doc doc) {
  CancelDrive();
  doc.lot_id = versions_.NewId();
  doc.demos_id = versions_.NewId();
  doc_ = std::move(doc);
  versions_.Saved({doc_.lot_id, doc_.demos_id});
  undo_.Clear();
  selection_ = {};
  island_.clear();
  selected_demo_ = doc_.demos.empty() ? -1 : 0;
  replay_t_ = 0.0;
  playing_ = false;
  Changed();
}

Status ParkingTask::OpenPreset(const std::string& id) {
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

Status ParkingTask::Open(const std::string& path) {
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

Status ParkingTask::Save(const std::string& path) {
  if (Status s = pk::SaveLot(path, doc_.lot); !s) return s;  // validates, then writes atomically
  path_ = path;
  versions_.SavedWorld(doc_.lot_id);
  Say("saved the lot to " + path);
  return Status::Ok();
}

Status ParkingTask::OpenDemonstrations(const std::string& path) {
  Result<std::vector<pk::Demonstration>> demos = pk::LoadDemonstrations(path, doc_.lot);
  if (!demos) return demos.error();  // the document stays as it was
  Doc before = doc_;
  doc_.demos = std::move(*demos);
  doc_.demos_label = std::to_string(doc_.demos.size()) + " from " + std::filesystem::path(path).filename().string();
  Commit(std::move(before), "open demonstrations", false, true);
  demos_path_ = path;
  versions_.SavedDemos(doc_.demos_id);
  selected_demo_ = doc_.demos.empty() ? -1 : 0;
  return Status::Ok();
}

Status ParkingTask::SaveDemonstrations(const std::string& path) {
  if (doc_.demos.empty()) return Error{"no demonstrations to save: drive one (Demos tab) or load a style"};
  if (Status s = pk::SaveDemonstrations(path, doc_.lot.name, doc_.demos); !s) return s;
  demos_path_ = path;
  versions_.SavedDemos(doc_.demos_id);
  Say("saved " + std::to_string(doc_.demos.size()) + " demonstration(s) to " + path);
  return Status::Ok();
}

void ParkingTask::Commit(Doc before, std::string label, bool lot_changed, bool demos_changed) {
  if (lot_changed) doc_.lot_id = versions_.NewId();
  if (demos_changed) doc_.demos_id = versions_.NewId();
  Say(label);  // the status names the last edit (the actions that say more overwrite it)
  undo_.Push(std::move(before), std::move(label));
  Changed();
}

bool ParkingTask::Undo() {
  return Restore(/*undo=*/true);
}

bool ParkingTask::Restore(bool undo) {
  if (!(undo ? undo_.CanUndo() : undo_.CanRedo()) || driving()) return false;
  gesture_before_.reset();  // Ctrl+Z in the middle of a drag: the drag's release must not commit
  auto restored = undo ? undo_.Undo(std::move(doc_)) : undo_.Redo(std::move(doc_));
  doc_ = std::move(restored->first);
  selection_ = {};
  if (selected_demo_ >= static_cast<int>(doc_.demos.size())) selected_demo_ = static_cast<int>(doc_.demos.size()) - 1;
  Changed();
  Say((undo ? "undid " : "redid ") + restored->second);
  return true;
}

bool ParkingTask::Redo() { return Restore(/*undo=*/false); }

const Status& ParkingTask::Validity() const {
  if (validity_version_ != versions_.version()) {
    validity_ = doc_.lot.Validate();
    validity_version_ = versions_.version();
  }
  return validity_;
}

std::array<engine::Vec2, 2> ParkingTask::Bounds() const {
  if (doc_.lot.boundary.size() < 3) return {engine::Vec2{0, 0}, engine::Vec2{40, 30}};
  const auto b = doc_.lot.Bounds();
  return {V(b[0]), V(b[1])};
}

// ---- features ----

const pk::FeatureMap& ParkingTask::Features() const {
  if (!features_ || features_version_ != doc_.lot_id) {
    features_.reset();
    field_ = std::make_unique<pk::DistanceField>(doc_.lot, 0.2);
    features_ = std::make_unique<pk::FeatureMap>(doc_.lot, *field_);
    features_version_ = doc_.lot_id;
    demo_features_.clear();
  }
  return *features_;
}

Eigen::VectorXd ParkingTask::PathFeatures(const pk::Path& path) const {
  if (doc_.lot.boundary.size() < 3) return Eigen::VectorXd::Zero(pk::kNumFeatures);
  return Features().Compute(path);
}

Eigen::VectorXd ParkingTask::DemoFeatures(int i) const {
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

Eigen::VectorXd ParkingTask::DemoMean() const {
  if (doc_.demos.empty() || doc_.lot.boundary.size() < 3) return {};
  return pk::DemonstrationFeatures(Features(), doc_.demos);
}

// ---- styles ----

Status ParkingTask::LoadStyleDemos(const std::string& style, std::vector<pk::Demonstration>* out,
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

Status ParkingTask::ChooseStyle(const std::string& style) {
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

void ParkingTask::SelectDemo(int i) {
  selected_demo_ = i >= 0 && i < static_cast<int>(doc_.demos.size()) ? i : -1;
  replay_t_ = 0.0;
  playing_ = false;
}

Status ParkingTask::DeleteDemo(int i) {
  if (i < 0 || i >= static_cast<int>(doc_.demos.size()))
    return Error{"no demonstration " + std::to_string(i + 1) + " (1.." + std::to_string(doc_.demos.size()) + ")"};
  Doc before = doc_;
  doc_.demos.erase(doc_.demos.begin() + i);
  doc_.demos_label = std::to_string(doc_.demos.size()) + " demonstration(s)";
  Commit(std::move(before), "delete demonstration " + std::to_string(i + 1), false, true);
  if (selected_demo_ >= static_cast<int>(doc_.demos.size())) selected_demo_ = static_cast<int>(doc_.demos.size()) - 1;
  return Status::Ok();
}

// ---- imitation learning ----

int ParkingTask::ImitationGoal() const {
  const int goals = static_cast<int>(doc_.lot.goals.size());
  if (selection_.kind == Selection::Kind::kGoal && selection_.index >= 0 && selection_.index < goals)
    return selection_.index;
  return 0;
}

std::unique_ptr<imitation::Environment> ParkingTask::MakeEnvironment() const {
  if (!Validity() || doc_.lot.goals.empty()) return nullptr;
  Result<std::unique_ptr<pk::ParkingEnvironment>> env = pk::ParkingEnvironment::Make(doc_.lot, ImitationGoal());
  if (!env) return nullptr;
  return std::move(*env);
}

std::unique_ptr<imitation::Expert> ParkingTask::MakeExpert() const {
  if (!Validity() || doc_.lot.goals.empty()) return nullptr;
  Eigen::VectorXd cost = pk::StyleCost(style_);  // empty for no or an unknown style: the expert's "nice"
  return std::make_unique<pk::ParkingExpert>(std::move(cost));
}

const imitation::HumanControl* ParkingTask::Human() const {
  static const pk::ParkingHumanControl kHuman;
  return &kHuman;
}

}  // namespace apprentice::tasks::parking
