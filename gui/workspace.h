#pragma once
// The workbench's state and every operation on it that a menu, a shortcut, a view or a script
// can trigger: the active task's document (files, undo/redo, dirty), learning (gui/learning.h),
// the camera, the side panel's tabs, the status bar's message and the recent files. Each task's
// own state and operations live in its Task (tasks/task.h); nothing here calls ImGui or GL. UI
// thread only.

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/draw_list.h"
#include "gui/fleet_mode.h"
#include "gui/imitation.h"
#include "gui/learning.h"
#include "gui/render/camera.h"
#include "tasks/task.h"

namespace apprentice::gui {

using engine::KeyInput;
using tasks::CommandPaths;
using tasks::LegendEntry;
using tasks::ParseNumber;
using tasks::Task;
using tasks::TaskPreset;

/// The side panel's tabs.
enum class PanelTab { kEdit, kDemos, kWeights, kLearn, kView };

/// The Learn tab's inner tabs (kNone: leave the selection alone).
enum class LearnTab { kNone, kParameters, kWeights, kPlots, kCompare };

/// What the scene shows of learning, for every task (a task's own overlays are its own).
struct Overlays {
  bool learned_path = false;  ///< the learned behaviour's path at the timeline's iteration
};

/// A message for the status bar (errors stay until the next message).
struct Message {
  std::string text;
  bool error = false;
};

/// Presets offered in File ▸ New: id (scripts) and label (menu).
struct Preset {
  std::string id;
  std::string label;
};

/// See the file comment. UI thread only.
///
/// The workspace keeps one instance of each task visited (id → Task): switching away keeps a
/// task's document, unsaved changes included, until the program ends. The active task is never
/// null; the first registered task (tasks/registry.h) is active at start.
class Workspace {
 public:
  Workspace();
  ~Workspace();

  // ---- the task ----
  /// The active task (never null).
  Task* task() const { return task_; }
  Task& active() const { return *task_; }
  /// The instance of task `id` when it was visited, else null.
  Task* FindTask(const std::string& id) const;
  std::string TaskId() const { return task_->Id(); }
  /// Makes task `id` active, creating it on its first visit (the registry's factory): the learner
  /// catalog becomes the task's, the run is reset, the camera fits its world.
  Status SwitchTask(const std::string& id);
  /// Makes `session` the instance of its id and active (tests; null: back to the first registered task).
  void SetTask(std::unique_ptr<Task> session);
  /// Makes `session` the instance of its id without switching to it (a recovered autosave of a task
  /// not shown); when its id is the active task's, it becomes active as with SetTask.
  void KeepTask(std::unique_ptr<Task> session);
  /// Every task visited so far, the active one included (the autosaver keeps each one's work).
  std::vector<const Task*> VisitedTasks() const;
  std::string DocumentName() const { return active().DocumentName(); }
  bool CanUndo() const { return active().CanUndo(); }
  bool CanRedo() const { return active().CanRedo(); }
  std::string UndoLabel() const { return active().UndoLabel(); }
  std::string RedoLabel() const { return active().RedoLabel(); }
  /// Some task's document is unsaved (the active one or one switched away from).
  bool AnythingUnsaved() const;
  /// The active task's presets (File ▸ New).
  std::vector<Preset> TaskPresets() const;

  // ---- document and files ----
  /// True when the document differs from what was last opened or saved.
  bool Dirty() const { return active().Dirty(); }
  /// The scenario file the document came from or was saved to ("" for a preset never saved).
  std::string path() const { return active().Path(); }
  std::string demos_path() const { return active().DemonstrationsPath(); }
  /// Replaces the document by a preset of the active task.
  Status OpenPreset(const std::string& id);
  /// Loads a scenario; on failure the current document is kept and the error is returned.
  Status OpenScenario(const std::string& path);
  /// Saves the scenario atomically; on failure nothing is lost and the document stays unsaved.
  Status SaveScenario(const std::string& path);
  /// Loads demonstrations recorded in this world (replacing the list, undoably).
  Status OpenDemonstrations(const std::string& path);
  Status SaveDemonstrations(const std::string& path);
  /// Recently opened or saved scenario files, newest first.
  const std::deque<std::string>& recent() const { return recent_; }
  void SetRecent(std::deque<std::string> recent) { recent_ = std::move(recent); }
  bool Undo() { return active().Undo(); }
  bool Redo() { return active().Redo(); }
  /// Advances the active task by `dt` seconds (called every frame).
  void Tick(float dt) {
    active().Tick(dt);
    learning_.Tick(dt);  // the pace of a playing run
  }
  /// How often the window must draw with no input: kEveryFrame while something moves (a drive, a
  /// replay, an imitation run's robot), kWhileLearning while a learner iterates (its snapshots),
  /// else kIdle.
  enum class Pace { kIdle, kWhileLearning, kEveryFrame };
  Pace FramePace() const;
  /// Blocks until the active task's background work is done (Task::WaitForBackground), then
  /// updates (scripts, tests). False on timeout.
  bool WaitForPlan(double seconds);
  /// Call once per frame: picks up learning's snapshots and new plans.
  void Update();

