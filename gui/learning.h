#pragma once
// The workbench's learning session (no ImGui here): the chosen learner and its declared
// parameters, the current run on a LearnerRunner (its own thread; the UI never waits on it), the
// timeline's selected iteration, Teach mode, and Compare (several learners on the same
// demonstrations, run one after another so the two cores stay free for the UI).
//
// A run is written against learners::Planner + μ_E (LearnerRun), so any task plugs in by building
// a LearnerRun (Task::BuildRun); the task follows its runs' policies in its world (SetPaths).
// Thread contract: UI thread only; the learner threads are reached only through their runners'
// immutable snapshots.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/learners/learner.h"
#include "engine/learners/learner_runner.h"
#include "engine/learners/metrics.h"
#include "engine/learners/planner.h"
#include "engine/learners/registry.h"
#include "engine/learners/run.h"
#include "engine/mdp.h"
#include "engine/result.h"
#include "engine/trajectory.h"
#include "tasks/task.h"

namespace apprentice::gui {

using learners::BuiltRun;
using learners::LearnedPath;
using learners::LearnerRun;
using learners::RecordPtr;
using learners::BuildRegistryLearner;
using learners::StartRun;

/// What the workspace hands Learning to build a run of one learner on its current document (the
/// active task's BuildRun).
using RunBuilder = std::function<Result<BuiltRun>(const learners::LearnerInfo& info, const learners::ParamValues& params)>;
/// A few plain-language sentences on what the learner did in `record` (Teach mode): the learner's
/// own LearnerInfo::explain, or learners::GenericExplanation when it has none. `previous` is the
/// record before it (null for the first).
std::string ExplainIteration(const learners::LearnerInfo& info, const learners::IterationRecord& record,
                             const learners::IterationRecord* previous,
                             const std::vector<std::string>& feature_names, const Eigen::VectorXd& mu_expert);
/// One line for the scene's Teach banner: "Iteration 3 · projection: μ̄ moved toward μ_E (c = 0.42)"
/// (the phrase is the learner's LearnerInfo::caption, "one iteration" without one) and, when there
/// is a previous record, "margin 0.041 → 0.029" (the records' objective).
/// Two lines separated by '\n'. Written in the plots' markup (PlotText): '_' only as a subscript
/// ("μ_E"), a combining macron for μ̄; objective names read with spaces ("grad norm").
std::string CaptionIteration(const learners::LearnerInfo& info, const learners::IterationRecord& record,
                             const learners::IterationRecord* previous);
/// "path +0.12, grass −0.30, …" (the largest |v| first when there are more than six;
/// learners::FormatVector).
std::string FormatVector(const std::vector<std::string>& names, const Eigen::VectorXd& v);

/// See the file comment. UI thread only.
class Learning {
 public:
  Learning();
  ~Learning();
  Learning(const Learning&) = delete;
  Learning& operator=(const Learning&) = delete;

  // ---- the learner and its parameters ----
  /// The learners offered: those the task's Capabilities meet (every tabular learner until the
  /// workspace sets the active task's, already filtered). Selects the first when the current
  /// learner is not among them. Resets the run, unless `keep_run` (the same task opened another
  /// document, which offers other learners: the run stays, stale, its records readable).
  void SetCatalog(std::vector<learners::LearnerInfo> catalog, bool keep_run = false);
  const std::vector<learners::LearnerInfo>& catalog() const { return catalog_; }
  /// The catalog's entry for `id`, or null.
  const learners::LearnerInfo* Find(const std::string& id) const;
  /// The catalog's entry for the run's learner (a bare entry with its id when the catalog has
  /// none: generic Teach words, no π(0), a new μ per step).
  const learners::LearnerInfo& RunInfo(const LearnerRun& run) const;
  /// The catalog's ids, "a, b, c" (for messages).
  std::string CatalogIds() const;
  const learners::LearnerInfo& info() const { return *info_; }
  /// Picks a learner; its parameters go back to their defaults. Fails on an unknown id.
  Status SelectLearner(const std::string& id);
  const learners::ParamValues& params() const { return params_; }
  /// Sets one parameter (checked against its declaration; a bad value changes nothing).
  Status SetParam(const std::string& name, double value);
  /// Parses `text` for the parameter, then SetParam.
  Status SetParamText(const std::string& name, const std::string& text);

