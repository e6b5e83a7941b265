#pragma once
// The contract between a learner and a task (DESIGN.md, "What a learner needs from a task"):
// feature names, a best response under w with its feature expectations, the loss-augmented best
// response Maximum Margin Planning needs, and (optionally) the tabular MDP MaxEnt needs.

#include <Eigen/Core>
#include <memory>
#include <stop_token>
#include <string>
#include <vector>

#include "engine/mdp.h"
#include "engine/policy.h"
#include "engine/result.h"
#include "engine/learners/learner.h"

namespace apprentice::learners {

/// A behaviour found by the planner, with its feature expectations. Thread contract: a value.
struct BestResponse {
  std::shared_ptr<const engine::Policy> policy;  ///< the behaviour (tabular tasks: a Policy)
  Eigen::VectorXd mu;          ///< μ(π), in the planner's scaling (see Planner::Scaled)
  double value = 0.0;          ///< E_D[V(s_0)] under the (loss-augmented) reward, same scaling
  double loss = 0.0;           ///< loss-augmented calls: l·d(π) (same scaling); else 0
  PlannerStats stats;
};

/// A task's planner as the learners see it. Thread contract: not thread safe (a planner keeps
/// warm-start state); used by one learner thread at a time.
class Planner {
 public:
  virtual ~Planner() = default;
  /// Names of the k features.
  virtual const std::vector<std::string>& FeatureNames() const = 0;
  int NumFeatures() const { return static_cast<int>(FeatureNames().size()); }
  /// The discount γ of μ.
  virtual double Gamma() const = 0;
  /// True when every μ the planner returns is multiplied by (1−γ) (Abbeel & Ng's scaling).
  virtual bool Scaled() const = 0;
  /// The optimal behaviour for R = w·φ (greedy, ties to the lowest action) and its μ.
  virtual Result<BestResponse> Solve(const Eigen::VectorXd& w, std::stop_token stop) = 0;
  /// Maximum Margin Planning's loss-augmented plan: optimal for R = w·φ + l, where l(s) ≥ 0 is a
  /// per-state loss; `loss` in the result is l·d(π) with d the discounted occupancy (scaled
  /// like μ). A planner that is not tabular defines its own loss over the demonstration and
  /// documents how `state_loss` maps to it (the parking lot: empty or one value, the loss weight
  /// of its path-level loss); `loss` is then that loss of the returned behaviour.
  virtual Result<BestResponse> SolveLossAugmented(const Eigen::VectorXd& w,
                                                  const Eigen::VectorXd& state_loss,
                                                  std::stop_token stop) = 0;
  /// μ of an arbitrary behaviour (e.g. the random initial policy of Abbeel & Ng).
  virtual Result<Eigen::VectorXd> Evaluate(const engine::Policy& policy) = 0;
  /// A seeded random deterministic behaviour (Abbeel & Ng's π(0)).
  virtual engine::Policy RandomBehaviour(uint64_t seed) const = 0;
  /// The tabular MDP, for MaxEnt and the causal variant; nullptr when the task has none.
  virtual const engine::TabularMdp* Mdp() const { return nullptr; }
};

}  // namespace apprentice::learners
