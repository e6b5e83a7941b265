#pragma once
// The parking-lot task in the workbench (tasks/parking_lot, after Abbeel, Dolgov, Ng & Thrun
// 2008): the lot and its demonstrations as one undoable document, the edit tools, keyboard driving
// of the Box2D car with recording at 10 Hz, replay, learning runs over ParkingLotPlanner whose
// planned behaviours are published from the learner thread, and "plan here with the learned
// weights" on a background thread. No ImGui here (tasks/task.h); the tabs are in
// tasks/parking_lot/views/parking_views.cpp and read this class. UI thread only, except where noted.

#include <Eigen/Core>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "engine/cached_layer.h"
#include "engine/worker.h"
#include "tasks/document.h"
#include "tasks/task.h"
#include "tasks/parking_lot/car.h"
#include "tasks/parking_lot/learning.h"
#include "tasks/parking_lot/lot.h"
#include "tasks/parking_lot/planner.h"

namespace apprentice::tasks::parking {

namespace pk = ::apprentice::tasks::parking;

/// A session on the shipped training lot.
std::unique_ptr<Task> MakeParkingTask();

/// One behaviour a learning run planned (a path per goal), as the learner thread published it.
/// Thread contract: immutable once published.
struct ParkingBehaviour {
  enum class Kind { kRandom, kSolve, kLossAugmented };
  Kind kind = Kind::kSolve;
  Eigen::VectorXd weights;  ///< the reward w the learner asked for (empty for the random π(0))
  pk::PlannedBehaviour planned;
};
using ParkingBehaviourPtr = std::shared_ptr<const ParkingBehaviour>;

/// What a parking run keeps beside its learner (LearnerRun::task_data): the lot planner it plans
/// with, its demonstrations and μ_E, and the behaviours published so far. Thread contract: the
/// store is guarded by `mutex`; everything else is immutable after BuildRun.
struct ParkingRunData {
  std::shared_ptr<const pk::LotPlanner> lot_planner;
  std::vector<pk::Demonstration> demos;
  Eigen::VectorXd mu_demo;
  std::string lot_name;
  mutable std::mutex mutex;
  std::vector<ParkingBehaviourPtr> behaviours;  // guarded by mutex
  void Publish(ParkingBehaviourPtr b) {
    std::lock_guard<std::mutex> lock(mutex);
    behaviours.push_back(std::move(b));
  }
  std::vector<ParkingBehaviourPtr> Snapshot() const {
    std::lock_guard<std::mutex> lock(mutex);
    return behaviours;
  }
};

/// The behaviour an iteration record planned: the published one whose μ equals record.mu exactly
/// (the learners copy μ from the planner's answer) and, among those, whose weights equal
/// record.weights (MMP plans both a loss-augmented and a plain behaviour under one w; the record's
/// μ is the loss-augmented one). A record without μ (Abbeel & Ng's stopping iteration plans
/// nothing) maps to the published behaviour closest to μ_E. Null when none matches.
ParkingBehaviourPtr FindRecordBehaviour(const std::vector<ParkingBehaviourPtr>& behaviours,
                                        const learners::IterationRecord& record, const Eigen::VectorXd& mu_demo);
/// The published behaviour closest to μ_E (Abbeel & Ng's closest single policy; the one whose
/// cost plans a test lot), ignoring the random π(0) unless it is the only one. Null when empty.
ParkingBehaviourPtr ClosestBehaviour(const std::vector<ParkingBehaviourPtr>& behaviours,
                                     const Eigen::VectorXd& mu_demo);

/// The learners::Planner a parking run hands its learner: forwards to ParkingLotPlanner on the
/// learner thread and publishes each behaviour it plans into ParkingRunData, so the UI never reads
/// ParkingLotPlanner::Behaviours() (which the learner thread appends to). Thread contract:
/// Planner's (one learner thread); the store is thread safe.
class PublishingPlanner final : public learners::Planner {
 public:
  PublishingPlanner(std::unique_ptr<pk::ParkingLotPlanner> inner, std::shared_ptr<ParkingRunData> data)
      : inner_(std::move(inner)), data_(std::move(data)) {}
  const std::vector<std::string>& FeatureNames() const override { return inner_->FeatureNames(); }
  double Gamma() const override { return inner_->Gamma(); }
  bool Scaled() const override { return inner_->Scaled(); }
  Result<learners::BestResponse> Solve(const Eigen::VectorXd& w, std::stop_token stop) override;
  Result<learners::BestResponse> SolveLossAugmented(const Eigen::VectorXd& w, const Eigen::VectorXd& state_loss,
                                                    std::stop_token stop) override;
  /// The inner planner's path-level loss (ParkingLotPlanner::MmpLoss).
  Result<learners::LossAugmentation> MmpLoss(const std::vector<engine::Trajectory>* demonstrations,
                                             double loss_weight) const override {
    return inner_->MmpLoss(demonstrations, loss_weight);
  }
  Result<Eigen::VectorXd> Evaluate(const engine::Policy& policy) override { return inner_->Evaluate(policy); }
  engine::Policy RandomBehaviour(uint64_t seed) const override;
  pk::ParkingLotPlanner& inner() { return *inner_; }

