#pragma once
// The gridworld as a Task (tasks/task.h): the editor's document (world + demonstrations) with its
// EditHistory and files, the presets, the editing and demonstrating tools (pointer input in world
// coordinates: a cell is the floor of x and y), the demonstration being laid and its arrow-key
// driving, replay of a demonstration, the what-if weights and their plan (PlanWorker, off the UI
// thread), the overlays and the draw layers that show them, and the learning runs it builds.
// No ImGui, no GL. UI thread only; the plan is solved on the PlanWorker's thread and read back
// through immutable snapshots.
//
// Split by concern: session.cpp (document, files, presets, MDP), session_edit.cpp (tools,
// pointer, demonstrations, replay, keys), session_weights.cpp (what-if weights, plan, learning),
// session_draw.cpp (layers, caption, status, legend, key help).

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/draw_list.h"
#include "engine/mdp.h"
#include "tasks/gridworld/gridworld.h"
#include "tasks/gridworld/gridworld_draw.h"
#include "tasks/gridworld/gridworld_editor.h"
#include "tasks/gridworld/plan_worker.h"
#include "tasks/task.h"

namespace apprentice::tasks::gridworld {

/// Editing and demonstrating tools of the scene.
enum class Tool { kPan, kBrush, kRect, kFill, kStart, kGoal, kDemo };
/// What colours the cells.
enum class CellFill { kTerrain, kReward, kValue };

/// Name used by scripts and the UI ("brush", "rect", ...); ParseTool returns nullopt if unknown.
const char* ToolName(Tool tool);
std::optional<Tool> ParseTool(const std::string& name);
const char* FillName(CellFill fill);

/// The colour demonstration `index` is drawn in (the selected one is always magenta).
uint32_t DemoColor(int index, bool selected);

/// What the scene draws over the cells.
struct Overlays {
  CellFill fill = CellFill::kTerrain;
  bool arrows = false;   ///< greedy-policy arrows of the what-if plan
  bool demos = true;     ///< the demonstrations
  bool numbers = false;  ///< reward/value numbers written in the cells (when large enough)
  bool rollouts = true;  ///< Compare: each compared learner's learned path, with a legend
};

/// See the file comment. UI thread only.
class GridworldTask final : public Task {
 public:
  /// Opens the toy-navigation preset.
  GridworldTask();
  ~GridworldTask() override;

  // ---- Task ----
  std::string Id() const override { return "gridworld"; }
  std::string DocumentName() const override { return doc_.world.name; }
  bool Dirty() const override { return history_.Revision() != saved_revision_; }
  std::string Path() const override { return path_; }
  std::string DemonstrationsPath() const override { return demos_path_; }
  std::vector<TaskPreset> Presets() const override;
  /// toy-navigation, abbeel-ng-32, abbeel-ng-128, empty.
  Status OpenPreset(const std::string& id) override;
  /// Loads a scenario and its sibling NAME.demos.json when there is one.
  Status Open(const std::string& path) override;
  /// Saves the scenario atomically, and its demonstrations beside it when there are any.
  Status Save(const std::string& path) override;
  Status OpenDemonstrations(const std::string& path) override;
  Status SaveDemonstrations(const std::string& path) override;
  bool CanUndo() const override { return history_.CanUndo(); }
  bool CanRedo() const override { return history_.CanRedo(); }
  std::string UndoLabel() const override { return history_.UndoLabel(); }
  std::string RedoLabel() const override { return history_.RedoLabel(); }
  bool Undo() override;
  bool Redo() override;
  uint64_t DocumentVersion() const override { return document_version_; }
  std::optional<uint64_t> ContentHash() const override;
  std::array<engine::Vec2, 2> Bounds() const override;
  void Draw(engine::DrawList* out) override;
  std::string Caption() const override;
  std::string StatusText() const override;
  void PointerDown(engine::Vec2 p, const KeyInput& keys) override;
  void PointerDrag(engine::Vec2 p, const KeyInput& keys) override;
  void PointerUp(engine::Vec2 p, const KeyInput& keys) override;
  void Hover(std::optional<engine::Vec2> p) override;
  void Keys(const KeyInput& keys, double dt) override;
  void Tick(double dt) override;
  bool Animating() const override { return playing_; }
  std::vector<std::pair<std::string, std::string>> KeyHelp() const override;
  bool DrawLayers(float pixels_per_unit, std::vector<const engine::DrawList*>* layers) override;
  SceneOptions Scene() const override;
  void ShowLearning(const learners::LearnerRun* run, const learners::RecordPtr& record, bool scene_follows,
                    bool refresh) override;
  bool LearningStarted(bool run, bool scene_follows) override;
  std::optional<learners::LearnedPath> LearnedPathOf(const learners::LearnerRun& run,
                                                     const learners::LearnedResult& learned) const override;
  std::optional<learners::LearnedPath> PolicyPathOf(const learners::LearnerRun& run, const engine::Policy* policy,
                                                    int index, std::string label) const override;
  std::optional<engine::Json> PathStatesJson(const learners::LearnerRun& run,
                                             const learners::LearnedPath& path) const override;
  bool* ComparedPathsSwitch() override { return &overlays_.rollouts; }
  std::string DocumentDigest() const override;
  bool WaitForBackground(double seconds) override { return WaitForPlan(seconds); }
  bool Autosaves() const override { return true; }
  Status WriteRecoveryCopy(const std::string& world_path, const std::string& demos_path) const override;
  Status OpenRecovered(const std::string& world_path, const std::string& demos_path,
                       const std::string& original_path) override;
  std::string Summary() const override;
  std::vector<std::string> EditKinds() const override;
  Status ApplyEdit(const std::string& kind, uint64_t seed) override;
  std::unique_ptr<imitation::Environment> MakeEnvironment() const override;
  std::unique_ptr<imitation::Expert> MakeExpert() const override;
  const imitation::HumanControl* Human() const override;
  std::vector<learners::LearnerInfo> Learners() const override;
  Result<learners::BuiltRun> BuildRun(const learners::LearnerInfo& info, const learners::ParamValues& params) override;
  std::optional<Status> Command(const std::vector<std::string>& words, const CommandPaths& paths) override;
  engine::Json Report() const override;
  const CommandTable* Commands() const override;
  std::optional<std::string> ExpectValue(const std::string& what) const override;
  void BenchReplanStep(int frame) override;
  /// What the task said last (the status bar's message).
  const std::string& last_message() const { return last_message_; }