  // ---- learning (gui/learning.h): the learner panel, timeline, Teach, Compare ----
  Learning& learning() { return learning_; }
  const Learning& learning() const { return learning_; }
  /// Run / Step on the current document (the first Run also shows the reward heatmap and arrows).
  Status LearnRun();
  Status LearnStep();
  /// Teach's auto-play on or off (Learning::SetAutoPlay with the active task's run builder).
  Status LearnAutoPlay(bool on);
  /// Scripts: exactly n more iterations, waiting for each.
  Status LearnIterations(int n, double seconds);
  Status Compare(const std::vector<std::string>& ids);
  /// The scene shows what was learned at the timeline's iteration (on) or the task's own state
  /// (off: e.g. the gridworld's what-if weights). Setting those by hand turns it off while a run exists.
  void SetSceneFollowsLearner(bool on);
  // ---- imitation learning (gui/imitation.h) ----
  /// The person at the keyboard that imitation runs are lent (Space takes over, the task's keys drive).
  KeyboardPerson& person() { return person_; }
  /// Fleet mode's session (gui/fleet_mode.h; inactive unless started).
  FleetMode& fleet() { return fleet_; }
  const KeyboardPerson& person() const { return person_; }
  /// Where the imitation learners and their runs come from (tests: a fake learner); the catalog
  /// is rebuilt, which resets the run.
  void SetImitationBackend(ImitationBackend backend);
  /// The environment steps per second of the next imitation run (the Learn tab's speed slider).
  double steps_per_second() const { return steps_per_second_; }
  void SetStepsPerSecond(double rate) { steps_per_second_ = rate; }
  /// The current run is an imitation learner's and it has not ended: the scene's keys go to the
  /// person, not to the task.
  bool ImitationActive() const;
  /// The run's iteration records as CSV (learners::SaveIterationRecordsCsv).
  Status ExportIterations(const std::string& path) const;
  /// The run as a learning-result file (learners::SaveLearningRun).
  Status SaveLearningResult(const std::string& path) const;

  // ---- view state ----
  Overlays& overlays() { return overlays_; }
  const Overlays& overlays() const { return overlays_; }
  PanelTab panel() const { return panel_; }
  /// Sets the tab the side panel shows; `force_panel` makes the next frame select it.
  void SetPanel(PanelTab tab) { panel_ = tab, force_panel_ = true; }
  bool TakeForcePanel() { bool f = force_panel_; force_panel_ = false; return f; }
  /// The Learn tab's inner tab a script asked for (selected on the next frame).
  LearnTab learn_tab() const { return learn_tab_; }
  void SetLearnTab(LearnTab tab) { learn_tab_ = tab, force_learn_tab_ = true; }
  bool TakeForceLearnTab() { bool f = force_learn_tab_; force_learn_tab_ = false; return f; }
  Camera2D& camera() { return camera_; }
  /// Asks the scene view to fit the world on its next frame.
  void RequestFit() { fit_requested_ = true; }
  bool TakeFitRequest() { bool f = fit_requested_; fit_requested_ = false; return f; }
  const Message& message() const { return message_; }
  void Say(std::string text, bool error = false) { message_ = {std::move(text), error}; }
  /// The active document's version (views cache on it).
  uint64_t document_version() const { return active().DocumentVersion(); }

 private:
  void Activate(Task* task);
  void Hook(Task* task);
  void DocumentChanged(Task* task);
  // tells Learning of the active task's new version, with its content before and after (Learning::DocumentChanged)
  void HearDocumentChange();
  void SceneTakenOver();
  void RememberRecent(const std::string& path);
  void RefreshCatalog(bool force);  // force: a new task (its entries differ even where the ids agree)
  RunBuilder Builder();

  std::map<std::string, std::unique_ptr<Task>> tasks_;  // every task visited, by id
  Task* task_ = nullptr;                                 // the active one, in tasks_
  uint64_t task_version_ = 0;  // the active task's DocumentVersion() Learning last heard of
  std::optional<uint64_t> task_content_;  // its ContentHash() then
  bool refresh_learning_ = true;  // ShowLearning's `refresh` on the next Update
  std::deque<std::string> recent_;

  KeyboardPerson person_;  // before learning_: outlives every run it is lent to
  FleetMode fleet_;
  ImitationBackend imitation_ = DefaultImitationBackend();
  double steps_per_second_ = 10.0;
  Learning learning_;

  Overlays overlays_;
  PanelTab panel_ = PanelTab::kWeights;
  bool force_panel_ = true;
  LearnTab learn_tab_ = LearnTab::kParameters;
  bool force_learn_tab_ = false;
  Camera2D camera_;
  bool fit_requested_ = true;
  Message message_;
};

}  // namespace apprentice::gui
