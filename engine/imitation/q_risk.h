#pragma once
// ThriftyDAgger's risk critic Q_G(o, a) ≈ the discounted probability of reaching the goal
// (Hoque et al. 2021, CoRL, eq. 2; the authors' code thrifty/algos/thriftydagger.py): twin
// networks trained by TD on the goal indicator,
//     target = r + γ(1 − d) · min(Q1′, Q2′)(o′, a_R(o′)),
// r = 1 only on the step that reaches the goal, d = 1 when the episode truly ended there (the goal,
// or a fatal event before the time limit); a time limit is not terminal (shared ALGORITHMS.md §8;
// the authors' code stores d = 1 at the horizon too, a difference docs/imitation.md notes), Q′
// Polyak-averaged copies (ρ = 0.995, updated every second step as in
// the authors' code), minibatches that over-sample successful transitions (pos_fraction 0.1)
// when they are rarer than that.
// Risk = 1 − min(Q1, Q2)(o, a).
//
// Why a small Eigen MLP and not the policy library: Q is a regressor over (o, a) with a TD target
// that needs a target copy and Polyak updates, which the Policy interface (a fit on a Dataset of
// labels) has no place for; two hidden layers of 64 with manual back-propagation are a few hundred
// lines and keep libtorch out of this file.
//
// Thread contract: Train mutates (one thread); Value is const and may run concurrently.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <stop_token>
#include <vector>

#include "engine/result.h"

namespace apprentice::imitation {

/// One transition for the critic: (o, a, o′, r, d).
struct QTransition {
  Eigen::VectorXd observation;
  Eigen::VectorXd action;  ///< ActionVector of what was applied
  Eigen::VectorXd next_observation;
  double reward = 0.0;     ///< 1 on the step that reached the goal
  bool done = false;       ///< that step ended the episode (goal or fatal; not a time limit)
};

struct QRiskOptions {
  double gamma = 0.9999;      ///< the authors' γ
  int hidden = 64;
  int steps = 2000;           ///< gradient steps per Train
  int batch = 50;             ///< the authors' batch_size // 2
  double learning_rate = 1e-3;
  double polyak = 0.995;
  /// share of each batch drawn from r = 1 transitions when they are rarer than that in the data
  /// (otherwise batches are uniform)
  double positive_fraction = 0.1;
  uint64_t seed = 1;
};

/// See the file comment.
class QRisk {
 public:
  QRisk(int observation_size, int action_size, const QRiskOptions& options);
  /// `robot_action(o′)` is a_R(o′), the robot policy's action vector (held fixed while training).
  /// Continues from the current weights (call Reset for a fresh critic). Returns the last
  /// minibatch loss; fails on no transitions, mismatched sizes or a stop request.
  Result<double> Train(const std::vector<QTransition>& data,
                       const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& robot_action,
                       std::stop_token stop = {});
  /// min(Q1, Q2)(o, a) in [0, 1]; 0.5 before any training.
  double Value(const Eigen::VectorXd& observation, const Eigen::VectorXd& action) const;
  bool Trained() const { return trained_; }
  void Reset();
  /// The gradient steps of the next Train calls (a warm-started refit may take fewer).
  void SetSteps(int steps) { options_.steps = steps; }

  /// A two-hidden-layer perceptron with a sigmoid output (public for the tests).
  struct Net {
    Eigen::MatrixXd w1, w2, w3;
    Eigen::VectorXd b1, b2, b3;
  };

 private:
  int input_size_;
  QRiskOptions options_;
  Net q1_, q2_, target1_, target2_;
  Eigen::VectorXd mean_, scale_;  // input standardisation, fixed at the first Train
  bool trained_ = false;
  uint64_t resets_ = 0;
};

}  // namespace apprentice::imitation
