#include "gui/learning.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "engine/learners/explain.h"
#include "engine/learners/tabular_planner.h"


namespace apprentice::gui {

namespace ln = learners;

namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::chrono::milliseconds Millis(double seconds) {
  return std::chrono::milliseconds(static_cast<int64_t>(std::max(0.0, seconds) * 1000.0));
}

// before a task sets its catalog: what a tabular MDP with loss-augmented planning and indicator
// features offers, so every engine learner
ln::Capabilities TabularCapabilities() {
  ln::Capabilities c;
  c.has_mdp = true;
  c.loss_augmented = true;
  c.features_more_is_better = true;
  return c;
}

}  // namespace

std::string FormatVector(const std::vector<std::string>& names, const Eigen::VectorXd& v) {
  return ln::FormatVector(names, v);
}

std::string ExplainIteration(const ln::LearnerInfo& info, const ln::IterationRecord& r, const ln::IterationRecord* previous,
                             const std::vector<std::string>& names, const Eigen::VectorXd& mu_expert) {
  if (info.explain) return info.explain(r, previous, names, mu_expert);
  return ln::GenericExplanation(r, names, mu_expert);
}

std::string CaptionIteration(const ln::LearnerInfo& info, const ln::IterationRecord& r, const ln::IterationRecord* previous) {
  const std::string what = info.caption ? info.caption(r, previous) : "one iteration";
  std::string s = "Iteration " + std::to_string(r.iteration) + " · " + info.id + ": " + what;
  std::string objective = r.objective_name;  // "grad_norm" reads "grad norm" (and '_' stays markup)
  std::replace(objective.begin(), objective.end(), '_', ' ');
  if (previous && previous->objective_name == r.objective_name)
    s += "\n" + objective + " " + Num(previous->objective) + " → " + Num(r.objective);
  else
    s += "\n" + objective + " " + Num(r.objective);
  if (r.converged) s += "  (converged: stop)";
  return s;
}

Learning::Learning()
    : catalog_(ln::DefaultRegistry().Offered(TabularCapabilities())),
      info_(Find(ln::DefaultRegistry().Preferred()) ? Find(ln::DefaultRegistry().Preferred()) : &catalog_.front()),
      params_(ln::DefaultParams(*info_)) {}

Learning::~Learning() = default;  // the runs' runners join their threads

void Learning::SetCatalog(std::vector<ln::LearnerInfo> catalog, bool keep_run) {
  if (catalog.empty()) catalog = ln::DefaultRegistry().Offered(TabularCapabilities());
  const std::string current = info_->id;
  if (keep_run && run_) {
    playing_ = false;
    if (run_->runner) run_->runner->Stop();
    ClearCompare();
  } else {
    Reset();
  }
  catalog_ = std::move(catalog);
  info_ = Find(current);
  if (!info_) {
    info_ = &catalog_.front();
    params_ = ln::DefaultParams(*info_);
  }
}

const ln::LearnerInfo* Learning::Find(const std::string& id) const {
  for (const ln::LearnerInfo& info : catalog_)
    if (info.id == id) return &info;
  return nullptr;
}

const ln::LearnerInfo& Learning::RunInfo(const LearnerRun& run) const {
  if (const ln::LearnerInfo* info = Find(run.learner_id)) return *info;
  unlisted_ = ln::LearnerInfo{};
  unlisted_.id = run.learner_id;
  return unlisted_;
}

std::string Learning::CatalogIds() const {
  std::string ids;
  for (const ln::LearnerInfo& info : catalog_) ids += (ids.empty() ? "" : ", ") + info.id;
  return ids;
}

Status Learning::SelectLearner(const std::string& id) {
  const ln::LearnerInfo* info = Find(id);
  if (!info) return Error{"unknown learner \"" + id + "\" (" + CatalogIds() + ")"};
  info_ = info;
  params_ = ln::DefaultParams(*info_);
  return Status::Ok();
}

Status Learning::SetParam(const std::string& name, double value) {
  ln::ParamValues next = params_;
  next[name] = value;
  if (Status s = ln::CheckParams(*info_, next); !s) return s;
  params_ = std::move(next);
  return Status::Ok();
}

Status Learning::SetParamText(const std::string& name, const std::string& text) {
  const ln::ParamSpec* spec = info_->Param(name);
  if (!spec) return ln::CheckParams(*info_, {{name, 0.0}});  // names the parameters it has
  Result<double> v = ln::ParseParam(*spec, text);
  if (!v) return v.error();
  return SetParam(name, *v);
}

