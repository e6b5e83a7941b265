// The action-based baseline of Ziebart, Maas, Bagnell & Dey 2008 (AAAI, §5 and Table 1, "action"):
// a per-decision model of the next road given the current one and the destination,
//   P(t | a, n) = exp Q*_n(a, t) / Σ_t' exp Q*_n(a, t'),   Q*_n(a, t) = θ·F_t + V*_{n−1}(b_t),
// with V* the best reward-to-go toward g (the max-sum backward pass, n steps to go), as in the
// Boltzmann action models of Ramachandran & Amir 2007 and Neu & Szepesvári 2007 that the paper
// compares with. A route's probability is the product of its decisions' — which carries the label
// bias of ALGORITHMS.md §5: every decision splits its mass evenly among equally good actions,
// however many routes each one leads to. Learned by maximising the decisions' log-likelihood;
// ∂Q*_n(a, t)/∂θ = F_t + f*_{n−1}(b_t), f* the features of the best route (a subgradient at ties).

#include <cmath>
#include <limits>
#include <map>

#include "tasks/routes/learning.h"

namespace apprentice::tasks::routes {

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

// V*, its argmax and the best routes' features f*_n(a) toward one destination
class ActionTables {
 public:
  ActionTables(const PathModel& m, const Eigen::VectorXd& rewards, int g, int horizon, bool with_features)
      : m_(m), rewards_(rewards), v_(MaxBackwardPass(m, rewards, g, horizon, &choice_)) {
    if (!with_features) return;
    fstar_.assign(v_.values.size() * kNumFeatures, 0.0);  // row 0 (g alone) and g's entries stay 0
    for (int n = 1; n <= horizon; ++n)
      for (int k = 0; k < v_.count[static_cast<size_t>(n)]; ++k) {
        const size_t at = v_.row_start[static_cast<size_t>(n)] + static_cast<size_t>(k);
        const int t = choice_[at];
        if (t < 0) continue;
        const double* after = Features(m_.edges().target[static_cast<size_t>(t)], n - 1);
        for (int i = 0; i < kNumFeatures; ++i) fstar_[at * kNumFeatures + static_cast<size_t>(i)] = m_.TransitionFeatures(t)[i] + after[i];
      }
  }

  // log π_n(t | a) for a's transitions in order (−∞: g out of reach through t); empty when a
  // itself cannot reach g within n
  void LogPolicy(int a, int n, std::vector<double>* out) const {
    const EdgeGraph& e = m_.edges();
    const int t0 = e.offsets[static_cast<size_t>(a)], t1 = e.offsets[static_cast<size_t>(a) + 1];
    out->assign(static_cast<size_t>(t1 - t0), kNegInf);
    if (v_.LogZ(a, n) == kNegInf) return out->clear();
    double hi = kNegInf;
    for (int t = t0; t < t1; ++t) {
      const double q = rewards_[t] + v_.LogZ(e.target[static_cast<size_t>(t)], n - 1);
      (*out)[static_cast<size_t>(t - t0)] = q, hi = std::max(hi, q);
    }
    double s = 0.0;
    for (double q : *out) s += std::exp(q - hi);
    const double log_norm = hi + std::log(s);
    for (double& q : *out) q -= log_norm;
  }

  // Σ log π over the route's decisions; adds its gradient to *grad (may be null)
  double RouteLogLikelihood(const std::vector<int>& roads, Eigen::VectorXd* grad) const {
    const EdgeGraph& e = m_.edges();
    const int horizon = v_.horizon;
    double ll = 0.0;
    std::vector<double> lp;
    for (size_t j = 0; j + 1 < roads.size(); ++j) {
      const int a = roads[j], n = horizon - static_cast<int>(j);
      LogPolicy(a, n, &lp);
      const int taken = m_.TransitionOf(a, roads[j + 1]);
      if (lp.empty() || taken < 0) return kNegInf;
      const int t0 = e.offsets[static_cast<size_t>(a)];
      ll += lp[static_cast<size_t>(taken - t0)];
      if (!grad) continue;
      // ∇ log π(taken) = ∇Q(taken) − Σ_t π(t) ∇Q(t)
      for (size_t i = 0; i < lp.size(); ++i) {
        const double w = (static_cast<int>(i) + t0 == taken ? 1.0 : 0.0) - std::exp(lp[i]);
        if (w == 0.0 || lp[i] == kNegInf) continue;
        const int t = t0 + static_cast<int>(i);
        const double* after = Features(e.target[static_cast<size_t>(t)], n - 1);
        for (int f = 0; f < kNumFeatures; ++f) (*grad)[f] += w * (m_.TransitionFeatures(t)[f] + after[f]);
      }
    }
    return ll;
  }