  // ---- document ----
  const Document& doc() const { return doc_; }
  const GridWorld& world() const { return doc_.world; }
  const EditHistory& history() const { return history_; }
  /// Replaces the document by one recovered from an autosave; it stays unsaved (dirty) and
  /// remembers `path` (the file it came from, "" for none).
  void OpenRecovered(Document doc, std::string path);
  /// Applies `edit` to a copy of the document and records it under `label` when it changed.
  template <typename F>
  bool Edit(const std::string& label, F&& edit) {
    Document before = doc_;
    edit(doc_);
    return Commit(label, std::move(before));
  }
  /// Records the change from `before` to the current document; false when nothing changed.
  bool Commit(const std::string& label, Document before);
  Status Resize(int width, int height);

  // ---- tools (cells: the pointer's world coordinates, floored) ----
  Tool tool() const { return tool_; }
  void SetTool(Tool tool);
  int brush_terrain() const { return brush_terrain_; }
  void SetBrushTerrain(int terrain);
  /// Begins a brush stroke or rectangle at `cell`, or applies a click tool.
  void PointerDown(Cell cell);
  /// The pointer moved to `cell` with the button held.
  void PointerDrag(Cell cell);
  /// The button was released (ends a stroke or a rectangle).
  void PointerUp(Cell cell);
  std::optional<Cell> rect_anchor() const { return rect_anchor_; }
  std::optional<Cell> rect_corner() const { return rect_corner_; }
  std::optional<Cell> hovered() const { return hovered_; }

  // ---- demonstrations ----
  const PathRecorder& recorder() const { return recorder_; }
  /// Arrow-key driving (actions 0 east, 1 north, 2 west, 3 south).
  void DriveDemo(int action);
  void PopDemoCell();
  /// Adds the path being laid to the demonstrations (undoable); false when it has < 2 cells.
  bool FinishDemo();
  void CancelDemo() { recorder_.Clear(); }
  /// Adds the greedy path under the true weights from a start cell; fails without true weights.
  Status AddExpertDemo();
  bool DeleteDemo(int index);
  int selected_demo() const { return selected_demo_; }
  void SelectDemo(int index);

  // ---- replay of the selected demonstration ----
  bool playing() const { return playing_; }
  void SetPlaying(bool playing);
  float timeline() const { return timeline_; }
  void SetTimeline(float t);
  int TimelineLength() const;