bool Learning::Ended(ln::RunnerState s) {
  return s == ln::RunnerState::kFinished || s == ln::RunnerState::kFailed || s == ln::RunnerState::kStopped;
}

Status Learning::EnsureRun(const RunBuilder& build, bool paused) {
  // a current, paused run with the same learner and parameters continues; anything else starts afresh
  if (run_ && !stale_ && run_->learner_id == info_->id && run_->params == params_ && !Ended(state())) return Status::Ok();
  Result<BuiltRun> built = build(*info_, params_);
  if (!built) return built.error();
  Start(std::move(built->run), std::move(built->learner), paused);
  return Status::Ok();
}

void Learning::Start(std::unique_ptr<LearnerRun> run, std::unique_ptr<ln::Learner> learner, bool paused) {
  if (run_ && run_->runner) run_->runner->Stop();
  playing_ = false;
  run_ = std::move(run);
  StartRun(*run_, std::move(learner), paused);
  stale_ = false;
  run_content_.reset();
  selected_ = -1;
  follow_newest_ = true;
  Update();
}

Status Learning::Run(const RunBuilder& build) {
  if (teach_) return Step(build);
  if (pace_ > 0.0) return SetAutoPlay(true, build);  // one iteration now, the next ones at the pace
  if (Status s = EnsureRun(build, false); !s) return s;
  run_->runner->Resume();
  SelectLast();
  return Status::Ok();
}

Status Learning::Step(const RunBuilder& build) {
  if (Status s = EnsureRun(build, true); !s) return s;
  run_->runner->StepOnce();
  SelectLast();
  return Status::Ok();
}

void Learning::Pause() {
  playing_ = false;
  if (run_ && run_->runner) run_->runner->Pause();
}

Status Learning::SetAutoPlay(bool on, const RunBuilder& build) {
  if (!on) {
    Pause();
    return Status::Ok();
  }
  if (Status s = EnsureRun(build, true); !s) return s;
  run_->runner->Pause();  // a running thread goes back to one iteration at a time
  playing_ = true;
  play_clock_ = 1e9;  // the first iteration at once
  play_waits_for_ = -1;
  SelectLast();
  Tick(0.0);
  return Status::Ok();
}

void Learning::Tick(double dt) {
  if (!playing_) return;
  if (!run_ || !run_->runner || stale_) {
    playing_ = false;
    return;
  }
  const auto latest = run_->runner->Latest();
  if (Ended(latest->state)) {
    playing_ = false;
    return;
  }
  play_clock_ += dt;
  if (play_waits_for_ >= 0 && latest->version <= play_waits_for_) return;  // the last step is not published yet
  const double period = 1.0 / (pace_ > 0.0 ? pace_ : 1.0);
  if (play_clock_ + 1e-9 < period) return;
  play_waits_for_ = latest->version;
  play_clock_ = 0.0;
  run_->runner->StepOnce();
}

void Learning::Cancel() {
  playing_ = false;
  if (run_ && run_->runner) run_->runner->Stop();
  for (auto& c : compare_)
    if (c->runner) c->runner->Stop();
  compare_learners_.clear();
  compare_next_ = compare_.size();
  Update();
}

void Learning::Reset() {
  playing_ = false;
  if (run_ && run_->runner) run_->runner->Stop();
  run_.reset();
  ClearCompare();
  stale_ = false;
  run_content_.reset();
  selected_ = -1;
  follow_newest_ = true;
  metrics_cache_.clear();
}

void Learning::SetTeach(bool on) {
  teach_ = on;
  if (on) Pause();
}

void Learning::Update() {
  if (run_ && run_->runner) run_->snapshot = run_->runner->Latest();
  const int n = static_cast<int>(records().size());
  if (follow_newest_ || selected_ >= n) selected_ = n - 1;
  // Compare: one run at a time, so the UI keeps a core
  for (auto& c : compare_) {
    if (c->runner) c->snapshot = c->runner->Latest();
    // its rollout, once: the learned behaviour no longer changes
    if (!c->path_done && paths_ && c->snapshot && Ended(c->snapshot->state))
      if (std::optional<LearnedPath> path = paths_->LearnedPathOf(*c, c->snapshot->learned)) {
        c->path = std::move(*path);
        c->path_done = true;
      }
  }
  if (compare_next_ < compare_.size()) {
    const bool busy = compare_next_ > 0 && compare_[compare_next_ - 1]->runner &&
                      !Ended(compare_[compare_next_ - 1]->snapshot->state);
    if (!busy) {
      StartRun(*compare_[compare_next_], std::move(compare_learners_[compare_next_]), false);
      ++compare_next_;
    }
  }
}

