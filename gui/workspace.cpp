#include "gui/workspace.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "engine/learners/results_io.h"
#include "tasks/registry.h"

namespace apprentice::gui {

Workspace::Workspace() {
  (void)SwitchTask(tasks::Tasks().front().id);
  message_ = {};
  (void)OpenPreset(active().Presets().front().id);
}

Workspace::~Workspace() = default;

Task* Workspace::FindTask(const std::string& id) const {
  auto it = tasks_.find(id);
  return it == tasks_.end() ? nullptr : it->second.get();
}

void Workspace::Hook(Task* task) {
  tasks::TaskHost host;
  host.say = [this, task](const std::string& text, bool error) {
    if (task == task_) Say(text, error);
  };
  host.document_changed = [this, task] { DocumentChanged(task); };
  host.scene_taken_over = [this, task] {
    if (task == task_) SceneTakenOver();
  };
  task->SetHost(std::move(host));
}

Status Workspace::SwitchTask(const std::string& id) {
  if (task_ && id == task_->Id()) return Status::Ok();
  if (Task* kept = FindTask(id)) {
    Activate(kept);
    Say("back to the " + id + " · " + DocumentName());
    return Status::Ok();
  }
  const tasks::TaskInfo* info = tasks::FindTask(id);
  if (!info || !info->make) return Error{"unknown task \"" + id + "\" (" + tasks::TaskIds() + ")"};
  std::unique_ptr<Task> made = info->make();
  Task* task = made.get();
  Hook(task);
  tasks_[id] = std::move(made);
  Activate(task);
  message_ = {};  // a session reports its own state in the status bar; an old message would outlive its meaning
  return Status::Ok();
}

void Workspace::SetTask(std::unique_ptr<Task> session) {
  if (!session) {
    (void)SwitchTask(tasks::Tasks().front().id);
    return;
  }
  Task* task = session.get();
  Hook(task);
  tasks_[task->Id()] = std::move(session);
  task_ = nullptr;
  Activate(task);
  message_ = {};
}

void Workspace::KeepTask(std::unique_ptr<Task> session) {
  if (!session) return;
  if (session->Id() == TaskId()) return SetTask(std::move(session));
  Hook(session.get());
  tasks_[session->Id()] = std::move(session);
}

std::vector<const Task*> Workspace::VisitedTasks() const {
  std::vector<const Task*> out;
  for (const auto& [id, task] : tasks_) out.push_back(task.get());
  return out;
}

void Workspace::Activate(Task* task) {
  learning_.Reset();
  task_ = task;
  task_version_ = task_->DocumentVersion();
  task_content_ = task_->ContentHash();
  RefreshCatalog(true);
  learning_.SetPaths(task_);
  refresh_learning_ = true;
  RequestFit();
}

bool Workspace::AnythingUnsaved() const {
  for (const auto& [id, task] : tasks_)
    if (task->Dirty()) return true;
  return false;
}

std::vector<Preset> Workspace::TaskPresets() const {
  std::vector<Preset> out;
  for (const TaskPreset& p : active().Presets()) out.push_back({p.id, p.label});
  return out;
}

// the task's learners, then the imitation learners it is offered that it does not list itself
void Workspace::RefreshCatalog(bool force) {
  std::vector<learners::LearnerInfo> catalog = task_->Learners();
  if (imitation_.catalog) {
    for (learners::LearnerInfo& info : imitation_.catalog(*task_))
      if (std::none_of(catalog.begin(), catalog.end(), [&](const auto& c) { return c.id == info.id; }))
        catalog.push_back(std::move(info));
  }
  // the same learners: keep the run (an open marks it stale, as before)
  const auto& now = learning_.catalog();
  const bool same = now.size() == catalog.size() &&
                    std::equal(now.begin(), now.end(), catalog.begin(), [](const auto& a, const auto& b) { return a.id == b.id; });
  // (another document of the same task offering other learners keeps the run, stale)
  if (force || !same) learning_.SetCatalog(std::move(catalog), !force);
}

void Workspace::SetImitationBackend(ImitationBackend backend) {
  imitation_ = std::move(backend);
  RefreshCatalog(true);
}

Workspace::Pace Workspace::FramePace() const {
  // Fleet mode's robots and a run played at a pace (Teach's auto-play) move on the frame clock
  if (active().Animating() || ImitationActive() || fleet_.active() || learning_.playing()) return Pace::kEveryFrame;
  if (learning_.HasRun() && learning_.state() == learners::RunnerState::kRunning) return Pace::kWhileLearning;
  if (learning_.CompareBusy()) return Pace::kWhileLearning;
  return Pace::kIdle;
}

bool Workspace::ImitationActive() const {
  const LearnerRun* run = learning_.run();
  if (!run || !run->imitation || learning_.stale()) return false;
  const learners::RunnerState s = learning_.state();
  return s == learners::RunnerState::kRunning || s == learners::RunnerState::kPaused;
}

RunBuilder Workspace::Builder() {
  Task* session = task_;
  return [this, session](const learners::LearnerInfo& info, const learners::ParamValues& params) -> Result<BuiltRun> {
    if (info.requirements.environment && imitation_.build) {
      // a new run starts with the robot driving and the task's keys
      person_.Clear();
      person_.SetHuman(session->Human());
      return imitation_.build(*session, info, params, ImitationHost{&person_, steps_per_second_});
    }
    // Learning hears of every change first, so the run's content is the one it is built on
    if (session == task_ && session->DocumentVersion() != task_version_) HearDocumentChange();
    return session->BuildRun(info, params);
  };
}

Status Workspace::OpenPreset(const std::string& id) {
  if (Status s = active().OpenPreset(id); !s) return s;
  RefreshCatalog(false);  // an environment may come or go with the document
  RequestFit();
  return Status::Ok();
}

Status Workspace::OpenScenario(const std::string& path) {
  if (Status s = active().Open(path); !s) return s;
  RefreshCatalog(false);
  RememberRecent(path);
  RequestFit();
  return Status::Ok();
}

Status Workspace::SaveScenario(const std::string& path) {
  if (Status s = active().Save(path); !s) return s;
  RememberRecent(path);
  return Status::Ok();
}

Status Workspace::OpenDemonstrations(const std::string& path) { return active().OpenDemonstrations(path); }

Status Workspace::SaveDemonstrations(const std::string& path) { return active().SaveDemonstrations(path); }

void Workspace::RememberRecent(const std::string& path) {
  std::error_code ec;
  const std::string abs = std::filesystem::absolute(path, ec).lexically_normal().string();
  std::erase(recent_, abs);
  recent_.push_front(abs);
  while (recent_.size() > 8) recent_.pop_back();
}

// a task told of a change as it happened (an edit, undo, open): a run of the old document stops
// at once, before the message of the edit that follows
void Workspace::DocumentChanged(Task* task) {
  if (task != task_) return;
  const bool was_stale = learning_.stale();
  HearDocumentChange();
  if (learning_.stale() && !was_stale)
    Say("the world or the demonstrations changed: the learning run is paused, stale (Undo brings it back; Run learns again)");
  else if (was_stale && !learning_.stale())
    Say("back to the document the learning run learned on: the run is current again");
}

void Workspace::HearDocumentChange() {
  task_version_ = task_->DocumentVersion();
  const std::optional<uint64_t> previous = std::exchange(task_content_, task_->ContentHash());
  learning_.DocumentChanged(task_version_, task_content_, previous);
}

void Workspace::SceneTakenOver() {
  if (learning_.HasRun() && learning_.scene_follows()) {
    learning_.SetSceneFollows(false);
    Say("the scene shows the what-if weights now (Learn tab: \"Scene shows the learned weights\" to follow the timeline again)");
  }
}

bool Workspace::WaitForPlan(double seconds) {
  const bool ok = task_->WaitForBackground(seconds);
  Update();
  return ok;
}

void Workspace::Update() {
  if (task_->DocumentVersion() != task_version_) HearDocumentChange();
  learning_.Update();
  task_->ShowLearning(learning_.run(), learning_.SceneRecord(), learning_.scene_follows(), std::exchange(refresh_learning_, false));
}

void Workspace::SetSceneFollowsLearner(bool on) {
  learning_.SetSceneFollows(on);
  task_->ShowLearning(learning_.run(), learning_.SceneRecord(), learning_.scene_follows(), true);
}

Status Workspace::LearnRun() {
  if (Status s = learning_.Run(Builder()); !s) return s;
  if (learning_.run() && learning_.run()->imitation) SetLearnTab(LearnTab::kPlots);  // the gauges
  if (task_->LearningStarted(true, learning_.scene_follows())) {
    overlays_.learned_path = true;  // the planned behaviour of each iteration, over the world
    return Status::Ok();
  }
  refresh_learning_ = true;
  Update();
  return Status::Ok();
}

Status Workspace::LearnStep() {
  if (Status s = learning_.Step(Builder()); !s) return s;
  if (learning_.run() && learning_.run()->imitation) SetLearnTab(LearnTab::kPlots);
  if (task_->LearningStarted(false, learning_.scene_follows())) {
    overlays_.learned_path = true;
    return Status::Ok();
  }
  refresh_learning_ = true;
  Update();
  return Status::Ok();
}

Status Workspace::LearnAutoPlay(bool on) {
  if (Status s = learning_.SetAutoPlay(on, Builder()); !s) return s;
  if (!on) return Status::Ok();
  if (task_->LearningStarted(true, learning_.scene_follows())) overlays_.learned_path = true;
  refresh_learning_ = true;
  Update();
  return Status::Ok();
}

Status Workspace::LearnIterations(int n, double seconds) {
  if (Status s = learning_.StepAndWait(n, seconds, Builder()); !s) return s;
  if (task_->LearningStarted(false, learning_.scene_follows())) overlays_.learned_path = true;
  Update();
  return Status::Ok();
}

Status Workspace::Compare(const std::vector<std::string>& ids) {
  return learning_.StartCompare(ids, Builder());
}

Status Workspace::ExportIterations(const std::string& path) const {
  const LearnerRun* run = learning_.run();
  if (!run || learning_.records().empty()) return Error{"nothing to export: run a learner first (Learn tab)"};
  return learners::SaveIterationRecordsCsv(path, run->feature_names, run->mu_expert, learning_.records());
}

Status Workspace::SaveLearningResult(const std::string& path) const {
  const LearnerRun* run = learning_.run();
  if (!run || !run->snapshot || learning_.records().empty()) return Error{"no learning result yet: run a learner first (Learn tab)"};
  learners::LearningRun out;
  out.algorithm = run->learner_id;
  if (const learners::LearnerInfo* info = learning_.Find(run->learner_id))
    out.options = learners::ParamsJson(*info, run->params);
  out.scenario = DocumentName();
  out.scenario_digest = learning_.stale() ? "" : task_->DocumentDigest();
  out.feature_names = run->feature_names;
  out.gamma = run->mdp ? run->mdp->gamma : 0.99;
  out.scaled = run->scaled;
  out.mu_expert = run->mu_expert;
  out.demonstrations = engine::Json{{"count", run->demonstrations.size()}, {"source", "workbench"}};
  out.history = learning_.records();
  out.learned = run->snapshot->learned;
  for (const RecordPtr& r : out.history) out.seconds += r->seconds;
  return learners::SaveLearningRun(path, out);
}

}  // namespace apprentice::gui