  // the most likely route under the action model: the max-sum of log π over routes origin → g
  std::vector<int> MostLikelyRoute(int origin) const {
    const EdgeGraph& e = m_.edges();
    const int g = v_.destination, horizon = v_.horizon;
    if (origin == g || v_.LogZ(origin, horizon) == kNegInf) return {};
    // W_n(a) = max_t [log π_n(t | a) + W_{n−1}(b_t)], stored in V*'s layout
    std::vector<double> w(v_.values.size(), kNegInf);
    std::vector<int> arg(v_.values.size(), -1);
    w[0] = 0.0;
    std::vector<double> lp;
    for (int n = 1; n <= horizon; ++n)
      for (int k = 0; k < v_.count[static_cast<size_t>(n)]; ++k) {
        const size_t at = v_.row_start[static_cast<size_t>(n)] + static_cast<size_t>(k);
        const int a = v_.order[static_cast<size_t>(k)];
        if (a == g) {
          w[at] = 0.0;
          continue;
        }
        LogPolicy(a, n, &lp);
        const int t0 = e.offsets[static_cast<size_t>(a)];
        for (size_t i = 0; i < lp.size(); ++i) {
          const int b = e.target[static_cast<size_t>(t0) + i];
          if (lp[i] == kNegInf || v_.first[static_cast<size_t>(b)] > n - 1) continue;
          const double x = lp[i] + w[Index(b, n - 1)];
          if (x > w[at]) w[at] = x, arg[at] = t0 + static_cast<int>(i);
        }
      }
    std::vector<int> route{origin};
    for (int n = horizon, a = origin; n > 0 && a != g; --n) {
      a = e.target[static_cast<size_t>(arg[Index(a, n)])];
      route.push_back(a);
    }
    return route;
  }

 private:
  size_t Index(int road, int n) const {
    return v_.row_start[static_cast<size_t>(n)] + static_cast<size_t>(v_.position[static_cast<size_t>(road)]);
  }
  const double* Features(int road, int n) const {
    static const double kZero[kNumFeatures] = {};
    if (v_.first[static_cast<size_t>(road)] > n) return kZero;
    return fstar_.data() + Index(road, n) * kNumFeatures;
  }

  const PathModel& m_;
  const Eigen::VectorXd& rewards_;
  std::vector<int> choice_;
  Backward v_;
  std::vector<double> fstar_;
};

}  // namespace

double ActionLogLikelihood(const PathModel& m, const Eigen::VectorXd& theta, const std::vector<Trip>& trips, int horizon,
                           Eigen::VectorXd* grad, int* counted) {
  const Eigen::VectorXd rewards = m.Rewards(theta);
  std::map<int, std::vector<const Trip*>> by_destination;
  int n = 0;
  for (const Trip& t : trips)
    if (t.roads.size() >= 2 && static_cast<int>(t.roads.size()) - 1 <= horizon) by_destination[t.roads.back()].push_back(&t), ++n;
  if (grad) *grad = Eigen::VectorXd::Zero(kNumFeatures);
  if (counted) *counted = n;
  if (n == 0) return 0.0;
  double ll = 0.0;
  for (const auto& [g, group] : by_destination) {
    const ActionTables tables(m, rewards, g, horizon, grad != nullptr);
    for (const Trip* t : group) ll += tables.RouteLogLikelihood(t->roads, grad);
  }
  if (grad) *grad /= n;
  return ll / n;
}

RouteMetrics EvaluateActionRoutes(const PathModel& m, const Eigen::VectorXd& theta, const std::vector<Trip>& trips,
                                  int horizon) {
  const Eigen::VectorXd rewards = m.Rewards(theta);
  std::map<int, ActionTables> tables;
  auto toward = [&](int g) -> const ActionTables& {
    auto it = tables.find(g);
    if (it == tables.end()) it = tables.try_emplace(g, m, rewards, g, horizon, false).first;
    return it->second;
  };
  return ScoreRoutes(
      m, trips, horizon, [&](const Trip& t) { return toward(t.roads.back()).MostLikelyRoute(t.roads.front()); },
      [&](const Trip& t) { return toward(t.roads.back()).RouteLogLikelihood(t.roads, nullptr); });
}

}  // namespace apprentice::tasks::routes