void Learning::DocumentChanged(uint64_t version, std::optional<uint64_t> content, std::optional<uint64_t> previous) {
  if (run_ && run_->document_version != version) {
    if (!stale_) {
      // paused, not stopped: an Undo back to `previous` lets Teach's Next step go on where it was
      if (run_->runner) run_->runner->Pause();
      playing_ = false;
      stale_ = true;
      run_content_ = previous;
    } else if (content && run_content_ && *content == *run_content_) {
      stale_ = false;
      run_->document_version = version;
      run_content_.reset();
    }
  }
  for (auto& c : compare_)
    if (c->document_version != version && c->runner) c->runner->Stop();
  compare_learners_.clear();
  compare_next_ = compare_.size();
  Update();
}

ln::RunnerState Learning::state() const {
  return run_ && run_->snapshot ? run_->snapshot->state : ln::RunnerState::kIdle;
}

const std::vector<RecordPtr>& Learning::records() const {
  static const std::vector<RecordPtr> kNone;
  return run_ && run_->snapshot ? run_->snapshot->history : kNone;
}

int Learning::selected() const { return std::min(selected_, static_cast<int>(records().size()) - 1); }

void Learning::Select(int k) {
  const int n = static_cast<int>(records().size());
  if (n == 0) return;
  selected_ = std::clamp(k, 0, n - 1);
  // back at the newest iteration of a live run: follow it again
  follow_newest_ = selected_ == n - 1 && !Ended(state());
}

void Learning::SelectLast() {
  follow_newest_ = true;
  selected_ = static_cast<int>(records().size()) - 1;
}

const LearnedPath& Learning::SelectedPath() const {
  const int k = selected();
  const auto snapshot = run_ ? run_->snapshot : nullptr;
  if (snapshot && snapshot == path_snapshot_ && k == path_selected_) return selected_path_;
  path_snapshot_ = snapshot, path_selected_ = k;
  selected_path_ = LearnedPath{};
  if (!paths_ || !run_ || !snapshot || k < 0) return selected_path_;
  const auto& policies = run_->snapshot->learned.policies;
  if (policies.empty()) return selected_path_;
  // Abbeel & Ng and MWAL find one policy per iteration, π(k) in record k; the iteration where
  // Abbeel & Ng stop plans nothing, and shows the learned mixture's representative instead
  if (RunInfo(*run_).policy_per_iteration) {
    if (k < static_cast<int>(policies.size()) && records()[static_cast<size_t>(k)]->mu.size() > 0)
      selected_path_ = paths_->PolicyPathOf(*run_, policies[static_cast<size_t>(k)].get(), k,
                                            "π(" + std::to_string(k) + "), found in iteration " + std::to_string(k))
                           .value_or(LearnedPath{});
    else
      selected_path_ = paths_->LearnedPathOf(*run_, snapshot->learned).value_or(LearnedPath{});
  } else {
    const int last = static_cast<int>(policies.size()) - 1;
    const bool past = k + 1 < static_cast<int>(records().size());
    selected_path_ = paths_->PolicyPathOf(*run_, policies.back().get(), last,
                                          past ? "its latest policy (no policy is kept per iteration)" : "its policy")
                         .value_or(LearnedPath{});
  }
  return selected_path_;
}

RecordPtr Learning::SelectedRecord() const {
  const int k = selected();
  return k >= 0 ? records()[static_cast<size_t>(k)] : nullptr;
}

Eigen::VectorXd Learning::SelectedWeights() const {
  RecordPtr r = SelectedRecord();
  return r ? r->weights : Eigen::VectorXd();
}

namespace {

// the index of the policy that stands for a mixture (see Learning::SceneRecord), or −1: the
// closest single policy to μ_E, unless its record has no weights to show (π(0) is random), then
// the largest λ among the planned ones
int Representative(const ln::LearnedResult& learned, const std::vector<RecordPtr>& records) {
  auto shows = [&](int j) {
    return j > 0 && j < static_cast<int>(records.size()) && records[static_cast<size_t>(j)]->mu.size() > 0 &&
           records[static_cast<size_t>(j)]->weights.size() > 0 &&
           records[static_cast<size_t>(j)]->weights.cwiseAbs().maxCoeff() > 1e-12;
  };
  if (shows(learned.closest_single)) return learned.closest_single;
  int best = -1;
  for (int j = 0; j < static_cast<int>(learned.lambda.size()); ++j)
    if (shows(j) && (best < 0 || learned.lambda[j] > learned.lambda[best])) best = j;
  return best;
}

}  // namespace

