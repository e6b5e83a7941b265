// GridworldTask: the what-if weights, their plan on the PlanWorker, and the learning runs it
// builds (tasks/gridworld/learning.h).

#include <chrono>
#include <cmath>
#include <cstdio>

#include "engine/hash.h"
#include "engine/learners/registry.h"
#include "tasks/gridworld/learning.h"
#include "tasks/gridworld/session.h"
#include "tasks/imitation_run.h"

namespace apprentice::tasks::gridworld {

namespace {

std::string StripPrefix(const std::string& name) {
  const auto colon = name.find(':');
  return colon == std::string::npos ? name : name.substr(colon + 1);
}

}  // namespace

Status GridworldTask::SetWeights(const Eigen::VectorXd& weights) {
  if (weights.size() != static_cast<int>(feature_names().size()))
    return Error{"expected " + std::to_string(feature_names().size()) + " weights, got " + std::to_string(weights.size())};
  if (!weights.allFinite()) return Error{"weights must be finite numbers"};
  UserSetWeights();
  weights_ = weights;
  RequestPlan();
  return Status::Ok();
}

Status GridworldTask::SetWeight(const std::string& feature, double value) {
  const auto& names = feature_names();
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] == feature || StripPrefix(names[i]) == feature) {
      SetWeightAt(static_cast<int>(i), value);
      return Status::Ok();
    }
  }
  std::string list;
  for (size_t i = 0; i < names.size() && i < 6; ++i) list += (i ? ", " : "") + names[i];
  return Error{"no feature \"" + feature + "\" (features: " + list + (names.size() > 6 ? ", ..." : "") + ")"};
}

void GridworldTask::SetWeightAt(int index, double value) {
  if (index < 0 || index >= weights_.size() || !std::isfinite(value)) return;
  UserSetWeights();
  weights_[index] = value;
  RequestPlan();
}

void GridworldTask::ResetWeights() {
  UserSetWeights();
  ApplyTrueWeights();
}

void GridworldTask::ApplyTrueWeights() {
  const int k = static_cast<int>(feature_names().size());
  weights_ = HasTrueWeights() ? doc_.world.true_weights : Eigen::VectorXd::Zero(k);
  RequestPlan();
}

void GridworldTask::UserSetWeights() {
  if (host().scene_taken_over) host().scene_taken_over();
}

void GridworldTask::ShowLearning(const learners::LearnerRun* run, const learners::RecordPtr& record, bool scene_follows,
                                 bool refresh) {
  scene_follows_ = scene_follows;
  if (run && !has_run_) what_if_before_run_ = weights_;
  if (!run && has_run_ && applied_record_ && applied_weights_ == weights_ && what_if_before_run_.size() == weights_.size()) {
    // the run was forgotten (Reset): the scene goes back to the what-if weights it had before,
    // rather than showing the old learned reward as if it were the person's
    applied_record_.reset();
    ShowWeights(what_if_before_run_);
  }
  has_run_ = run != nullptr;
  if (refresh) applied_record_.reset();
  const learners::RecordPtr& r = record;
  if (scene_follows && r && r != applied_record_ && r->weights.size() == weights_.size() && r->weights.allFinite() &&
      run->feature_names == feature_names()) {  // not a stale run of another world
    applied_record_ = r;
    // w ≈ 0 (projection once μ̄ reaches μ_E) is shown as exactly 0, not as amplified round-off
    ShowWeights(r->weights.cwiseAbs().maxCoeff() < 1e-12 ? Eigen::VectorXd::Zero(r->weights.size()) : r->weights);
    applied_weights_ = weights_;
  }
  Update();
}

std::string GridworldTask::WeightsSource() const {
  if (scene_follows_ && applied_record_ && has_run_ && applied_weights_.size() == weights_.size() &&
      applied_weights_ == weights_)
    return "the weights of iteration " + std::to_string(applied_record_->iteration);
  return "the what-if weights";
}