 private:
  void PublishLast(ParkingBehaviour::Kind kind, const Eigen::VectorXd& w) const;
  std::unique_ptr<pk::ParkingLotPlanner> inner_;
  std::shared_ptr<ParkingRunData> data_;
};

/// The planner options of learning (and of planning with the learned cost) in the GUI: the style
/// experiment's (hybrid A*, deterministic, 5000 expansions, 3 more budgets without a path).
pk::PlannerOptions ParkingLearnOptions();

/// The parking-lot session. See the file comment.
class ParkingTask final : public Task, public engine::CachedScene {
 public:
  enum class Tool { kSelect, kCar, kIsland, kLane, kStart, kGoal };
  /// What is selected in the lot.
  struct Selection {
    enum class Kind { kNone, kObstacle, kGoal, kStart, kLane };
    Kind kind = Kind::kNone;
    int index = -1;
    bool operator==(const Selection&) const = default;
  };
  /// The undoable document: the lot and the demonstrations (whole snapshots: lots are small).
  struct Doc {
    pk::Lot lot;
    std::vector<pk::Demonstration> demos;
    std::string demos_label;  ///< "nice demonstrations", "2 driven", …
    uint64_t lot_id = 0, demos_id = 0;  ///< change on every edit (Dirty compares with the saved ids)
  };
  /// The drive in progress.
  struct Drive {
    std::unique_ptr<pk::CarSim> sim;
    pk::Demonstration demo;
    pk::CarControls controls;
    double accumulator = 0.0;
    double next_sample = 0.0;
    bool touched_since_sample = false;
    bool ended = false;  ///< Enter pressed on a drive that collided: waiting for keep / discard
    /// The controls of every physics step so far: a rewind replays the kept ones on a fresh car
    /// (Box2D is deterministic for the same steps), which restores the car, its contacts and its
    /// collision flag exactly as they were.
    std::vector<pk::CarControls> step_controls;
  };
  /// How far Backspace rewinds a drive (issue 20: undo a touch instead of flagging the whole drive).
  static constexpr double kRewindSeconds = 3.0;
  /// The plan on the current lot under the last learned cost.
  struct LearnedPlan {
    std::string lot_name;
    uint64_t document_version = 0;  ///< of the lot it planned
    Eigen::VectorXd cost;
    std::string style;               ///< of the demonstrations it learned from
    Result<pk::PlannedBehaviour> result{Error{"not planned"}};
    double seconds = 0.0;
  };

  ParkingTask();
  ~ParkingTask() override;

