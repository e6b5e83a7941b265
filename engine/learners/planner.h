#pragma once
// The contract between a learner and a task (docs/architecture.md, "Capabilities a task offers"):
// feature names, a best response under w with its feature expectations, the loss-augmented best
// response Maximum Margin Planning needs, and (optionally) the tabular MDP MaxEnt needs.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <stop_token>
#include <string>
#include <vector>

#include "engine/mdp.h"
#include "engine/policy.h"
#include "engine/result.h"
#include "engine/learners/learner.h"
#include "engine/trajectory.h"

namespace apprentice::learners {

/// A behaviour found by the planner, with its feature expectations. Thread contract: a value.
struct BestResponse {
  std::shared_ptr<const engine::Policy> policy;  ///< the behaviour (tabular tasks: a Policy)
  Eigen::VectorXd mu;          ///< μ(π), in the planner's scaling (see Planner::Scaled)
  double value = 0.0;          ///< E_D[V(s_0)] under the (loss-augmented) reward, same scaling
  double loss = 0.0;           ///< loss-augmented calls: l·d(π) (same scaling); else 0
  PlannerStats stats;
};

/// What a planner supplies for Maximum Margin Planning (Ratliff, Bagnell & Zinkevich 2006): the
/// loss l_i of its training world (the paper's eq. 3, the term the loss-augmented plan adds to
/// w·φ) and, where the loss-augmented plan is the exact best response only for some rewards, the
/// projection onto them (the paper's §3.1 step 3, MmpOptions::projection). Thread contract: a value.
struct LossAugmentation {
  Eigen::VectorXd loss;  ///< MmpWorld::state_loss: what SolveLossAugmented takes as `state_loss`
  /// Onto the rewards this planner's loss-augmented plan is exact for; empty: every reward.
  std::function<Eigen::VectorXd(const Eigen::VectorXd&)> projection;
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
  /// Maximum Margin Planning's loss for these demonstrations, `loss_weight` per unit of the
  /// planner's loss (LossAugmentation). A tabular planner charges `loss_weight` for every state the
  /// demonstrations do not visit (OffPathLoss); a planner with a path-level loss ignores
  /// `demonstrations` (null where the task has no state sequences) and uses the demonstrations it
  /// was given. The default: an Error, this planner offers no loss-augmented planning, and a
  /// task built on it does not offer MMP (Capabilities::loss_augmented).
  virtual Result<LossAugmentation> MmpLoss(const std::vector<engine::Trajectory>* demonstrations,
                                           double loss_weight) const {
    (void)demonstrations, (void)loss_weight;
    return Error{"this task's planner offers no loss-augmented planning (Maximum Margin Planning)"};
  }
  /// μ of an arbitrary behaviour (e.g. the random initial policy of Abbeel & Ng).
  virtual Result<Eigen::VectorXd> Evaluate(const engine::Policy& policy) = 0;
  /// A seeded random deterministic behaviour (Abbeel & Ng's π(0)).
  virtual engine::Policy RandomBehaviour(uint64_t seed) const = 0;
  /// The tabular MDP, for MaxEnt and the causal variant; nullptr when the task has none.
  virtual const engine::TabularMdp* Mdp() const { return nullptr; }
};

}  // namespace apprentice::learners