  // ---- control: the document is the one the workspace holds now ----
  /// Starts a new run (or resumes a paused, current one). In Teach mode it runs one iteration.
  Status Run(const RunBuilder& build);
  /// One iteration (starting a paused run first when there is none or it is stale).
  Status Step(const RunBuilder& build);
  void Pause();
  /// Cancels the learner thread; the records so far stay on the timeline.
  void Cancel();
  /// Cancels and forgets the run (and the comparison).
  void Reset();
  /// Starts a run built elsewhere (other tasks, tests): stops the current one first.
  void Start(std::unique_ptr<LearnerRun> run, std::unique_ptr<learners::Learner> learner, bool paused);

  // ---- per frame ----
  /// Takes every runner's newest snapshot (never blocks), moves the timeline along when it
  /// follows the newest iteration, starts the next comparison run when one is done.
  void Update();
  /// The document changed (edit, undo, open) to `version`, whose content hashes to `content`
  /// (Task::ContentHash; nullopt: the task cannot tell) after `previous`. A current run built from
  /// an older version is paused and marked stale (it learned on `previous`); a stale run whose
  /// content comes back (Undo of the edit that staled it) is current again, paused where it was,
  /// its records and the scene's learned reward valid for this version. Comparison runs stop.
  void DocumentChanged(uint64_t version, std::optional<uint64_t> content = std::nullopt,
                       std::optional<uint64_t> previous = std::nullopt);

  // ---- what the views read ----
  bool HasRun() const { return run_ != nullptr; }
  const LearnerRun* run() const { return run_.get(); }
  learners::RunnerState state() const;
  /// The run's records (empty without a run).
  const std::vector<RecordPtr>& records() const;
  int64_t version() const { return run_ && run_->snapshot ? run_->snapshot->version : 0; }
  /// The timeline: index into records(), −1 when there are none.
  int selected() const;
  /// Moves the timeline (clamped); it stops following the newest unless k is the last.
  void Select(int k);
  /// Follows the newest iteration again.
  void SelectLast();
  bool follows_newest() const { return follow_newest_; }
  /// The record at the timeline, or null.
  RecordPtr SelectedRecord() const;
  /// Learned weights at the selected iteration (empty when none).
  Eigen::VectorXd SelectedWeights() const;
  /// The record whose weights the scene (reward, arrows) and the Weights bars show: the selected
  /// one, except at the iteration where a mixture learner stopped without planning (Abbeel & Ng
  /// once μ̄ reaches μ_E: its w is ≈ 0 and says nothing). There the learner's answer is its
  /// mixture, shown by its representative policy — the one closest to μ_E (Abbeel & Ng's
  /// alternative to drawing from the mixture), else the largest λ — and the weights that policy was
  /// planned under. Null without a record.
  RecordPtr SceneRecord() const;
  /// When SceneRecord() is not the selected record, one line saying so ("Converged in iteration 5:
  /// the answer is a mixture of 5 policies; shown π(3), closest to μ_E, and its weights w(3)");
  /// "" otherwise.
  std::string SceneNote() const;
  /// One line for the status: "projection: running, iteration 7 of 30 — margin 0.0123".
  std::string StatusLine() const;
  /// True while the document differs from the one the run learned on (the run is paused).
  bool stale() const { return stale_; }
  /// Iterations done against the budget: the last record's number for a learner whose record 0 is
  /// the random π(0) before the budget's RL calls (LearnerInfo::random_first_iteration: Abbeel &
  /// Ng), else the number of records.
  int IterationsDone() const;
  /// IterationsDone() / the budget, in [0, 1].
  float Progress() const;
  /// The Teach explanation of the selected iteration ("" without one).
  std::string Explanation() const;
  /// The Teach banner's caption of the selected iteration (CaptionIteration; "" without one).
  std::string TeachCaption() const;
  /// The learned behaviour's path at the timeline's iteration, for the scene's "learned path"
  /// overlay: the policy found in that iteration when the learner keeps one per iteration
  /// (LearnerInfo::policy_per_iteration: Abbeel & Ng, MWAL; at the iteration where Abbeel & Ng stop, which plans nothing, the learned mixture's
  /// policy, Task::LearnedPathOf), else its latest policy (MaxEnt, MMP). Empty without a task
  /// that follows policies (SetPaths) or without a policy.
  /// Computed on first use after the snapshot or the timeline changed (O(states)), then cached.
  const LearnedPath& SelectedPath() const;
  /// Metrics of a run's learned result (ComputeMetrics); computed once the run has stopped
  /// moving, cached per snapshot; an Error says why there are none.
  Result<learners::LearnedMetrics> Metrics(const LearnerRun& run) const;

