#pragma once
// The terrain and quadruped task in the workbench (tasks/terrain; Kolter, Abbeel & Ng 2007,
// "Hierarchical Apprenticeship Learning with Application to Quadruped Locomotion"): the document
// is a height map plus one hierarchical demonstration (body path + footstep labels) under one
// undo history; tools paint the map, draw the body path and label footholds; the learners are the
// three HAL variants; a crossing executes learned (or flat) weights on whatever map is open, so a
// test terrain never seen while learning can be crossed. See terrain_session.cpp and
// docs/workbench-terrain.md.

#include <Eigen/Core>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/worker.h"
#include "tasks/task.h"
#include "tasks/terrain/demonstration.h"
#include "tasks/terrain/hal.h"
#include "tasks/terrain/terrain.h"

namespace apprentice::tasks::terrain {


/// A session on the shipped training board.
std::unique_ptr<Task> MakeTerrainTask();

/// The tools of the terrain scene (keys in parentheses; L and K stay the workbench's).
enum class TerrainTool {
  kRaise,    // R
  kLower,    // E
  kFlatten,  // F
  kSmooth,   // M
  kNoise,    // O
  kStep,     // T
  kStairs,   // Y
  kRamp,     // U
  kRocks,    // B (boulders)
  kGap,      // G
  kPath,     // P: click body-path waypoints
  kLabel,    // J: label footholds (a LabelSession)
  kCross,    // X: click a crossing's start, then its goal
};
const char* TerrainToolName(TerrainTool t);  ///< "raise", …, "path", "label", "cross"
std::optional<TerrainTool> ParseTerrainTool(const std::string& name);
bool IsBrush(TerrainTool t);
bool IsPrimitive(TerrainTool t);

/// The weights a HAL run has learned so far, published by the learner thread (the best w after
/// each iteration) and kept by the session after the run ends or goes stale, so a terrain never
/// seen can be crossed with them. Thread contract: every member call locks.
class LearnedBox {
 public:
  struct Value {
    std::string learner;  ///< "hal", "hal-footsteps", "hal-body"
    Eigen::VectorXd weights;
    int iterations = 0;
    std::string terrain;  ///< learned on
  };
  void Set(Value v) {
    std::lock_guard lock(mutex_);
    value_ = std::move(v);
  }
  Value Get() const {
    std::lock_guard lock(mutex_);
    return value_;
  }

 private:
  mutable std::mutex mutex_;
  Value value_;
};

/// One crossing of the open map: the plan and footsteps under some weights, with the stepping
/// animation's position. Thread contract: UI thread.
struct TerrainCrossing {
  std::string weights_name;  ///< "learned (hal, 60 iterations)" or "flat"
  Eigen::VectorXd weights;
  tasks::terrain::Point start, goal;
  tasks::terrain::Execution execution;
  uint64_t map_version = 0;  ///< of the map it was planned on
  double position = 0.0;     ///< animation: steps shown (fractional while walking)
  bool playing = false;
};

/// One row of the comparison on the open map (every EvaluationPairs start/goal).
struct CrossingSummary {
  std::string weights_name;
  int crossings = 0, successes = 0, bad_footholds = 0, falls = 0;
};

/// See the file comment. UI thread only (the learner thread touches only LearnedBox).
class TerrainTask final : public Task {
 public:
  TerrainTask();

  // ---- Task ----
  std::string Id() const override { return "terrain"; }
  std::string DocumentName() const override { return map_.name; }
  bool Dirty() const override;
  std::string Path() const override { return path_; }
  std::string DemonstrationsPath() const override { return demo_path_; }
  std::vector<TaskPreset> Presets() const override;
  Status OpenPreset(const std::string& id) override;
  Status Open(const std::string& path) override;
  Status Save(const std::string& path) override;
  Status OpenDemonstrations(const std::string& path) override;
  Status SaveDemonstrations(const std::string& path) override;
  bool CanUndo() const override { return !undo_.empty(); }
  bool CanRedo() const override { return !redo_.empty(); }
  std::string UndoLabel() const override { return undo_.empty() ? "" : undo_.back().label; }
  std::string RedoLabel() const override { return redo_.empty() ? "" : redo_.back().label; }
  bool Undo() override;
  bool Redo() override;
  uint64_t DocumentVersion() const override { return version_; }
  std::optional<uint64_t> ContentHash() const override;
  /// brush, primitive, waypoint, footstep-label (session_edit.cpp).
  std::vector<std::string> EditKinds() const override;
  Status ApplyEdit(const std::string& kind, uint64_t seed) override;
  std::array<engine::Vec2, 2> Bounds() const override;
  void Draw(engine::DrawList* out) override;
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
  bool Animating() const override { return crossing_ && crossing_->playing; }
  std::vector<std::pair<std::string, std::string>> KeyHelp() const override;
  std::vector<learners::LearnerInfo> Learners() const override;
  Result<learners::BuiltRun> BuildRun(const learners::LearnerInfo& info, const learners::ParamValues& params) override;
  std::optional<Status> Command(const std::vector<std::string>& words, const CommandPaths& paths) override;
  /// `terrain …` (session_commands.cpp; docs/workbench-terrain.md lists them).
  const CommandTable* Commands() const override;
  engine::Json Report() const override;
  /// Autosave (session_recovery.cpp): the height map and the demonstration, with the labels
  /// placed so far while labelling (what Finish would store).
  bool Autosaves() const override { return true; }
  Status WriteRecoveryCopy(const std::string& world_path, const std::string& demos_path) const override;
  Status OpenRecovered(const std::string& world_path, const std::string& demos_path,
                       const std::string& original_path) override;
  std::string Summary() const override;
  bool HasUnsavedWork() const override;
  uint64_t RecoveryVersion() const override;

