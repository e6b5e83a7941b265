#pragma once
// A task as every host drives it (docs/architecture.md, "The Task"): its document (world +
// demonstrations) with undo and files, the scene it draws onto an engine::DrawList, the mouse and
// keyboard input of its tools, the learning runs it builds, the capabilities it offers to
// imitation learning, its script commands and its section of the report.
//
// A task calls no ImGui and no GL: the workbench's scene view hands it pointer events in world
// coordinates and the keys held this frame, so the same task is driven by a person, a script or a
// unit test, and the conformance suite (tests/tasks/conformance_test.cpp) runs over every
// registered task (tasks/registry.h). Where a task needs a side panel of its own, it registers
// ImGui views from tasks/NAME/views/ (gui/task_views.h). UI thread only; learner threads are
// reached through the runs it builds.

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "engine/draw_list.h"
#include "engine/imitation/environment.h"
#include "engine/input.h"
#include "engine/json_io.h"
#include "engine/learners/registry.h"
#include "engine/learners/run.h"
#include "engine/result.h"
#include "tasks/command_table.h"  // ParseNumber, the typed arguments of script commands

namespace apprentice::tasks {

using engine::KeyInput;

/// A file of the shipped assets/ folder: under $APPRENTICE_ASSETS when set, else under the source
/// tree's assets/ the program was built from ("parking_lot/training.json").
std::string AssetPath(const std::string& relative);

/// One entry of the scene's legend: a line or a dot in `color` (0xAABBGGRR) and what it means.
struct LegendEntry {
  uint32_t color = 0xff000000;
  std::string label;
  bool dot = false;  ///< a disc instead of a line
};

/// One entry of File ▸ New for a task: id (scripts: `open preset ID`) and label (menu).
struct TaskPreset {
  std::string id;
  std::string label;
};

/// What a host lends a task, each part optional: the line of its status bar where the task's
/// messages show ("opened …", errors), and word of each document change as it happens (a host
/// also polls DocumentVersion() once a frame; the hook lets it act within the change, e.g. stop a
/// learning run before the message that follows the edit).
struct TaskHost {
  std::function<void(const std::string& text, bool error)> say;
  std::function<void()> document_changed;
  /// A person or a script set by hand what the scene shows of learning (e.g. what-if weights):
  /// the host stops showing the learner's (ShowLearning's scene_follows becomes false).
  std::function<void()> scene_taken_over;
};

/// How the scene view hosts a task's world.
struct SceneOptions {
  float bottom_margin_lines = 2.6f;  ///< room under the world for the legend, in lines of text
  bool left_drag_pans = false;       ///< the left button pans (a pan tool), not only right/middle
};

/// See the file comment.
class Task {
 public:
  virtual ~Task() = default;

  /// "parking-lot", "terrain" (scripts: `task ID`); the registry's id (tasks/registry.h).
  virtual std::string Id() const = 0;

  // ---- document and files ----
  /// The world's name (window title, caption, default file names).
  virtual std::string DocumentName() const = 0;
  /// True when the document differs from what was last opened or saved.
  virtual bool Dirty() const = 0;
  /// The world file the document came from or was saved to ("" for a preset never saved).
  virtual std::string Path() const = 0;
  virtual std::string DemonstrationsPath() const = 0;
  virtual std::vector<TaskPreset> Presets() const = 0;
  /// Each of these fails with a message naming the file and what is wrong, and then keeps the
  /// current document; saves are atomic.
  virtual Status OpenPreset(const std::string& id) = 0;
  virtual Status Open(const std::string& path) = 0;
  virtual Status Save(const std::string& path) = 0;
  virtual Status OpenDemonstrations(const std::string& path) = 0;
  virtual Status SaveDemonstrations(const std::string& path) = 0;
  /// The endings of the files Open (`demonstrations` false) or OpenDemonstrations takes and the
  /// saves write, e.g. {".json"}: what a file chooser lists for this task.
  virtual std::vector<std::string> FileExtensions(bool demonstrations) const {
    (void)demonstrations;
    return {".json"};
  }
  virtual bool CanUndo() const = 0;
  virtual bool CanRedo() const = 0;
  virtual std::string UndoLabel() const = 0;
  virtual std::string RedoLabel() const = 0;
  virtual bool Undo() = 0;
  virtual bool Redo() = 0;
  /// Increments whenever the world or the demonstrations change; a learning run built from an
  /// older version is stopped and marked stale (Learning::DocumentChanged).
  virtual uint64_t DocumentVersion() const = 0;
  /// A hash of the document's content (the world and the demonstrations, what Save writes), equal
  /// whenever the content is: an undo back to the document a learning run learned on makes the run
  /// current again (Learning::DocumentChanged). nullopt, the default: the task cannot tell, so
  /// every new DocumentVersion counts as another document (a run, once stale, stays stale).
  virtual std::optional<uint64_t> ContentHash() const { return std::nullopt; }

