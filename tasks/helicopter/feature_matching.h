#pragma once
// The reward's weights by apprenticeship learning on feature expectations (docs/helicopter.md,
// "Reward weights by feature matching").
//
// Features: the per-component mean squared deviation from the intended trajectory, for the six
// state components and the two controls' effort (δu = u − u*_t), each divided by the teacher's
// own value, so the teacher's feature vector is 1 in every component:
//   φ_j(flight) = mean_t δ_{t,j}² / e_j,   e_j = the teacher's mean DTW-aligned δ_j² (floored).
// The cost is Σ_j w_j φ_j, i.e. Q = diag(w_{1..6} / e), R = diag(w_{7,8} / e), constant in time;
// "uniform weights" are w_j = 1/8.
//
// Learner: the multiplicative-weights apprenticeship learner MWAL (Syed & Schapire, "A
// game-theoretic approach to apprenticeship learning", NIPS 2007, Algorithm 1), not Abbeel & Ng's
// projection algorithm (ICML 2004). The signs of the features are known (every deviation is bad),
// and MWAL keeps w on the simplex, so each Q is positive and the LQR / iLQR well posed; the
// projection algorithm's w = μ_E − μ̄ turns negative on every component where the controller
// already deviates less than the teacher (here: most of them), which is no cost to optimise.
//   W_j ← W_j · β^{G_j},  β = 1 / (1 + √(2 ln k / T)),  G_j = clamp(1 − φ_j(π_w), −1, 1)
// (the controller's margin over the teacher on feature j: positive where it deviates less), so
// weight moves to the components where the controller is worst relative to the teacher.
// Syed & Schapire return the mixture of the T policies; this returns the single iterate with the
// best worst-case margin min_j G_j (the controller a helicopter can fly).

#include <functional>
#include <vector>

#include "tasks/helicopter/control.h"

namespace apprentice::tasks::helicopter {

inline constexpr int kNumRewardFeatures = 8;
using RewardFeatures = Eigen::Matrix<double, kNumRewardFeatures, 1>;

/// The teacher's mean DTW-aligned squared deviations from the target, e_j (floored, see above).
RewardFeatures TeacherDeviation(const std::vector<Flight>& demos, const IntendedTrajectory& target);
/// φ(flight) against the target on the target's clock (steps after a crash repeat the last sample).
RewardFeatures FeaturesOf(const Flight& flight, const IntendedTrajectory& target, const RewardFeatures& teacher);
/// The time-constant quadratic reward of weights w.
Reward RewardFromWeights(const RewardFeatures& w, const RewardFeatures& teacher, int steps);

struct FeatureMatching {
  RewardFeatures teacher = RewardFeatures::Ones();     ///< e_j
  RewardFeatures initial = RewardFeatures::Constant(1.0 / kNumRewardFeatures);
  RewardFeatures weights = RewardFeatures::Constant(1.0 / kNumRewardFeatures);  ///< the chosen iterate's w
  RewardFeatures features_initial = RewardFeatures::Zero(), features = RewardFeatures::Zero();  ///< φ(π) of each
  int iterations = 0, chosen = 0;
  double margin_initial = 0.0, margin = 0.0;  ///< min_j G_j
  Reward reward;  ///< RewardFromWeights(weights)
};

/// MWAL for `iterations` rounds; `fly` flies the controller of a reward in training conditions
/// and returns its flights (their features are averaged). `round_done(i)`, when given, is called
/// after round i (from 1); when it returns false the rounds stop there (the result is partial).
FeatureMatching MatchFeatures(const std::vector<Flight>& demos, const IntendedTrajectory& target,
                              const std::function<std::vector<Flight>(const Reward&)>& fly, int iterations = 8,
                              const std::function<bool(int round)>& round_done = {});

/// The names of the features, in order: x z θ vx vz ω u₁ u₂.
const std::vector<std::string>& RewardFeatureNames();

}  // namespace apprentice::tasks::helicopter