  // ---- what the views and tests use ----
  const tasks::terrain::HeightMap& map() const { return map_; }
  const tasks::terrain::Demonstration& demonstration() const { return demo_; }
  const tasks::terrain::QuadrupedParams& quadruped() const { return q_; }
  TerrainTool tool() const { return tool_; }
  void SetTool(TerrainTool t);
  size_t UndoDepth() const { return undo_.size(); }

  struct BrushSettings {
    double radius = 0.12;    ///< m
    double strength = 0.01;  ///< m at the centre (raise, lower, noise)
    double blend = 0.35;     ///< 0..1 (flatten, smooth)
  };
  BrushSettings& brush() { return brush_; }
  struct PrimitiveSettings {
    double height = 0.06;  ///< m (step, stairs per step, ramp rise, rocks max, gap depth)
    int count = 5;         ///< stairs' steps, rocks' boulders
    int direction = 0;     ///< 0: along +x, 1: along +y
    double radius = 0.12;  ///< rocks' max radius (m)
  };
  PrimitiveSettings& primitive() { return primitive_; }
  bool& contours() { return contours_; }
  bool& show_demonstration() { return show_demo_; }

  /// Pointer input in metres (the scene's world units are cells: these convert).
  void PointerDownMetres(tasks::terrain::Point p) { PointerDown(ToWorld(p), {}); }
  void PointerDragMetres(tasks::terrain::Point p) { PointerDrag(ToWorld(p), {}); }
  void PointerUpMetres(tasks::terrain::Point p) { PointerUp(ToWorld(p), {}); }
  engine::Vec2 ToWorld(tasks::terrain::Point p) const;
  tasks::terrain::Point ToMetres(engine::Vec2 w) const;

  // body path
  Status AddWaypoint(tasks::terrain::Point p);
  bool RemoveLastWaypoint();
  void ClearPath();

  // labelling: a LabelSession over the body path
  Status BeginLabelling();
  bool Labelling() const { return labeling_.has_value(); }
  const tasks::terrain::LabelSession* label_session() const { return labeling_ ? &*labeling_ : nullptr; }
  Status LabelAt(tasks::terrain::Point p);
  Status LabelCell(tasks::terrain::CellIndex c);
  bool SkipStep();
  bool UnlabelStep();
  /// Stores the labels in the document (one undo step) and ends labelling.
  Status FinishLabelling();
  void CancelLabelling();
  /// "label 7 of ~20 · step 34 of 80" (empty when not labelling).
  std::string LabelCounter() const;

  // replay of the document's labels: −1 off, else the label shown
  int replay() const { return replay_; }
  void SetReplay(int k);

  // learning and crossing
  std::shared_ptr<LearnedBox> learned_box() const { return learned_; }
  /// The model of the open map (features, body grid), built once per map version (~20 ms).
  std::shared_ptr<const tasks::terrain::TerrainModel> Model();
  /// Crosses the open map with the learned weights (`learned` true) or the flat ones, from the
  /// clicked start/goal or else EvaluationPairs(map)[pair], on the background worker: a bad request
  /// fails at once; the crossing (and its stepping animation) arrives in a later Tick.
  Status Cross(bool learned, int pair = 2);
  /// Every EvaluationPairs crossing with the learned and the flat weights (the comparison table),
  /// on the background worker likewise.
  Status CompareCrossings();
  /// True while a crossing or the comparison is being computed.
  bool crossing_busy() const { return cross_worker_.Busy() || compare_worker_.Busy(); }
  /// Waits for the requested crossing and comparison and takes them (scripts and tests only).
  Status WaitCrossings(double seconds);
  const std::optional<TerrainCrossing>& crossing() const { return crossing_; }
  /// The crossing before the last one when it used other weights on the same map (drawn in orange
  /// beside it: learned against flat at a glance).
  const std::optional<TerrainCrossing>& previous_crossing() const { return previous_; }
  /// "flat: failed: …" of the previous crossing, or "".
  std::string PreviousResult() const;
  bool CrossingCurrent() const { return crossing_ && crossing_->map_version == map_version_; }
  void SetCrossingPosition(double k);
  void SetCrossingPlaying(bool on);
  void FinishCrossingAnimation();
  const std::vector<CrossingSummary>& comparison() const { return comparison_; }
  /// "crossed: 0 falls, 1 bad foothold (of 2 allowed), 106 steps" or the failure.
  std::string CrossingResult() const;
  std::optional<tasks::terrain::Point> cross_start() const { return cross_start_; }
  std::optional<tasks::terrain::Point> cross_goal() const { return cross_goal_; }
  void ClearCrossEnds();