  // ---- edits without a pointer (the conformance suite, fuzzers, scripts) ----
  /// The kinds of edit this task's tools make ("add-parked-car", "brush", "waypoint", …), one per
  /// tool family, so a host that knows nothing of the task can drive each of them. Script commands
  /// (Command) are no substitute: their arguments are task-specific (a point on this map, a goal
  /// of this lot), so a generic driver cannot write a valid one. Every registered task should
  /// list at least one kind; the conformance suite fails a task that lists none.
  virtual std::vector<std::string> EditKinds() const { return {}; }
  /// Makes one edit of `kind` on the current document as its tool would (one undo step, labelled;
  /// the document Dirty and its version changed); `seed` picks where, deterministically, among
  /// the places where the edit keeps the document valid. Fails with a message, changing nothing,
  /// when the kind is unknown or does not apply to this document (deleting a demonstration where
  /// there is none).
  virtual Status ApplyEdit(const std::string& kind, uint64_t seed) {
    (void)seed;
    return Error{Id() + ": no edit \"" + kind + "\" (this task lists no edit kinds)"};
  }

  // ---- the scene ----
  /// The world box the camera fits: {lo, hi} in world units.
  virtual std::array<engine::Vec2, 2> Bounds() const = 0;
  /// Everything the scene shows except the learned behaviour (the world, demonstrations, the
  /// car or robot, tool previews). Called every frame: cache what does not change.
  virtual void Draw(engine::DrawList* out) = 0;
  /// The learned behaviour at the timeline's iteration `record` of `run` (the planned path of
  /// that iteration's weights): drawn when View ▸ "learned path" is on and the run is current.
  virtual void DrawLearned(const learners::LearnerRun& run, const learners::RecordPtr& record, engine::DrawList* out) {
    (void)run, (void)record, (void)out;
  }
  /// Instead of Draw: cached layers painted one over the other, each in its own painter's order
  /// (fields, polygons, discs, segments, polylines, text), so that one layer's text stays under the
  /// next one's shapes; `pixels_per_unit` is the camera's zoom. False: the task draws with Draw.
  virtual bool DrawLayers(float pixels_per_unit, std::vector<const engine::DrawList*>* layers) {
    (void)pixels_per_unit, (void)layers;
    return false;
  }
  /// How the scene view frames the world and treats the left button (read every frame).
  virtual SceneOptions Scene() const { return {}; }
  /// One line over the scene: "training · 40×30 m · nice demonstrations".
  virtual std::string Caption() const = 0;
  /// What the colours of the scene mean now, drawn in one row under the world (empty: none).
  /// `learned` says whether DrawLearned's drawing is shown this frame.
  virtual std::vector<LegendEntry> Legend(bool learned) const {
    (void)learned;
    return {};
  }
  /// The status bar's left part: what is under the pointer, the tool.
  virtual std::string StatusText() const = 0;

  // ---- input: world coordinates; the scene view calls these ----
  virtual void PointerDown(engine::Vec2 p, const KeyInput& keys) = 0;
  virtual void PointerDrag(engine::Vec2 p, const KeyInput& keys) = 0;
  virtual void PointerUp(engine::Vec2 p, const KeyInput& keys) = 0;
  /// The pointer over the scene (nullopt: elsewhere).
  virtual void Hover(std::optional<engine::Vec2> p) = 0;
  /// The keys this frame (while the scene may take them) and the frame's time step.
  virtual void Keys(const KeyInput& keys, double dt) = 0;
  /// Every frame, keys or not: simulation, replay, animation.
  virtual void Tick(double dt) = 0;
  /// True while Tick moves something on screen (a drive, a replay, a crossing): the window then
  /// draws every frame; otherwise it waits for input and redraws a few times a second.
  virtual bool Animating() const { return true; }
  /// Rows of the keyboard-shortcut overlay (F1): {"← ↑ → ↓", "drive"}, … (the workbench adds its
  /// own: L/K, zoom and pan, undo, files, text size).
  virtual std::vector<std::pair<std::string, std::string>> KeyHelp() const { return {}; }

  // ---- learning ----
  /// The learners the Learn tab offers (the first is the default).
  virtual std::vector<learners::LearnerInfo> Learners() const = 0;
  /// Builds a run of learner `info` with `params` on the current document (not started), with
  /// run->document_version = DocumentVersion(); fails with a message a teacher can act on (no
  /// demonstrations, a goal the planner cannot reach, …).
  virtual Result<learners::BuiltRun> BuildRun(const learners::LearnerInfo& info, const learners::ParamValues& params) = 0;

