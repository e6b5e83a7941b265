#include "engine/policy.h"

#include <cmath>
#include <span>

#include "engine/assert.h"

namespace apprentice::engine {

Policy Policy::Deterministic(std::vector<ActionId> actions, int num_actions) {
  Policy p;
  p.probabilities_ = PolicyTable::Zero(static_cast<Eigen::Index>(actions.size()), num_actions);
  for (size_t s = 0; s < actions.size(); ++s) {
    APPRENTICE_ASSERT(actions[s] >= 0 && actions[s] < num_actions);
    p.probabilities_(static_cast<Eigen::Index>(s), actions[s]) = 1.0;
  }
  p.actions_ = std::move(actions);
  return p;
}

Policy Policy::Stochastic(PolicyTable probabilities) {
  APPRENTICE_ASSERT((probabilities.array() >= 0.0).all());
  APPRENTICE_ASSERT(((probabilities.rowwise().sum().array() - 1.0).abs() < 1e-8).all());
  Policy p;
  p.probabilities_ = std::move(probabilities);
  return p;
}

Policy Policy::Uniform(int num_states, int num_actions) {
  return Stochastic(PolicyTable::Constant(num_states, num_actions, 1.0 / num_actions));
}

ActionId Policy::MostLikely(StateId s) const {
  if (IsDeterministic()) return actions_[s];
  Eigen::Index best = 0;
  probabilities_.row(s).maxCoeff(&best);
  return static_cast<ActionId>(best);
}

ActionId Policy::Sample(StateId s, Rng& rng) const {
  if (IsDeterministic()) return actions_[s];
  const int A = num_actions();
  double row[64];
  std::vector<double> wide;
  double* w = row;
  if (A > 64) {
    wide.resize(A);
    w = wide.data();
  }
  for (int a = 0; a < A; ++a) w[a] = probabilities_(s, a);
  return rng.Categorical(std::span<const double>(w, A));
}

int MixturePolicy::Draw(Rng& rng) const {
  return rng.Categorical(std::span<const double>(weights.data(), weights.size()));
}

}  // namespace apprentice::engine
