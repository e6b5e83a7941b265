#include "engine/mdp.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <unordered_map>

namespace apprentice::engine {

int64_t Transitions::MemoryBytes() const {
  return static_cast<int64_t>(successor_begin_.size() * sizeof(int64_t) +
                              successors_.size() * sizeof(StateId) +
                              block_offset_.size() * sizeof(int64_t) +
                              blocks_.size() * sizeof(double));
}

TransitionsBuilder::TransitionsBuilder(int num_states, int num_actions)
    : num_states_(num_states), num_actions_(num_actions) {}

void TransitionsBuilder::Add(StateId s, ActionId a, StateId next, double probability) {
  if (!first_error_.empty()) return;
  if (s < 0 || s >= num_states_ || next < 0 || next >= num_states_ || a < 0 ||
      a >= num_actions_) {
    first_error_ = "transition (" + std::to_string(s) + ", " + std::to_string(a) + ") -> " +
                   std::to_string(next) + " is out of range for " + std::to_string(num_states_) +
                   " states and " + std::to_string(num_actions_) + " actions";
    return;
  }
  if (!std::isfinite(probability) || probability < 0.0) {
    first_error_ = "transition (" + std::to_string(s) + ", " + std::to_string(a) +
                   ") has probability " + std::to_string(probability) +
                   "; expected a finite number >= 0";
    return;
  }
  if (probability > 0.0) entries_.push_back({s, a, next, probability});
}

Result<Transitions> TransitionsBuilder::Build(double tolerance) && {
  if (!first_error_.empty()) return Error{first_error_};
  if (num_states_ <= 0 || num_actions_ <= 0)
    return Error{"an MDP needs at least one state and one action"};
  const int S = num_states_;
  const int A = num_actions_;

  // bucket the entries by state, then order each bucket by (action, successor)
  std::vector<int64_t> begin(S + 1, 0);
  for (const Entry& e : entries_) ++begin[e.s + 1];
  for (int s = 0; s < S; ++s) begin[s + 1] += begin[s];
  std::vector<Entry> sorted(entries_.size());
  {
    std::vector<int64_t> fill(begin.begin(), begin.end() - 1);
    for (const Entry& e : entries_) sorted[fill[e.s]++] = e;
  }
  entries_.clear();
  entries_.shrink_to_fit();

  Transitions t;
  t.num_states_ = S;
  t.num_actions_ = A;
  t.successor_begin_.assign(S + 1, 0);
  t.block_offset_.assign(S, 0);
  t.successors_.reserve(sorted.size() / A + S);

  std::unordered_map<std::string, int64_t> block_index;  // block bytes -> offset in blocks_
  std::vector<double> block;
  std::vector<StateId> local;
  for (int s = 0; s < S; ++s) {
    auto first = sorted.begin() + begin[s];
    auto last = sorted.begin() + begin[s + 1];
    std::sort(first, last, [](const Entry& x, const Entry& y) {
      return x.a != y.a ? x.a < y.a : x.next < y.next;
    });
    // successors in order of first appearance over (a, s')
    local.clear();
    for (auto it = first; it != last; ++it)
      if (std::find(local.begin(), local.end(), it->next) == local.end()) local.push_back(it->next);
    const int n = static_cast<int>(local.size());
    block.assign(static_cast<size_t>(A) * n, 0.0);
    for (auto it = first; it != last; ++it) {
      const int j = static_cast<int>(std::find(local.begin(), local.end(), it->next) - local.begin());
      block[static_cast<size_t>(it->a) * n + j] += it->p;
    }
    for (int a = 0; a < A; ++a) {
      double sum = 0.0;
      int64_t nz = 0;
      for (int j = 0; j < n; ++j) {
        sum += block[static_cast<size_t>(a) * n + j];
        nz += block[static_cast<size_t>(a) * n + j] > 0.0;
      }
      if (std::abs(sum - 1.0) > tolerance)
        return Error{"transition row (state " + std::to_string(s) + ", action " +
                     std::to_string(a) + ") sums to " + std::to_string(sum) +
                     "; expected probabilities summing to 1"};
      t.nonzeros_ += nz;
    }
    t.successors_.insert(t.successors_.end(), local.begin(), local.end());
    t.successor_begin_[s + 1] = static_cast<int64_t>(t.successors_.size());

    std::string key(reinterpret_cast<const char*>(block.data()), block.size() * sizeof(double));
    key.append(reinterpret_cast<const char*>(&n), sizeof(n));
    auto [it, inserted] = block_index.try_emplace(std::move(key), static_cast<int64_t>(t.blocks_.size()));
    if (inserted) t.blocks_.insert(t.blocks_.end(), block.begin(), block.end());
    t.block_offset_[s] = it->second;
  }
  t.num_blocks_ = static_cast<int64_t>(block_index.size());
  t.successors_.shrink_to_fit();
  t.blocks_.shrink_to_fit();
  return t;
}

namespace {
bool AllFinite(const FeatureMatrix& m) {
  for (int64_t i = 0; i < m.nonZeros(); ++i)
    if (!std::isfinite(m.valuePtr()[i])) return false;
  return true;
}
}  // namespace

Status TabularMdp::Validate() const {
  const int S = num_states();
  const int A = num_actions();
  if (S <= 0) return Error{"the MDP has no states"};
  if (state_features.rows() != S)
    return Error{"state features have " + std::to_string(state_features.rows()) +
                 " rows; expected one per state (" + std::to_string(S) + ")"};
  if (!feature_names.empty() && static_cast<int>(feature_names.size()) != num_features())
    return Error{"there are " + std::to_string(feature_names.size()) + " feature names for " +
                 std::to_string(num_features()) + " features"};
  if (HasStateActionFeatures() && (state_action_features.rows() != int64_t{S} * A ||
                                   state_action_features.cols() != state_features.cols()))
    return Error{"state-action features must be (S·A) × k with the same k as the state features"};
  if (!AllFinite(state_features) || !AllFinite(state_action_features))
    return Error{"a feature value is NaN or infinite"};
  if (initial.size() != S)
    return Error{"the start distribution has " + std::to_string(initial.size()) +
                 " entries; expected " + std::to_string(S)};
  if (!initial.allFinite() || (initial.array() < 0).any() || std::abs(initial.sum() - 1.0) > 1e-9)
    return Error{"the start distribution must be non-negative and sum to 1"};
  if (!(gamma >= 0.0 && gamma <= 1.0)) return Error{"gamma must lie in [0, 1]"};
  if (horizon < 0) return Error{"the horizon must be >= 0"};
  if (!terminal.empty() && static_cast<int>(terminal.size()) != S)
    return Error{"the terminal flags must have one entry per state"};
  return Status::Ok();
}

Reward LinearReward(const TabularMdp& mdp, const Eigen::VectorXd& weights) {
  Reward r;
  r.state = mdp.state_features * weights;
  if (mdp.HasStateActionFeatures()) r.state_action = mdp.state_action_features * weights;
  return r;
}

}  // namespace apprentice::engine