  // ---- Task ----
  std::string Id() const override { return "parking-lot"; }
  std::string DocumentName() const override { return doc_.lot.name; }
  bool Dirty() const override { return versions_.Dirty({doc_.lot_id, doc_.demos_id}); }
  std::string Path() const override { return path_; }
  std::string DemonstrationsPath() const override { return demos_path_; }
  std::vector<TaskPreset> Presets() const override;
  Status OpenPreset(const std::string& id) override;
  Status Open(const std::string& path) override;
  Status Save(const std::string& path) override;
  Status OpenDemonstrations(const std::string& path) override;
  Status SaveDemonstrations(const std::string& path) override;
  bool CanUndo() const override { return undo_.CanUndo(); }
  bool CanRedo() const override { return undo_.CanRedo(); }
  std::string UndoLabel() const override { return undo_.UndoLabel(); }
  std::string RedoLabel() const override { return undo_.RedoLabel(); }
  bool Undo() override;
  bool Redo() override;
  uint64_t DocumentVersion() const override { return versions_.version(); }
  std::optional<uint64_t> ContentHash() const override;
  /// add-parked-car, move-start, add-goal, choose-style (the shipped demonstrations of a style),
  /// delete-demonstration (session_edit.cpp).
  std::vector<std::string> EditKinds() const override;
  Status ApplyEdit(const std::string& kind, uint64_t seed) override;
  std::array<engine::Vec2, 2> Bounds() const override;
  void Draw(engine::DrawList* out) override { DrawScene(nullptr, out); }
  /// The lot's shapes go to `cached` (one layer, rebuilt on a document change); the rest as Draw.
  void DrawWithCache(std::vector<engine::CachedLayer>* cached, engine::DrawList* out) override { DrawScene(cached, out); }
  void DrawLearned(const learners::LearnerRun& run, const learners::RecordPtr& record, engine::DrawList* out) override;
  std::string Caption() const override;
  std::vector<LegendEntry> Legend(bool learned) const override;
  std::string StatusText() const override;
  void PointerDown(engine::Vec2 p, const KeyInput& keys) override;
  void PointerDrag(engine::Vec2 p, const KeyInput& keys) override;
  void PointerUp(engine::Vec2 p, const KeyInput& keys) override;
  void Hover(std::optional<engine::Vec2> p) override { hover_ = p; }
  void Keys(const KeyInput& keys, double dt) override;
  void Tick(double dt) override;
  bool Animating() const override { return driving() || playing_; }
  std::vector<std::pair<std::string, std::string>> KeyHelp() const override;
  std::vector<learners::LearnerInfo> Learners() const override;
  Result<learners::BuiltRun> BuildRun(const learners::LearnerInfo& info, const learners::ParamValues& params) override;
  /// Imitation learning (environment.h) on the open lot, driving to ImitationGoal(); null while the
  /// lot is not valid or has no goal. The expert plans under the chosen style's cost ("nice" when
  /// none is chosen).
  std::unique_ptr<imitation::Environment> MakeEnvironment() const override;
  std::unique_ptr<imitation::Expert> MakeExpert() const override;
  const imitation::HumanControl* Human() const override;
  std::optional<Status> Command(const std::vector<std::string>& words, const CommandPaths& paths) override;
  /// `parking …` (session_commands.cpp; docs/workbench-parking.md lists them).
  const CommandTable* Commands() const override;
  engine::Json Report() const override;
  /// Autosave (session_recovery.cpp): the lot as it is (valid or not) and the demonstrations, the
  /// drive in progress among them as an unfinished one.
  bool Autosaves() const override { return true; }
  Status WriteRecoveryCopy(const std::string& world_path, const std::string& demos_path) const override;
  Status OpenRecovered(const std::string& world_path, const std::string& demos_path,
                       const std::string& original_path) override;
  std::string Summary() const override;
  bool HasUnsavedWork() const override;
  uint64_t RecoveryVersion() const override;