  // ---- pace: iterations one can watch ----
  /// Iterations per second while playing; 0: as fast as the learner goes (Run resumes the thread).
  double pace() const { return pace_; }
  void SetPace(double iterations_per_second) { pace_ = iterations_per_second < 0 ? 0.0 : iterations_per_second; }
  /// Playing: one iteration every 1/pace seconds (of Tick's clock), started by Run when a pace is
  /// set, or by SetAutoPlay (Teach's auto-play); it stops at Pause, Cancel, Reset, a stale run or
  /// the learner's end.
  bool playing() const { return playing_; }
  /// Auto-play (Teach): steps the run at the pace (1 per second when none is set), starting one
  /// when there is none or it is stale. Off: pauses after the current iteration.
  Status SetAutoPlay(bool on, const RunBuilder& build);
  /// Advances the pace's clock by `dt` seconds (the frame's time; fixed headless, so scripts
  /// repeat) and, while playing, asks for the next iteration when it is due and the previous one
  /// has been published.
  void Tick(double dt);

  // ---- Teach mode and the scene ----
  bool teach() const { return teach_; }
  void SetTeach(bool on);
  /// The scene (reward heatmap, policy arrows) shows the learned weights of the selected
  /// iteration instead of the hand-set what-if weights.
  bool scene_follows() const { return scene_follows_; }
  void SetSceneFollows(bool on) { scene_follows_ = on; }

  // ---- Compare ----
  /// Builds one run per learner id (each with its default parameters, the current learner with
  /// the form's) on the current demonstrations and runs them one after another.
  Status StartCompare(const std::vector<std::string>& ids, const RunBuilder& build);
  const std::vector<std::unique_ptr<LearnerRun>>& compare() const { return compare_; }
  /// True while a comparison run is still to start or running.
  bool CompareBusy() const;
  void ClearCompare();

  // ---- scripts and tests (these block; never call them from a frame) ----
  /// Runs exactly `n` more iterations (fewer when the learner ends), waiting for each; the run is
  /// paused afterwards. Fails on a timeout or when the learner fails.
  Status StepAndWait(int n, double seconds, const RunBuilder& build);
  /// Runs until the learner ends (finished, failed, stopped) or `seconds` pass.
  Status WaitFinished(double seconds);
  /// Waits until every comparison run has ended.
  Status WaitCompare(double seconds);
  /// The runner's WaitForNewer (tests of "one frame" latency).
  std::shared_ptr<const learners::LearnerSnapshot> WaitForNewer(int64_t version, double seconds) const;

  /// The task whose runs these are: it follows their policies in its world (SelectedPath, Compare's
  /// paths; Task::LearnedPathOf). Null: no paths.
  void SetPaths(const tasks::Task* task) {
    paths_ = task;
    path_snapshot_.reset(), path_selected_ = -2;
  }

 private:
  const tasks::Task* paths_ = nullptr;
  // SelectedPath's cache: the snapshot and timeline position it was computed for
  mutable LearnedPath selected_path_;
  mutable std::shared_ptr<const learners::LearnerSnapshot> path_snapshot_;
  mutable int path_selected_ = -2;
  Status EnsureRun(const RunBuilder& build, bool paused);
  static bool Ended(learners::RunnerState s);

  std::vector<learners::LearnerInfo> catalog_;
  mutable learners::LearnerInfo unlisted_;  // RunInfo's entry for a learner the catalog lacks
  const learners::LearnerInfo* info_;  // into catalog_
  learners::ParamValues params_;
  std::unique_ptr<LearnerRun> run_;
  std::vector<std::unique_ptr<LearnerRun>> compare_;
  size_t compare_next_ = 0;  // the next comparison run to start
  std::vector<std::unique_ptr<learners::Learner>> compare_learners_;  // built, not yet started
  int selected_ = -1;
  bool follow_newest_ = true;
  bool stale_ = false;
  std::optional<uint64_t> run_content_;  // the content the run learned on, once it went stale (DocumentChanged)
  bool teach_ = false;
  double pace_ = 0.0;
  bool playing_ = false;
  double play_clock_ = 0.0;        // seconds since the last paced step
  int64_t play_waits_for_ = -1;    // the snapshot version before the last paced step: none newer yet
  bool scene_follows_ = true;
  struct MetricsCache {
    const LearnerRun* run = nullptr;
    int64_t version = -1;
    Result<learners::LearnedMetrics> value = Error{"not computed"};
  };
  mutable std::vector<MetricsCache> metrics_cache_;
};

}  // namespace apprentice::gui