  // ---- what-if weights and the plan ----
  const std::vector<std::string>& feature_names() const { return mdp_ ? mdp_->feature_names : no_names_; }
  const Eigen::VectorXd& weights() const { return weights_; }
  bool HasTrueWeights() const {
    return doc_.world.true_weights.size() == static_cast<int>(feature_names().size()) && !feature_names().empty();
  }
  /// Set by a person or a script (the host hears of it: TaskHost::scene_taken_over): every weight
  /// (sizes must match), one by name or index, or the true weights. Each re-plans.
  Status SetWeights(const Eigen::VectorXd& weights);
  Status SetWeight(const std::string& feature, double value);
  void SetWeightAt(int index, double value);
  void ResetWeights();
  /// Shows `weights` (a learner's, sizes matching) without counting as a person's change.
  void ShowWeights(const Eigen::VectorXd& weights);
  /// What the scene's weights are, for the caption: "the what-if weights" or "the weights of
  /// iteration 7" (the learner's, at the timeline; ShowLearning).
  std::string WeightsSource() const;
  const Eigen::VectorXd& rewards() const { return rewards_; }
  std::shared_ptr<const PlanSnapshot> plan() const { return plan_; }
  bool PlanPending() const { return !plan_ || plan_->request != plan_request_; }
  /// Blocks until the plan for the current weights is published (scripts, tests). False on timeout.
  bool WaitForPlan(double seconds);
  const std::shared_ptr<const engine::TabularMdp>& mdp() const { return mdp_; }
  /// Once per frame while active: picks up new plans and rebuilds what depends on them.
  void Update();

  // ---- overlays and draw data (rebuilt only when what they show changes) ----
  Overlays& overlays() { return overlays_; }
  const Overlays& overlays() const { return overlays_; }
  const engine::DrawList& fill_layer() const { return fill_layer_; }
  const engine::DrawList& arrows_layer(int stride);
  /// Demonstrations, the path being laid, the replay agent, tool previews.
  engine::DrawList DynamicLayer() const;
  /// The arrows' stride for a zoom of `pixels_per_unit` (an arrow every ≥ 26 px).
  static int ArrowStride(float pixels_per_unit);
  /// The scene's zoom, for Draw's arrow stride.
  void SetPixelsPerUnit(float pixels_per_unit) { pixels_per_unit_ = pixels_per_unit; }
  const ColorScale& fill_scale() const { return fill_scale_; }

 private:
  void Say(std::string text, bool error = false);
  void DocumentChanged();  // world or demos replaced or edited
  void RebuildMdp();
  void RequestPlan();
  void RebuildFill();
  void ApplyTrueWeights();
  void UserSetWeights();
  void Reset(Document doc, std::string path);

  mutable std::unique_ptr<CommandTable> commands_;  // GridworldCommandTable, built on first use
  std::string last_message_;
  Document doc_;
  EditHistory history_;
  int64_t saved_revision_ = 0;
  std::string path_;
  std::string demos_path_;
  uint64_t mdp_digest_ = 0;
  std::shared_ptr<const engine::TabularMdp> mdp_;
  std::vector<std::string> no_names_;

  Tool tool_ = Tool::kDemo;
  int brush_terrain_ = 0;
  std::optional<Document> stroke_before_;
  std::optional<Cell> last_stroke_cell_;
  std::optional<Cell> rect_anchor_, rect_corner_;
  std::optional<Cell> hovered_;
  bool pointer_down_ = false;  // a press the tools took (inside the world, not the pan tool)
  PathRecorder recorder_;
  int selected_demo_ = -1;
  bool playing_ = false;
  float timeline_ = 0.0f;

  Eigen::VectorXd weights_;
  Eigen::VectorXd rewards_;
  PlanWorker worker_;
  uint64_t plan_request_ = 0;
  std::shared_ptr<const PlanSnapshot> plan_;
  bool scene_follows_ = true;              // ShowLearning's: the scene shows the learner's weights
  bool has_run_ = false;                   // a run exists (ShowLearning)
  learners::RecordPtr applied_record_;     // the learned record whose weights the scene shows
  Eigen::VectorXd applied_weights_;        // what was applied from it
  Eigen::VectorXd what_if_before_run_;     // the what-if weights when the run began (back at its Reset)

  Overlays overlays_;
  Overlays built_overlays_;
  float pixels_per_unit_ = 40.0f;
  uint64_t document_version_ = 1;
  uint64_t field_version_ = 1;
  uint64_t built_plan_ = 0;
  uint64_t built_document_ = 0;
  uint64_t built_rewards_ = 0;
  uint64_t rewards_version_ = 1;
  engine::DrawList terrain_layer_;
  engine::DrawList fill_layer_;
  engine::DrawList arrows_;
  engine::DrawList dynamic_;  // DrawLayers' dynamic layer this frame
  int arrows_stride_ = 0;
  bool arrows_compact_ = false;
  uint64_t arrows_plan_ = 0;
  ColorScale fill_scale_;
};

/// The gridworld's script commands, acting on `task` (null: only for their names and arguments).
CommandTable GridworldCommandTable(GridworldTask* task);

/// The registry's factory (tasks/registry.h).
std::unique_ptr<Task> MakeGridworldTask();

}  // namespace apprentice::tasks::gridworld