bool GridworldTask::LearningStarted(bool run, bool scene_follows) {
  if (run && scene_follows && overlays_.fill == CellFill::kTerrain) {
    overlays_.fill = CellFill::kReward;  // what a teacher wants to see: the learned reward and its policy
    overlays_.arrows = true;
  }
  return false;  // the learned reward and policy show in the cells; the learned path is the View menu's
}

std::string GridworldTask::DocumentDigest() const {
  char digest[20];
  std::snprintf(digest, sizeof digest, "%016llx", static_cast<unsigned long long>(Digest(doc_.world)));
  return digest;
}

std::optional<uint64_t> GridworldTask::ContentHash() const {
  // what Save writes: the scenario and the demonstrations (a few kB; hashed once per change)
  engine::Fnv1a h;
  h.AddBytes(ScenarioToJson(doc_.world).dump());
  h.AddBytes(DemonstrationsToJson(doc_.world, doc_.demos).dump());
  return h.Value();
}

void GridworldTask::ShowWeights(const Eigen::VectorXd& weights) {
  if (weights.size() != weights_.size()) return;
  weights_ = weights;
  RequestPlan();
}

void GridworldTask::RequestPlan() {
  if (!mdp_) return;
  rewards_ = StateRewards(*mdp_, weights_);
  ++rewards_version_;
  plan_request_ = worker_.Request(mdp_, weights_);
}

bool GridworldTask::WaitForPlan(double seconds) {
  if (!mdp_) return true;
  return worker_.WaitFor(plan_request_, std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000)));
}

void GridworldTask::Update() {
  plan_ = worker_.Latest();
  const uint64_t plan_id = plan_ ? plan_->request : 0;
  const bool overlays_changed = overlays_.fill != built_overlays_.fill || overlays_.numbers != built_overlays_.numbers ||
                                (overlays_.numbers && overlays_.arrows != built_overlays_.arrows);
  const bool needs_plan = overlays_.fill == CellFill::kValue;
  if (built_document_ != document_version_ || built_rewards_ != rewards_version_ || overlays_changed ||
      (needs_plan && built_plan_ != plan_id)) {
    RebuildFill();
    built_document_ = document_version_;
    built_rewards_ = rewards_version_;
    built_plan_ = plan_id;
    built_overlays_ = overlays_;
  }
}

std::optional<learners::LearnedPath> GridworldTask::LearnedPathOf(const learners::LearnerRun& run,
                                                                  const learners::LearnedResult& learned) const {
  const auto world = GridworldOf(run);  // the world the run was built in
  if (!world) return std::nullopt;
  return ComputeLearnedPath(*world, learned);
}

std::optional<learners::LearnedPath> GridworldTask::PolicyPathOf(const learners::LearnerRun& run, const engine::Policy* policy,
                                                                 int index, std::string label) const {
  const auto world = GridworldOf(run);
  if (!world) return std::nullopt;
  return PolicyPath(*world, policy, index, std::move(label));
}

std::vector<learners::LearnerInfo> GridworldTask::Learners() const {
  return learners::DefaultRegistry().Offered(GridworldCapabilities(doc_.world));
}

Result<learners::BuiltRun> GridworldTask::BuildRun(const learners::LearnerInfo& info, const learners::ParamValues& params) {
  // behavioural cloning and the DAgger family drive the world's Environment (tasks/imitation_run.h)
  if (info.requirements.environment) return BuildImitationRun(*this, info, params, document_version_);
  Result<std::unique_ptr<learners::LearnerRun>> run = BuildGridworldRun(doc_, mdp_, info.id, params, document_version_);
  if (!run) return run.error();
  Result<std::unique_ptr<learners::Learner>> learner = learners::BuildRegistryLearner(**run);
  if (!learner) return learner.error();
  return learners::BuiltRun{std::move(*run), std::move(*learner)};
}

}  // namespace apprentice::tasks::gridworld
