#pragma once
// Small MDPs with known answers, shared by the engine tests.

#include <Eigen/Core>
#include <cstdint>

#include "engine/mdp.h"
#include "engine/rng.h"

namespace apprentice::engine::testing {

/// Builds an MDP from dense P[s][a][s'] (tests only: tiny sizes), one-hot state features.
inline TabularMdp FromDense(const std::vector<std::vector<std::vector<double>>>& p, double gamma) {
  const int S = static_cast<int>(p.size());
  const int A = static_cast<int>(p[0].size());
  TransitionsBuilder b(S, A);
  for (int s = 0; s < S; ++s)
    for (int a = 0; a < A; ++a)
      for (int n = 0; n < S; ++n)
        if (p[s][a][n] > 0) b.Add(s, a, n, p[s][a][n]);
  TabularMdp mdp;
  mdp.transitions = std::move(b).Build().value();
  mdp.state_features.resize(S, S);
  for (int s = 0; s < S; ++s) mdp.state_features.insert(s, s) = 1.0;
  mdp.state_features.makeCompressed();
  mdp.initial = Eigen::VectorXd::Constant(S, 1.0 / S);
  mdp.gamma = gamma;
  return mdp;
}

/// A random MDP: each (s, a) moves to `branching` random successors with random probabilities;
/// k random features in [0, 1].
inline TabularMdp RandomMdp(int S, int A, int branching, int k, double gamma, uint64_t seed) {
  Rng rng(seed);
  TransitionsBuilder b(S, A);
  for (int s = 0; s < S; ++s)
    for (int a = 0; a < A; ++a) {
      std::vector<double> w(branching);
      double total = 0;
      for (double& x : w) total += x = 0.1 + rng.Uniform();
      for (int j = 0; j < branching; ++j) b.Add(s, a, static_cast<StateId>(rng.UniformInt(S)), w[j] / total);
    }
  TabularMdp mdp;
  mdp.transitions = std::move(b).Build().value();
  mdp.state_features.resize(S, k);
  for (int s = 0; s < S; ++s)
    for (int i = 0; i < k; ++i) mdp.state_features.insert(s, i) = rng.Uniform();
  mdp.state_features.makeCompressed();
  mdp.initial = Eigen::VectorXd::Zero(S);
  for (int s = 0; s < S; ++s) mdp.initial[s] = 0.5 + rng.Uniform();
  mdp.initial /= mdp.initial.sum();
  mdp.gamma = gamma;
  return mdp;
}

inline Eigen::VectorXd RandomVector(int n, uint64_t seed, double lo = -1.0, double hi = 1.0) {
  Rng rng(seed);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = lo + (hi - lo) * rng.Uniform();
  return v;
}

}  // namespace apprentice::engine::testing
