#pragma once
// The base every learner of dagger_family.h derives from: the iteration loop (roll out,
// aggregate, retrain, evaluate, record) with hooks for each variant's gate and thresholds.
// Internal to engine/imitation/ (dagger_family.cpp, gated_learners.cpp).

#include <memory>
#include <mutex>
#include <vector>

#include "engine/imitation/dagger_family.h"
#include "engine/imitation/rollout.h"
#include "engine/rng.h"

namespace apprentice::imitation::detail {

class InteractiveLearner : public ImitationLearner {
 public:
  InteractiveLearner(Variant variant, const ImitationOptions& options, ImitationProblem&& problem);

  std::string Name() const override { return VariantId(variant_); }
  Result<std::shared_ptr<const learners::IterationRecord>> Step(std::stop_token stop) override;
  bool Done() const override;
  const std::vector<std::shared_ptr<const learners::IterationRecord>>& History() const override { return history_; }
  learners::LearnedResult Learned() const override;
  std::shared_ptr<const LiveFrame> Live() const override { return core_.Live(); }
  std::shared_ptr<const Dataset> LatestDataset() const override;
  std::shared_ptr<const Policy> LearnedPolicy() const override;

 protected:
  // ---- hooks ----
  /// Who acts at this step of an iteration's roll-outs and whether the step is recorded.
  virtual Result<GateDecision> Decide(StepState& s) = 0;
  /// Before an iteration's roll-outs (β_i, a fresh switch).
  virtual void BeginIteration(int iteration) { (void)iteration; }
  /// Before each episode (reset a switch).
  virtual void BeginEpisode() {}
  /// After each roll-out episode (ThriftyDAgger's threshold refits).
  virtual void AfterEpisode(const EpisodeResult& episode) { (void)episode; }
  /// After each fit of the policy (`initial`: the first fit on D_0), before evaluation.
  virtual Status AfterFit(bool initial, std::stop_token stop) { (void)initial, (void)stop; return Status::Ok(); }
  /// After evaluation (the autonomous roll-outs, for ThriftyDAgger's Q data).
  virtual Status AfterEvaluation(const std::vector<EpisodeResult>& episodes, std::stop_token stop) {
    (void)episodes, (void)stop;
    return Status::Ok();
  }
  /// The variant's own extras (thresholds), appended to the record.
  virtual void AddExtras(learners::IterationRecord& r) const { (void)r; }
  /// Whether the initial fit holds out 10 % of D_0 (ThriftyDAgger's δ_h).
  virtual bool HoldsOutInitially() const { return false; }

  // ---- for the variants ----
  const Policy* robot() const { return policy_.get(); }
  const EnsemblePolicy* ensemble() const { return dynamic_cast<const EnsemblePolicy*>(policy_.get()); }
  ImitationProblem& problem() { return problem_; }
  const ImitationOptions& options() const { return options_; }
  const Dataset& aggregate() const { return data_; }
  /// The samples the initial fit held out (HoldsOutInitially).
  const std::vector<Sample>& held_out() const { return held_out_; }
  engine::Rng& rng() { return rng_; }
  RolloutCore& core() { return core_; }
  int iteration() const { return static_cast<int>(history_.size()) + 1; }
  double beta_ = 0.0;  ///< this iteration's β (dagger), 0 otherwise

 private:
  Result<FitReport> Fit(const Dataset& data, std::stop_token stop);
  Status EnsureInitialPolicy(std::stop_token stop);
  Result<std::vector<EpisodeResult>> Evaluate(std::stop_token stop);

  Variant variant_;
  ImitationOptions options_;
  ImitationProblem problem_;
  RolloutCore core_;
  engine::Rng rng_;
  Dataset data_;
  std::vector<Sample> held_out_;
  std::shared_ptr<Policy> policy_;       // the robot now
  std::shared_ptr<const Policy> best_;   // the best by validation so far
  double best_score_ = -1.0;
  FitReport last_fit_;
  std::vector<std::shared_ptr<const learners::IterationRecord>> history_;
  mutable std::mutex published_mutex_;
  std::shared_ptr<const Dataset> published_data_;
  std::shared_ptr<const Policy> published_policy_;
};

/// The variants (gated_learners.cpp).
std::unique_ptr<InteractiveLearner> MakeVariant(Variant variant, const ImitationOptions& options,
                                                ImitationProblem&& problem);

}  // namespace apprentice::imitation::detail
