#include "gui/workspace.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "engine/learners/results_io.h"

namespace apprentice::gui {

Workspace::Workspace() : gridworld_(std::make_unique<GridworldTask>()) {
  tasks::TaskHost host;
  host.say = [this](const std::string& text, bool error) { Say(text, error); };
  host.document_changed = [this] { GridworldChanged(); };
  gridworld_->SetHost(std::move(host));
  gridworld_->SetUserWeightsHook([this] { UserSetWeights(); });
  (void)OpenPreset("toy-navigation");
}

Workspace::~Workspace() = default;

void Workspace::SetTask(std::unique_ptr<Task> session) {
  learning_.Reset();
  task_ = std::move(session);
  task_version_ = task_ ? task_->DocumentVersion() : 0;
  learning_.SetCatalog(active().Learners());
  applied_record_.reset();
  RequestFit();
  // a session reports its own state in the status bar; an old message would outlive its meaning
  if (task_) message_ = {};
  else Say("back to the gridworld · " + DocumentName());
}

std::vector<Preset> Workspace::TaskPresets() const {
  std::vector<Preset> out;
  for (const TaskPreset& p : active().Presets()) out.push_back({p.id, p.label});
  return out;
}

RunBuilder Workspace::Builder() {
  Task* session = &active();
  return [session](const learners::LearnerInfo& info, const learners::ParamValues& params) {
    return session->BuildRun(info, params);
  };
}

Status Workspace::OpenPreset(const std::string& id) {
  if (Status s = active().OpenPreset(id); !s) return s;
  RequestFit();
  return Status::Ok();
}

void Workspace::OpenRecovered(gw::Document doc, std::string path) {
  gridworld_->OpenRecovered(std::move(doc), std::move(path));
  RequestFit();
}

Status Workspace::OpenScenario(const std::string& path) {
  if (Status s = active().Open(path); !s) return s;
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

Status Workspace::Resize(int width, int height) {
  if (Status s = gridworld_->Resize(width, height); !s) return s;
  RequestFit();
  return Status::Ok();
}

// the gridworld's document changed (an edit, undo, open): a run of the old one stops at once
void Workspace::GridworldChanged() {
  if (task_) return;
  const bool was_stale = learning_.stale();
  learning_.DocumentChanged(gridworld_->DocumentVersion());
  if (learning_.stale() && !was_stale) Say("the world or the demonstrations changed: the learning run was stopped (press Run to learn again)");
}

bool Workspace::WaitForPlan(double seconds) {
  const bool ok = gridworld_->WaitForPlan(seconds);
  Update();
  return ok;
}

void Workspace::Update() {
  if (task_ && task_->DocumentVersion() != task_version_) {
    task_version_ = task_->DocumentVersion();
    learning_.DocumentChanged(task_version_);
  }
  learning_.Update();
  if (task_) return;  // the gridworld's plan and layers wait until it is active again
  FollowLearner();
  gridworld_->SetWeightsSource(WeightsSource());
  gridworld_->Update();
}

void Workspace::UserSetWeights() {
  if (learning_.HasRun() && learning_.scene_follows()) {
    learning_.SetSceneFollows(false);
    Say("the scene shows the what-if weights now (Learn tab: \"Scene shows the learned weights\" to follow the timeline again)");
  }
}

void Workspace::FollowLearner() {
  if (!learning_.scene_follows()) return;
  RecordPtr r = learning_.SelectedRecord();
  if (!r || r == applied_record_ || r->weights.size() != gridworld_->weights().size() || !r->weights.allFinite()) return;
  if (learning_.run()->feature_names != gridworld_->feature_names()) return;  // a stale run of another world
  applied_record_ = r;
  // w ≈ 0 (projection once μ̄ reaches μ_E) is shown as exactly 0, not as amplified round-off
  gridworld_->ShowWeights(r->weights.cwiseAbs().maxCoeff() < 1e-12 ? Eigen::VectorXd::Zero(r->weights.size()) : r->weights);
  applied_weights_ = gridworld_->weights();
}

void Workspace::SetSceneFollowsLearner(bool on) {
  learning_.SetSceneFollows(on);
  applied_record_.reset();
  FollowLearner();
}

std::string Workspace::WeightsSource() const {
  if (learning_.scene_follows() && applied_record_ && learning_.run() && applied_weights_.size() == gridworld_->weights().size() &&
      applied_weights_ == gridworld_->weights())
    return "the weights of iteration " + std::to_string(applied_record_->iteration);
  return "the what-if weights";
}

Status Workspace::LearnRun() {
  if (Status s = learning_.Run(Builder()); !s) return s;
  if (task_) {
    overlays_.learned_path = true;  // the planned behaviour of each iteration, over the world
    return Status::Ok();
  }
  gw::Overlays& cells = gridworld_->overlays();
  if (learning_.scene_follows() && cells.fill == CellFill::kTerrain) {
    cells.fill = CellFill::kReward;  // what a teacher wants to see: the learned reward and its policy
    cells.arrows = true;
  }
  applied_record_.reset();
  Update();
  return Status::Ok();
}

Status Workspace::LearnStep() {
  if (Status s = learning_.Step(Builder()); !s) return s;
  if (task_) {
    overlays_.learned_path = true;
    return Status::Ok();
  }
  applied_record_.reset();
  Update();
  return Status::Ok();
}

Status Workspace::LearnIterations(int n, double seconds) {
  if (Status s = learning_.StepAndWait(n, seconds, Builder()); !s) return s;
  if (task_) overlays_.learned_path = true;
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
  char digest[20];
  std::snprintf(digest, sizeof digest, "%016llx", static_cast<unsigned long long>(gw::Digest(gridworld_->world())));
  out.scenario_digest = learning_.stale() || task_ ? "" : digest;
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