RecordPtr Learning::SceneRecord() const {
  RecordPtr r = SelectedRecord();
  if (!r || r->mu.size() > 0 || !run_ || !run_->snapshot || !RunInfo(*run_).policy_per_iteration) return r;
  const int j = Representative(run_->snapshot->learned, records());
  return j >= 0 ? records()[static_cast<size_t>(j)] : r;
}

std::string Learning::SceneNote() const {
  RecordPtr selected = SelectedRecord(), shown = SceneRecord();
  if (!selected || selected == shown) return "";
  const ln::LearnedResult& learned = run_->snapshot->learned;
  const std::string j = std::to_string(shown->iteration);
  const bool closest = learned.closest_single == shown->iteration;
  char lambda[32] = "";
  if (shown->iteration < static_cast<int>(learned.lambda.size()))
    std::snprintf(lambda, sizeof lambda, ", λ = %.2f", learned.lambda[static_cast<Eigen::Index>(shown->iteration)]);
  const size_t n = learned.policies.size();
  return std::string(selected->converged ? "Converged" : "Stopped") + " in iteration " +
         std::to_string(selected->iteration) + ": the answer is a mixture of " + std::to_string(n) +
         (n == 1 ? " policy" : " policies") + "; shown π(" + j + ")" + (closest ? ", closest to μ_E" : ", largest λ") +
         lambda + ", and its weights w(" + j + ")";
}

int Learning::IterationsDone() const {
  if (!run_ || records().empty()) return 0;
  return RunInfo(*run_).random_first_iteration ? records().back()->iteration : static_cast<int>(records().size());
}

float Learning::Progress() const {
  if (!run_ || run_->budget <= 0) return 0.0f;
  if (state() == ln::RunnerState::kFinished) return 1.0f;
  return std::clamp(static_cast<float>(IterationsDone()) / static_cast<float>(run_->budget), 0.0f, 1.0f);
}

std::string Learning::StatusLine() const {
  if (!run_) return info_->id + ": not started — press Run";
  if (stale_) return run_->learner_id + ": stale — the world or the demonstrations changed, so the run is paused; Undo brings it back, Run learns again";
  std::string s = run_->learner_id + ": " + ln::RunnerStateName(state());
  if (state() == ln::RunnerState::kFailed && run_->snapshot) return s + " — " + run_->snapshot->status;
  const auto& history = records();
  if (history.empty()) return s + (state() == ln::RunnerState::kPaused ? " before the first iteration" : "");
  const ln::IterationRecord& last = *history.back();
  s += " · iteration " + std::to_string(last.iteration) + " · " + last.objective_name + " " + Num(last.objective);
  if (last.converged) s += " (converged)";
  return s;
}

std::string Learning::TeachCaption() const {
  RecordPtr r = SelectedRecord();
  if (!r || !run_) return "";
  const int k = selected();
  const ln::IterationRecord* prev = k > 0 ? records()[static_cast<size_t>(k - 1)].get() : nullptr;
  return CaptionIteration(RunInfo(*run_), *r, prev);
}

std::string Learning::Explanation() const {
  RecordPtr r = SelectedRecord();
  if (!r || !run_) return "";
  const int k = selected();
  const ln::IterationRecord* prev = k > 0 ? records()[static_cast<size_t>(k - 1)].get() : nullptr;
  return ExplainIteration(RunInfo(*run_), *r, prev, run_->feature_names, run_->mu_expert);
}

Result<ln::LearnedMetrics> Learning::Metrics(const LearnerRun& run) const {
  if (!run.snapshot) return Error{"not started"};
  if (run.snapshot->state == ln::RunnerState::kRunning || run.snapshot->state == ln::RunnerState::kIdle)
    return Error{"computed when the run stops"};
  if (!run.mdp) {
    // no MDP to evaluate a policy on (the parking lot, the terrain): the distance to μ_E of the
    // learned behaviour's μ as the learner measured it with its planner (Abbeel & Ng's mixture);
    // a learner whose records hold loss-augmented plans (MMP, HAL) reports none for its result
    const Eigen::VectorXd& mu = run.snapshot->learned.mu_mix;
    if (mu.size() == 0 || mu.size() != run.mu_expert.size())
      return Error{"none: this learner reports no μ of its result, and the task has no MDP to evaluate it on"};
    ln::LearnedMetrics m;
    m.mu_mix = mu;
    m.mu_distance_l2 = (run.mu_expert - mu).norm();
    m.mu_distance_linf = (run.mu_expert - mu).cwiseAbs().maxCoeff();
    return m;
  }
  for (MetricsCache& c : metrics_cache_)
    if (c.run == &run) {
      if (c.version != run.snapshot->version) {
        c.version = run.snapshot->version;
        c.value = ln::ComputeMetrics(*run.mdp, run.mu_expert, run.snapshot->learned, run.true_weights, run.scaled);
      }
      return c.value;
    }
  metrics_cache_.push_back({&run, run.snapshot->version,
                            ln::ComputeMetrics(*run.mdp, run.mu_expert, run.snapshot->learned, run.true_weights, run.scaled)});
  return metrics_cache_.back().value;
}

