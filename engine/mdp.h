#pragma once
// Finite Markov decision processes with sparse transitions and linear features.
//
// Conventions used by every solver in engine/:
//   * states s = 0..S-1, actions a = 0..A-1; every action is available in every state;
//   * reward R(s, a) = r(s) + r(s, a) with r = Φ w (state features) and r(s, a) = Φ_sa w
//     (state-action features, optional); Q(s, a) = R(s, a) + γ Σ_s' P(s'|s, a) V(s');
//   * a terminal state ends the episode on arrival: its reward r(s) is collected once and
//     nothing follows (V(s) = r(s)); its outgoing transitions are ignored.

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "engine/result.h"

namespace apprentice::engine {

using StateId = int32_t;
using ActionId = int32_t;

/// Rows are states (or state-action pairs s*A + a), columns are features.
using FeatureMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor, int32_t>;

/// P(s'|s, a), stored per state: the union of the successors over all actions, and one dense
/// A × n block of probabilities (row a = P(successor_j | s, a)). Identical blocks are stored
/// once, so a gridworld's interior states share a single block and a sweep reads ~6 numbers per
/// state instead of ~20 (memory stays linear in S × A × successors in the worst case).
/// Thread contract: immutable after Build; safe to read from any number of threads.
class Transitions {
 public:
  Transitions() = default;

  int num_states() const { return num_states_; }
  int num_actions() const { return num_actions_; }

  /// The successors of s, over all actions (each listed once).
  std::span<const StateId> Successors(StateId s) const {
    return {successors_.data() + successor_begin_[s],
            static_cast<size_t>(successor_begin_[s + 1] - successor_begin_[s])};
  }
  /// Row-major A × Successors(s).size() block of probabilities for state s.
  const double* Block(StateId s) const { return blocks_.data() + block_offset_[s]; }
  /// P(s'|s, a) for the j-th successor of s.
  double Probability(StateId s, ActionId a, int j) const {
    return Block(s)[a * (successor_begin_[s + 1] - successor_begin_[s]) + j];
  }

  /// Number of (s, a, s') triples with non-zero probability.
  int64_t NonZeros() const { return nonzeros_; }
  /// Number of distinct probability blocks.
  int64_t NumBlocks() const { return num_blocks_; }
  /// Bytes held by the arrays (a measure of what one sweep reads).
  int64_t MemoryBytes() const;

 private:
  friend class TransitionsBuilder;
  int num_states_ = 0;
  int num_actions_ = 0;
  int64_t nonzeros_ = 0;
  int64_t num_blocks_ = 0;
  std::vector<int64_t> successor_begin_;  // S + 1
  std::vector<StateId> successors_;
  std::vector<int64_t> block_offset_;     // S, into blocks_
  std::vector<double> blocks_;
};

/// Collects (s, a, s', p) triples (duplicates are summed) and builds validated Transitions.
/// Not thread safe.
class TransitionsBuilder {
 public:
  TransitionsBuilder(int num_states, int num_actions);
  void Add(StateId s, ActionId a, StateId next, double probability);
  /// Fails when an index is out of range, a probability is negative or not finite, or a row
  /// (s, a) does not sum to 1 within `tolerance`.
  Result<Transitions> Build(double tolerance = 1e-9) &&;

 private:
  struct Entry {
    StateId s;
    ActionId a;
    StateId next;
    double p;
  };
  int num_states_;
  int num_actions_;
  std::vector<Entry> entries_;
  std::string first_error_;
};

/// A tabular MDP without its reward: dynamics, features, start distribution, discount and
/// (for the finite-horizon form) a horizon. Thread contract: a value; read-only use is thread safe.
struct TabularMdp {
  Transitions transitions;
  FeatureMatrix state_features;         // S × k; may have k = 0 columns
  FeatureMatrix state_action_features;  // (S·A) × k, or 0 × 0 when the task has none
  std::vector<std::string> feature_names;
  Eigen::VectorXd initial;       // start distribution D, sums to 1
  double gamma = 0.99;           // discount; < 1 for the discounted solvers
  int horizon = 0;               // steps of the finite-horizon form (0: not set)
  std::vector<uint8_t> terminal;  // 1 where the episode ends on arrival; empty: none

  int num_states() const { return transitions.num_states(); }
  int num_actions() const { return transitions.num_actions(); }
  int num_features() const { return static_cast<int>(state_features.cols()); }
  bool HasStateActionFeatures() const { return state_action_features.rows() > 0; }
  bool IsTerminal(StateId s) const { return !terminal.empty() && terminal[s] != 0; }

  /// Checks sizes, the start distribution, γ and the features (finite values).
  Status Validate() const;
};

/// R(s, a) = state(s) + state_action(s·A + a); `state_action` may be empty.
struct Reward {
  Eigen::VectorXd state;
  Eigen::VectorXd state_action;
  double At(StateId s, ActionId a, int num_actions) const {
    return state[s] + (state_action.size() ? state_action[int64_t{s} * num_actions + a] : 0.0);
  }
};

/// The reward w·φ of a weight vector (w must have num_features() entries).
Reward LinearReward(const TabularMdp& mdp, const Eigen::VectorXd& weights);

}  // namespace apprentice::engine