  /// Once a frame while the task is active, after the host's learning picked up its snapshots:
  /// the run (null: none), the record its timeline selects (null: none) and whether the scene shows
  /// what was learned there (the Learn tab's "Scene shows the learned weights"); `refresh`: show
  /// the record again even when it is the one shown last (a new run, following switched back on).
  virtual void ShowLearning(const learners::LearnerRun* run, const learners::RecordPtr& record, bool scene_follows,
                            bool refresh) {
    (void)run, (void)record, (void)scene_follows, (void)refresh;
  }
  /// A person or a script ran (`run`) or stepped the learner: true when the host should turn on its
  /// "learned path" overlay (the default); a task that shows learning its own way returns false.
  virtual bool LearningStarted(bool run, bool scene_follows) {
    (void)run, (void)scene_follows;
    return true;
  }
  /// The path `learned` (of a run this task built) takes from the world's start, a mixture shown by
  /// its representative policy: the learned path at the timeline and Compare's paths (the host's
  /// Learning caches them). nullopt: the task has no such paths.
  virtual std::optional<learners::LearnedPath> LearnedPathOf(const learners::LearnerRun& run,
                                                             const learners::LearnedResult& learned) const {
    (void)run, (void)learned;
    return std::nullopt;
  }
  /// The path of one of `run`'s policies (index `index`), named `label` in the legend.
  virtual std::optional<learners::LearnedPath> PolicyPathOf(const learners::LearnerRun& run, const engine::Policy* policy,
                                                            int index, std::string label) const {
    (void)run, (void)policy, (void)index, (void)label;
    return std::nullopt;
  }
  /// A path of LearnedPathOf or PolicyPathOf as report.json lists its states (the gridworld: its
  /// cells as [x, y]); nullopt when the task has no such paths.
  virtual std::optional<engine::Json> PathStatesJson(const learners::LearnerRun& run, const learners::LearnedPath& path) const {
    (void)run, (void)path;
    return std::nullopt;
  }
  /// The switch for drawing Compare's learned paths in the scene (null: the task draws none).
  virtual bool* ComparedPathsSwitch() { return nullptr; }
  /// A digest of the world for a learning-result file ("" when the task has none).
  virtual std::string DocumentDigest() const { return ""; }
  /// Blocks until background work that changes what the scene shows is done (scripts, before a
  /// screenshot or a report); false on timeout.
  virtual bool WaitForBackground(double seconds) {
    (void)seconds;
    return true;
  }

  // ---- autosave (the workbench's recovery folder, gui/autosave.h); optional ----
  /// True when the task writes recovery copies (WriteRecoveryCopy) and opens them (OpenRecovered).
  virtual bool Autosaves() const { return false; }
  /// Writes the document to `world_path` and `demos_path` (atomically, each) without changing its
  /// files, its saved state or its undo history.
  virtual Status WriteRecoveryCopy(const std::string& world_path, const std::string& demos_path) const {
    (void)world_path, (void)demos_path;
    return Error{"this task keeps no autosave"};
  }
  /// Opens what WriteRecoveryCopy wrote, replacing the document: it stays unsaved (dirty) and
  /// remembers `original_path` (the file the work belonged to, "" for none) for Save.
  virtual Status OpenRecovered(const std::string& world_path, const std::string& demos_path,
                               const std::string& original_path) {
    (void)world_path, (void)demos_path, (void)original_path;
    return Error{"this task keeps no autosave"};
  }
  /// One line on the document for the recovery question: "toy-navigation · 2 demonstration(s)".
  virtual std::string Summary() const { return DocumentName(); }
  /// Unsaved work a recovery copy would keep: Dirty(), or work in progress that is not in the
  /// document yet (the parking lot's drive, the terrain's labels being placed).
  virtual bool HasUnsavedWork() const { return Dirty(); }
  /// Changes whenever what WriteRecoveryCopy writes changes (the document, and the work in
  /// progress HasUnsavedWork counts): the autosaver writes again only when it did.
  virtual uint64_t RecoveryVersion() const { return DocumentVersion(); }

  // ---- imitation learning (engine/imitation/environment.h); each one optional ----
  /// A new environment on the current document (null: the task offers none).
  virtual std::unique_ptr<imitation::Environment> MakeEnvironment() const { return nullptr; }
  /// The task's algorithmic supervisor for environments MakeEnvironment made (null: none).
  virtual std::unique_ptr<imitation::Expert> MakeExpert() const { return nullptr; }
  /// How a person's keys become the environment's actions (null: none).
  virtual const imitation::HumanControl* Human() const { return nullptr; }

  // ---- scripts and the report ----
  /// A script command of this task (docs/workbench.md), tried before the general ones: nullopt
  /// when `words` is not one of its commands. Commands that need frames to pass return and let
  /// the script's own `frames N` run them.
  virtual std::optional<Status> Command(const std::vector<std::string>& words, const CommandPaths& paths) = 0;
  /// The table of this task's commands when it has one (`commands` lists it after the general ones).
  virtual const CommandTable* Commands() const { return nullptr; }
  /// A value `expect WHAT VALUE` compares (demos, undo, tool, fill, recording); nullopt: none.
  virtual std::optional<std::string> ExpectValue(const std::string& what) const {
    (void)what;
    return std::nullopt;
  }
  /// One frame of `bench N replan`: change what the task plans in the background.
  virtual void BenchReplanStep(int frame) { (void)frame; }
  /// This task's section of report.json.
  virtual engine::Json Report() const = 0;

  // ---- the host ----
  /// The host's hooks (a task that reports through its own StatusText needs none).
  void SetHost(TaskHost host) { host_ = std::move(host); }

 protected:
  const TaskHost& host() const { return host_; }

 private:
  TaskHost host_;
};

}  // namespace apprentice::tasks