  /// The elevation profile along the body path (every 2 cm; empty without a path).
  const std::vector<tasks::terrain::ProfileSample>& Profile();

  /// Messages for the status bar (the views hand them to Workspace::Say).
  struct Message {
    std::string text;
    bool error = false;
  };
  std::vector<Message> TakeMessages() { return std::exchange(messages_, {}); }
  const Message& last_message() const { return last_message_; }

 private:
  enum class EntryKind { kTerrain, kDemo };
  struct Entry {
    EntryKind kind;
    std::string label;
    tasks::terrain::Demonstration before, after;  // kDemo only
    uint64_t id = 0;
  };
  void Say(std::string text, bool error = false);
  void ResetDocument(tasks::terrain::HeightMap map, std::string path);
  void EditDemo(const std::string& label, const tasks::terrain::Demonstration& after);
  void Push(Entry e);
  void MapChanged();
  uint64_t LastId(EntryKind kind) const;
  tasks::terrain::Brush MakeBrush(tasks::terrain::Point c);
  void Dab(tasks::terrain::Point c);
  tasks::terrain::Primitive MakePrimitive(tasks::terrain::Point a, tasks::terrain::Point b) const;
  CommandTable BuildCommandTable();
  /// `terrain brush|primitive NAME VALUE …`: each value checked by its spec, written to its target.
  Status SetPairs(const CommandArgs& a, const std::vector<std::string>& words,
                  const std::vector<std::pair<ArgSpec, double*>>& settings,
                  const std::function<std::optional<Status>(const std::string&)>& direction);
  Status Expect(const CommandArgs& a) const;
  mutable std::unique_ptr<CommandTable> commands_;  // built on first use (its handlers capture this)
  Eigen::VectorXd LearnedWeights(std::string* name) const;
  const std::vector<tasks::terrain::NominalStep>& DemoSteps();

  tasks::terrain::QuadrupedParams q_;
  tasks::terrain::HeightMap map_;
  tasks::terrain::TerrainHistory terrain_history_;
  tasks::terrain::Demonstration demo_;
  std::string path_, demo_path_;
  std::vector<Entry> undo_, redo_;
  uint64_t next_id_ = 1;
  uint64_t saved_terrain_ = 0, saved_demo_ = 0;
  uint64_t version_ = 1;      // document (map or demonstration)
  uint64_t map_version_ = 1;  // heights only

  TerrainTool tool_ = TerrainTool::kRaise;
  BrushSettings brush_;
  PrimitiveSettings primitive_;
  bool contours_ = true;
  bool show_demo_ = true;
  uint64_t seed_ = 1;
  std::optional<engine::Vec2> hover_;
  // a drag in progress
  bool stroking_ = false;
  std::optional<tasks::terrain::Point> last_dab_;
  double flatten_target_ = 0.0;
  std::optional<tasks::terrain::Point> rect_a_, rect_b_;

  std::optional<tasks::terrain::LabelSession> labeling_;
  uint64_t label_serial_ = 0;  // counts labels placed, skipped or taken back (RecoveryVersion)
  int replay_ = -1;

  std::shared_ptr<LearnedBox> learned_ = std::make_shared<LearnedBox>();
  std::shared_ptr<const tasks::terrain::TerrainModel> model_;
  uint64_t model_version_ = 0;
  std::optional<TerrainCrossing> crossing_, previous_;
  std::vector<CrossingSummary> comparison_;
  uint64_t comparison_version_ = 0;
  std::optional<tasks::terrain::Point> cross_start_, cross_goal_;
  void PollCrossings();  // takes what the workers published
  uint64_t cross_request_ = 0, cross_taken_ = 0, compare_request_ = 0, compare_taken_ = 0;

  // caches of what Draw shows
  engine::DrawList field_cache_;
  uint64_t field_version_ = 0;
  bool field_contours_ = false;
  std::vector<tasks::terrain::NominalStep> demo_steps_;
  uint64_t demo_steps_version_ = 0;
  std::vector<tasks::terrain::ProfileSample> profile_;
  uint64_t profile_version_ = 0;
  struct LearnedCache {
    const learners::IterationRecord* record = nullptr;
    engine::DrawList list;
  } learned_cache_;
  uint64_t learned_field_serial_ = 1u << 30;  // CellField versions of the learned cost

  std::vector<Message> messages_;
  Message last_message_;
  struct Comparison {
    std::vector<CrossingSummary> rows;
    uint64_t map_version = 0;
  };
  engine::LatestWorker<TerrainCrossing> cross_worker_;  // last: joined first
  engine::LatestWorker<Comparison> compare_worker_;
};

}  // namespace apprentice::tasks::terrain