Status Learning::StartCompare(const std::vector<std::string>& ids, const RunBuilder& build) {
  if (ids.empty()) return Error{"compare needs at least one learner (" + CatalogIds() + ")"};
  std::vector<std::unique_ptr<LearnerRun>> runs;
  std::vector<std::unique_ptr<ln::Learner>> learners;
  for (const std::string& id : ids) {
    const ln::LearnerInfo* info = Find(id);
    if (!info) return Error{"unknown learner \"" + id + "\" (" + CatalogIds() + ")"};
    const ln::ParamValues params = id == info_->id ? params_ : ln::DefaultParams(*info);
    Result<BuiltRun> built = build(*info, params);
    if (!built) return Error{id + ": " + built.error().message};
    runs.push_back(std::move(built->run));
    learners.push_back(std::move(built->learner));
  }
  ClearCompare();
  compare_ = std::move(runs);
  compare_learners_ = std::move(learners);
  compare_next_ = 0;
  Update();
  return Status::Ok();
}

bool Learning::CompareBusy() const {
  if (compare_next_ < compare_.size()) return true;
  for (const auto& c : compare_)
    if (c->snapshot && !Ended(c->snapshot->state)) return true;
  return false;
}

void Learning::ClearCompare() {
  for (auto& c : compare_)
    if (c->runner) c->runner->Stop();
  std::erase_if(metrics_cache_, [&](const MetricsCache& m) {
    return std::any_of(compare_.begin(), compare_.end(), [&](const auto& c) { return c.get() == m.run; });
  });
  compare_.clear();
  compare_learners_.clear();
  compare_next_ = 0;
}

Status Learning::StepAndWait(int n, double seconds, const RunBuilder& build) {
  if (n < 1) return Error{"learn N needs N ≥ 1"};
  if (Status s = EnsureRun(build, true); !s) return s;
  const auto deadline = std::chrono::steady_clock::now() + Millis(seconds);
  for (int i = 0; i < n; ++i) {
    if (Ended(run_->runner->Latest()->state)) break;
    const int64_t v = run_->runner->Latest()->version;
    run_->runner->StepOnce();
    auto snap = run_->runner->WaitForNewer(v, std::chrono::duration_cast<std::chrono::milliseconds>(
                                                   deadline - std::chrono::steady_clock::now()));
    if (snap->version <= v) return Error{"the learner did not finish an iteration within " + Num(seconds) + " s"};
    if (snap->state == ln::RunnerState::kFailed) {
      Update();
      return Error{run_->learner_id + " " + snap->status};
    }
  }
  SelectLast();
  Update();
  return Status::Ok();
}

Status Learning::WaitFinished(double seconds) {
  if (!run_) return Error{"no learner has been started (learn run, learn N)"};
  if (!Ended(state())) run_->runner->Resume();
  const auto deadline = std::chrono::steady_clock::now() + Millis(seconds);
  for (;;) {
    auto snap = run_->runner->Latest();
    if (Ended(snap->state)) break;
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return Error{run_->learner_id + " did not finish within " + Num(seconds) + " s"};
    run_->runner->WaitForNewer(snap->version, left);
  }
  SelectLast();
  Update();
  if (state() == ln::RunnerState::kFailed) return Error{run_->learner_id + " " + run_->snapshot->status};
  return Status::Ok();
}

Status Learning::WaitCompare(double seconds) {
  const auto deadline = std::chrono::steady_clock::now() + Millis(seconds);
  for (;;) {
    Update();
    if (!CompareBusy()) return Status::Ok();
    if (std::chrono::steady_clock::now() >= deadline) return Error{"the comparison did not finish within " + Num(seconds) + " s"};
    for (auto& c : compare_)
      if (c->runner && c->snapshot && !Ended(c->snapshot->state)) c->runner->WaitForNewer(c->snapshot->version, std::chrono::milliseconds(200));
  }
}

std::shared_ptr<const ln::LearnerSnapshot> Learning::WaitForNewer(int64_t version, double seconds) const {
  if (!run_ || !run_->runner) return nullptr;
  return run_->runner->WaitForNewer(version, Millis(seconds));
}

}  // namespace apprentice::gui
