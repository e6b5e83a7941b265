#include "engine/trajectory.h"

#include <algorithm>
#include <cmath>
#include <span>

#include "engine/assert.h"

namespace apprentice::engine {
namespace {

StateId DrawStart(const TabularMdp& mdp, Rng& rng) {
  return rng.Categorical(std::span<const double>(mdp.initial.data(), mdp.initial.size()));
}

StateId DrawNext(const TabularMdp& mdp, StateId s, ActionId a, Rng& rng) {
  const auto succ = mdp.transitions.Successors(s);
  const int n = static_cast<int>(succ.size());
  const double* p = mdp.transitions.Block(s) + a * n;
  return succ[rng.Categorical(std::span<const double>(p, n))];
}

void AddDiscountedFeatures(const TabularMdp& mdp, const Trajectory& tr, double gamma,
                           Eigen::VectorXd& acc) {
  const int A = mdp.num_actions();
  double weight = 1.0;
  for (size_t t = 0; t < tr.states.size(); ++t) {
    const StateId s = tr.states[t];
    for (FeatureMatrix::InnerIterator it(mdp.state_features, s); it; ++it)
      acc[it.col()] += weight * it.value();
    if (mdp.HasStateActionFeatures() && t < tr.actions.size()) {
      const int64_t row = int64_t{s} * A + tr.actions[t];
      for (FeatureMatrix::InnerIterator it(mdp.state_action_features, row); it; ++it)
        acc[it.col()] += weight * it.value();
    }
    weight *= gamma;
  }
}

}  // namespace

Trajectory SampleTrajectory(const TabularMdp& mdp, const Policy& policy, int length, Rng& rng,
                            StateId start) {
  Trajectory tr;
  if (length <= 0) return tr;
  StateId s = start >= 0 ? start : DrawStart(mdp, rng);
  tr.states.reserve(length);
  tr.actions.reserve(length);
  for (int t = 0; t < length; ++t) {
    tr.states.push_back(s);
    if (mdp.IsTerminal(s)) break;
    const ActionId a = policy.Sample(s, rng);
    tr.actions.push_back(a);
    if (t + 1 < length) s = DrawNext(mdp, s, a, rng);
  }
  return tr;
}

Trajectory SampleTrajectory(const TabularMdp& mdp, const MixturePolicy& policy, int length,
                            Rng& rng, StateId start) {
  const int i = policy.Draw(rng);
  return SampleTrajectory(mdp, policy.components[i], length, rng, start);
}

std::vector<Trajectory> SampleTrajectories(const TabularMdp& mdp, const Policy& policy, int count,
                                           int length, uint64_t seed) {
  Rng root(seed);
  std::vector<Trajectory> out;
  out.reserve(std::max(count, 0));
  for (int i = 0; i < count; ++i) {
    Rng rng = root.Split();
    out.push_back(SampleTrajectory(mdp, policy, length, rng));
  }
  return out;
}

int HorizonForTail(double gamma, double tail) {
  APPRENTICE_ASSERT(gamma > 0.0 && gamma < 1.0 && tail > 0.0);
  return static_cast<int>(std::ceil(std::log(tail * (1.0 - gamma)) / std::log(gamma)));
}

Status ValidateTrajectories(const TabularMdp& mdp, const std::vector<Trajectory>& trajectories) {
  for (size_t i = 0; i < trajectories.size(); ++i) {
    const Trajectory& tr = trajectories[i];
    const std::string where = "demonstration " + std::to_string(i);
    if (tr.states.empty()) return Error{where + " has no states"};
    if (!tr.actions.empty() && tr.actions.size() != tr.states.size() &&
        tr.actions.size() + 1 != tr.states.size())
      return Error{where + " has " + std::to_string(tr.actions.size()) + " actions for " +
                   std::to_string(tr.states.size()) + " states"};
    for (size_t t = 0; t < tr.states.size(); ++t)
      if (tr.states[t] < 0 || tr.states[t] >= mdp.num_states())
        return Error{where + ", step " + std::to_string(t) + ": state " +
                     std::to_string(tr.states[t]) + " is not in the MDP"};
    for (size_t t = 0; t < tr.actions.size(); ++t)
      if (tr.actions[t] < 0 || tr.actions[t] >= mdp.num_actions())
        return Error{where + ", step " + std::to_string(t) + ": action " +
                     std::to_string(tr.actions[t]) + " is not in the MDP"};
  }
  return Status::Ok();
}

Result<FeatureExpectationEstimate> EmpiricalFeatureExpectations(
    const TabularMdp& mdp, const std::vector<Trajectory>& trajectories,
    const EmpiricalOptions& options) {
  if (trajectories.empty()) return Error{"there are no demonstrations"};
  if (!(options.gamma > 0.0 && options.gamma < 1.0)) return Error{"gamma must lie in (0, 1)"};
  if (Status st = ValidateTrajectories(mdp, trajectories); !st) return st.error();

  FeatureExpectationEstimate est;
  est.mu = Eigen::VectorXd::Zero(mdp.num_features());
  est.count = static_cast<int>(trajectories.size());
  est.tail_horizon = HorizonForTail(options.gamma, 0.01);
  est.min_length = static_cast<int>(trajectories.front().states.size());
  for (const Trajectory& tr : trajectories) {
    const int length = static_cast<int>(tr.states.size());
    est.min_length = std::min(est.min_length, length);
    est.max_length = std::max(est.max_length, length);
    // a trajectory that ends in a terminal state is complete; any other one misses its tail
    if (length < est.tail_horizon && !mdp.IsTerminal(tr.states.back())) {
      ++est.truncated;
      est.max_missing_tail = std::max(est.max_missing_tail,
                                      std::pow(options.gamma, length) / (1.0 - options.gamma));
    }
    AddDiscountedFeatures(mdp, tr, options.gamma, est.mu);
  }
  est.mu /= static_cast<double>(est.count);
  if (options.scale) {
    est.mu *= 1.0 - options.gamma;
    est.scaled = true;
  }
  return est;
}

Eigen::VectorXd MonteCarloFeatureExpectations(const TabularMdp& mdp, const Policy& policy,
                                              int count, int length, uint64_t seed) {
  Eigen::VectorXd acc = Eigen::VectorXd::Zero(mdp.num_features());
  Rng root(seed);
  for (int i = 0; i < count; ++i) {
    Rng rng = root.Split();
    AddDiscountedFeatures(mdp, SampleTrajectory(mdp, policy, length, rng), mdp.gamma, acc);
  }
  return count > 0 ? Eigen::VectorXd(acc / count) : acc;
}

}  // namespace apprentice::engine