  // ---- what the tabs read and do ----
  const pk::Lot& lot() const { return doc_.lot; }
  const std::vector<pk::Demonstration>& demos() const { return doc_.demos; }
  /// Lot::Validate of the current lot (cached per version).
  const Status& Validity() const;
  Tool tool() const { return tool_; }
  void SetTool(Tool t);
  static const char* ToolName(Tool t);
  static std::optional<Tool> ParseTool(const std::string& name);
  const Selection& selection() const { return selection_; }
  /// The goal the imitation capabilities drive to: the selected goal spot, else goal 0.
  int ImitationGoal() const;
  void Select(Selection s) { selection_ = s; }
  /// Rotates the selection by `degrees` (one undo step).
  Status RotateSelection(double degrees);
  /// Sets the selection's heading (degrees), e.g. from the slider; one undo step per `label`.
  Status SetSelectionHeading(double degrees);
  /// The selection's heading in degrees (nullopt: nothing rotatable is selected).
  std::optional<double> SelectionHeading() const;
  Status DuplicateSelection();
  Status DeleteSelection();
  bool lane_two_way() const { return lane_two_way_; }
  /// The lane tool's next lane and, when a lane is selected, that lane (one undo step).
  void SetLaneTwoWay(bool two_way);
  /// Closes the island being drawn (Enter); an Error when it is not a simple polygon of ≥ 3.
  Status CloseIsland();
  const std::vector<pk::Vec2>& island_points() const { return island_; }

  // styles and demonstrations
  const std::string& style() const { return style_; }
  /// Loads the shipped demonstrations of `style` for this lot (training and training-2 only).
  Status ChooseStyle(const std::string& style);
  int selected_demo() const { return selected_demo_; }
  void SelectDemo(int i);
  Status DeleteDemo(int i);
  /// φ of a demonstration through this lot's feature map (cached per version).
  Eigen::VectorXd DemoFeatures(int i) const;
  /// μ_E of every demonstration (zero size without any).
  Eigen::VectorXd DemoMean() const;
  /// The features of an arbitrary path in this lot.
  Eigen::VectorXd PathFeatures(const pk::Path& path) const;

  // driving
  bool driving() const { return drive_ != nullptr; }
  const Drive* drive() const { return drive_.get(); }
  Status BeginDrive();
  /// Enter: keeps a clean drive; a drive that collided waits for KeepDrive / DiscardDrive.
  Status EndDrive();
  Status KeepDrive();  ///< keeps it with the collision flagged
  /// Backspace: takes back the last `seconds` of the drive (at least to the start): the car, the
  /// trail and the samples as they were then, so a touch can be undone by rewinding past it; an
  /// ended drive that collided drives on. Fails when not driving or nothing was driven yet.
  Status RewindDrive(double seconds = kRewindSeconds);
  void DiscardDrive();
  void CancelDrive();
  bool awaiting_keep() const { return drive_ && drive_->ended; }
  void ToggleReverse();
  /// φ of the path driven so far.
  Eigen::VectorXd DriveFeatures() const;
  /// The drive so far as the demonstration Enter would keep: its goal the nearest spot, a contact
  /// between samples flagged on the last one (empty when not driving).
  pk::Demonstration DriveSoFar() const;

  // replay
  double replay_time() const { return replay_t_; }
  void SetReplayTime(double t);
  bool playing() const { return playing_; }
  void SetPlaying(bool on);
  double ReplayLength() const;

  // the learned plan in the current lot
  bool HasLearnedCost() const { return last_run_ != nullptr && ClosestBehaviour(last_run_->Snapshot(), last_run_->mu_demo) != nullptr; }
  /// Starts planning the current lot under the last learned cost on a background thread.
  Status PlanLearned();
  bool planning() const { return plan_worker_.Busy(); }
  /// Waits for the background plan (scripts and tests only).
  Status WaitPlan(double seconds);
  const std::optional<LearnedPlan>& learned_plan() const { return learned_plan_; }
  /// True when the learned plan was planned in the lot as it is now.
  bool LearnedPlanCurrent() const { return learned_plan_ && learned_plan_->document_version == doc_.lot_id; }
  /// The behaviour of `record` in `run` (FindRecordBehaviour over its published store).
  ParkingBehaviourPtr RecordBehaviour(const learners::LearnerRun& run, const learners::IterationRecord& record) const;
  /// The last run this session built (kept after it ends or goes stale).
  const std::shared_ptr<ParkingRunData>& last_run() const { return last_run_; }

