#pragma once
// The highway's side of learning: what it offers the learners, the run it builds (μ̂_E of its
// demonstrations, a TabularPlanner over the discretised MDP of mdp.h), learned drivers evaluated
// by simulation in the continuous simulator, and Abbeel & Ng 2004 Table 1 for one style
// (docs/highway.md). No ImGui, no GL.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "engine/learners/registry.h"
#include "engine/learners/run.h"
#include "engine/mdp.h"
#include "engine/policy.h"
#include "engine/result.h"
#include "tasks/highway/road.h"

namespace apprentice::tasks::highway {

/// Loss-augmented planning (TabularPlanner::MmpLoss) and the tabular MDP, so projection,
/// max-margin, MMP, MaxEnt and MaxCausalEnt; the imitation learners (has_environment); not
/// features_more_is_better (w_collision ≥ 0 is no meaningful "good"), so no MWAL.
learners::Capabilities HighwayCapabilities();
/// The default path length T of MaxEnt (2008) on the highway: 1/(1−γ) steps (learning.cpp).
inline constexpr int kMaxEntHorizon = 100;
/// The engine's learners with the highway's defaults (MaxEnt's horizon kMaxEntHorizon).
const learners::LearnerRegistry& HighwayRegistry();
/// HighwayRegistry().Offered(HighwayCapabilities()), in menu order.
std::vector<learners::LearnerInfo> HighwayLearners();

/// What the run keeps of the highway (its task data).
struct HighwayRunData {
  Road road;
  std::vector<Demonstration> demos;
};

/// Builds a run of `info` with `params`: μ̂_E (EmpiricalMu), a TabularPlanner over `mdp`; fails
/// with a message a teacher can act on (no demonstrations, a bad parameter).
Result<learners::BuiltRun> BuildHighwayRun(const Road& road, const std::vector<Demonstration>& demos,
                                           std::shared_ptr<const engine::TabularMdp> mdp,
                                           const learners::LearnerInfo& info, const learners::ParamValues& params,
                                           uint64_t document_version);

/// A driver simulated in the continuous simulator.
struct SimulatedDriver {
  Eigen::VectorXd mu;     ///< (1−γ) Σ γ^t φ(s_t), t < steps
  int collisions = 0;     ///< distinct cars hit
  std::array<double, kNumLanes> lane_share{};  ///< undiscounted share of steps per lane
  std::vector<DiscreteState> states;
  std::vector<int> actions;
};
/// `steps` steps of `policy` (a tabular policy of the MDP; a stochastic one is sampled with an
/// Rng seeded by `seed`) in the traffic of `seed`.
SimulatedDriver SimulatePolicy(const engine::Policy& policy, const TrafficSettings& traffic, uint64_t seed, int steps);

/// One style's line of Table 1 (docs/highway.md, "Table 1").
struct TableRow {
  std::string style;
  Eigen::VectorXd mu_expert;      ///< μ̂_E of the scripted demonstration
  Eigen::VectorXd mu_learned;     ///< μ(π̃) simulated in the demonstration's traffic
  Eigen::VectorXd mu_learned_mdp; ///< μ(π̃) in the MDP (what the learner matched)
  Eigen::VectorXd mu_unseen;      ///< μ(π̃) simulated in the road's test traffic
  Eigen::VectorXd weights;        ///< w̃ of the iteration that planned π̃, scaled to ‖w̃‖₂ = 1
  int chosen = -1;                ///< π̃ = π(chosen), the policy whose μ is closest to μ̂_E
  int iterations = 0;
  double distance = 0.0;          ///< ‖μ̂_E − μ(π̃)‖₂ in the MDP
  int demo_collisions = 0, learned_collisions = 0, unseen_collisions = 0;
  double seconds = 0.0;           ///< wall time of the learner
  std::string stopped;            ///< why the learner stopped before its budget ("" if it did not)
};
/// Learns `style` from its demonstration(s) `demos` with `learner` (its default parameters and
/// `iterations`) and evaluates the result.
Result<TableRow> TableRowFor(const std::string& style, const Road& road, const std::vector<Demonstration>& demos,
                             std::shared_ptr<const engine::TabularMdp> mdp, const std::string& learner, int iterations);

}  // namespace apprentice::tasks::highway
