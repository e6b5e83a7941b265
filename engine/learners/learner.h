#pragma once
// The stepwise learner interface every apprenticeship / inverse-RL learner implements.
//
// One call to Step() performs one iteration and returns an immutable IterationRecord, so the GUI
// can run a learner on its own thread and draw every step, and the CLI can print progress.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <stop_token>
#include <string>
#include <utility>
#include <vector>

#include "engine/policy.h"
#include "engine/result.h"

namespace apprentice::learners {

/// What the planner (the "RL step") reported for one call. Thread contract: a value.
struct PlannerStats {
  int sweeps = 0;          ///< value-iteration sweeps, or policy evaluations (policy iteration)
  double residual = 0.0;   ///< Bellman residual of the last sweep
  bool converged = false;
  double seconds = 0.0;    ///< wall time of the planning call, including μ evaluation
};

/// One iteration of a learner. Thread contract: immutable once published (shared as
/// std::shared_ptr<const IterationRecord>); safe to read from any thread.
struct IterationRecord {
  int iteration = 0;
  Eigen::VectorXd weights;   ///< w(i) used in this iteration (the learner's current guess)
  Eigen::VectorXd mu;        ///< μ(π_i) or expected features of this iteration; empty: none
  std::string objective_name;  ///< "margin", "hinge", "grad_norm", "min_gap", ...
  double objective = 0.0;      ///< its value (meaning per learner; see docs/learners.md)
  /// Learner-specific scalars, in a fixed order per learner (e.g. {"c", 0.7}, {"alpha", 0.1}).
  std::vector<std::pair<std::string, double>> extras;
  Eigen::VectorXd mu_bar;    ///< Abbeel & Ng: Σ λ_j μ(j) after this iteration; empty otherwise
  Eigen::VectorXd lambda;    ///< mixture weights over the policies so far; empty otherwise
  PlannerStats planner;      ///< the planner call of this iteration (zero when none)
  double seconds = 0.0;      ///< wall time of the whole iteration
  bool converged = false;    ///< the learner's stopping rule holds after this iteration

  /// The value of a named extra, or `fallback` when absent.
  double Extra(const std::string& name, double fallback = 0.0) const {
    for (const auto& [k, v] : extras)
      if (k == name) return v;
    return fallback;
  }
};

/// What a learner hands back: weights, and the behaviour — a mixture over the policies it found
/// (drawn once at t = 0, Abbeel & Ng §3) or a single policy. Thread contract: a value.
struct LearnedResult {
  Eigen::VectorXd weights;                                  ///< final w
  std::vector<std::shared_ptr<const engine::Policy>> policies;  ///< π_0..π_n (may be empty)
  std::vector<Eigen::VectorXd> policy_mu;                   ///< μ(π_j), same convention as μ_E
  Eigen::VectorXd lambda;      ///< mixture weights over `policies` (on the simplex)
  Eigen::VectorXd mu_mix;      ///< Σ λ_j μ(π_j)
  int closest_single = -1;     ///< argmin_j ‖μ_E − μ(π_j)‖₂ (Abbeel & Ng's alternative)
  bool converged = false;
};

/// The result of a learner whose behaviour is one policy (MaxEnt, MMP): λ = (1), μ_mix = μ.
/// `policy` may be null (nothing planned yet): then only the weights are set.
LearnedResult SinglePolicyResult(Eigen::VectorXd weights, bool converged,
                                 std::shared_ptr<const engine::Policy> policy,
                                 const Eigen::VectorXd& mu);

/// A stepwise learner. Thread contract: not thread safe; one thread (the learner thread) calls
/// every method. Records it returns are immutable and may be handed to other threads.
class Learner {
 public:
  virtual ~Learner() = default;
  /// A stable id ("max-margin", "projection", "mwal", "mmp", "maxent", "maxcausalent").
  virtual std::string Name() const = 0;
  /// One iteration. A cancelled planner call (stop requested) returns an Error and leaves the
  /// learner as it was before the call, so Step may be retried. Calling Step when Done() is a
  /// programming error.
  virtual Result<std::shared_ptr<const IterationRecord>> Step(std::stop_token stop) = 0;
  /// True once the stopping rule holds or the iteration budget is spent.
  virtual bool Done() const = 0;
  /// Every record returned so far, in order.
  virtual const std::vector<std::shared_ptr<const IterationRecord>>& History() const = 0;
  /// The learned weights and behaviour so far.
  virtual LearnedResult Learned() const = 0;
};

/// Runs `learner` until Done() or a failure; `on_record` sees each record as it is produced.
Status RunToCompletion(Learner& learner, std::stop_token stop,
                       const std::function<void(const IterationRecord&)>& on_record = {});

}  // namespace apprentice::learners