  /// A status message of the session's own actions ("drive kept", errors): shown by the tabs.
  const std::string& message() const { return message_; }
  bool message_is_error() const { return message_error_; }

 private:
  CommandTable BuildCommandTable();
  Status Expect(const CommandArgs& args) const;
  mutable std::unique_ptr<CommandTable> commands_;  // built on first use (its handlers capture this)
  void Say(std::string text, bool error = false) { message_ = std::move(text), message_error_ = error; }
  /// Records `before` as an undo step and marks the document changed.
  void Commit(Doc before, std::string label, bool lot_changed, bool demos_changed);
  void Changed() { versions_.Changed(); }
  bool Restore(bool undo);  // Undo or Redo
  void ReplaceDocument(Doc doc);
  Selection HitTest(const pk::Vec2& p) const;
  pk::Vec2 Snap(const pk::Vec2& p, const KeyInput& keys) const;
  double SnapAngle(double a, const KeyInput& keys) const;
  /// Moves the selection so its reference point is at `p`.
  void MoveSelectionTo(const pk::Vec2& p);
  // Draw, with the lot as a cached layer in `cached` when it is given
  void DrawScene(std::vector<engine::CachedLayer>* cached, engine::DrawList* out);
  pk::Vec2 SelectionAnchor() const;
  void SampleDrive(bool touched);
  void FinishDrive(bool keep);
  const pk::FeatureMap& Features() const;
  Status LoadStyleDemos(const std::string& style, std::vector<pk::Demonstration>* out, const pk::Lot& lot) const;
  std::shared_ptr<const pk::LotPlanner> LotPlannerNow();
  void PollPlan();

  Doc doc_;
  UndoStack<Doc> undo_;
  DocumentVersions versions_;
  std::string path_, demos_path_;
  std::string style_;
  std::string message_;
  bool message_error_ = false;

  Tool tool_ = Tool::kSelect;
  Selection selection_;
  std::optional<engine::Vec2> hover_;
  bool lane_two_way_ = false;
  std::vector<pk::Vec2> island_;
  // a pointer gesture: the document before it (committed on release when it changed)
  std::optional<Doc> gesture_before_;
  std::string gesture_label_;
  pk::Vec2 gesture_start_ = pk::Vec2::Zero();
  pk::Vec2 gesture_offset_ = pk::Vec2::Zero();
  pk::Vec2 gesture_now_ = pk::Vec2::Zero();
  bool gesture_moved_ = false;
  int gesture_goal_ = -1;

  std::unique_ptr<Drive> drive_;
  KeyInput held_;  // the keys of the last Keys() call (driving reads them in Tick)
  int selected_demo_ = -1;
  double replay_t_ = 0.0;
  bool playing_ = false;

  // caches, per document version
  mutable uint64_t validity_version_ = 0;
  mutable Status validity_;
  mutable uint64_t features_version_ = 0;
  mutable std::unique_ptr<pk::DistanceField> field_;
  mutable std::unique_ptr<pk::FeatureMap> features_;
  mutable std::vector<Eigen::VectorXd> demo_features_;
  mutable uint64_t demo_features_id_ = 0;  // the demos_id they were computed for
  uint64_t lot_planner_id_ = 0;  // the lot_id it was built for
  // the lot's shapes as a cached layer (DrawWithCache), for this document version, and what stays
  // in the list over the cars and paths: the goal spots' and the start's outlines, the labels
  std::shared_ptr<const engine::DrawList> lot_layer_;
  uint64_t lot_layer_version_ = 0;
  std::vector<engine::Polyline> lot_marks_;
  std::vector<engine::Text> lot_texts_;
  std::shared_ptr<const pk::LotPlanner> lot_planner_;

  std::shared_ptr<ParkingRunData> last_run_;
  uint64_t plan_request_ = 0;    // the last PlanLearned request (0: none)
  uint64_t polled_request_ = 0;  // the result PollPlan last took
  std::optional<LearnedPlan> learned_plan_;
  engine::LatestWorker<LearnedPlan> plan_worker_;  // last: joined first
};

}  // namespace apprentice::tasks::parking
