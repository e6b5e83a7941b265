#include "tasks/helicopter/feature_matching.h"

#include <algorithm>
#include <cmath>

namespace apprentice::tasks::helicopter {
namespace {

Eigen::Matrix<double, 8, 1> Deviation2(const State& x, const Controls& u, const IntendedTrajectory& target, int t) {
  Eigen::Matrix<double, 8, 1> d;
  d.head<6>() = (x - target.states[static_cast<size_t>(t)]).cwiseAbs2();
  d.tail<2>() = (u - target.controls[static_cast<size_t>(t)]).cwiseAbs2();
  return d;
}

}  // namespace

const std::vector<std::string>& RewardFeatureNames() {
  static const std::vector<std::string> k = {"x", "z", "θ", "vx", "vz", "ω", "u₁", "u₂"};
  return k;
}

RewardFeatures TeacherDeviation(const std::vector<Flight>& demos, const IntendedTrajectory& target) {
  RewardFeatures e = RewardFeatures::Zero();
  int n = 0;
  for (size_t k = 0; k < demos.size() && k < target.aligned_index.size(); ++k)
    for (int t = 0; t < target.Size(); ++t) {
      const int j = target.aligned_index[k][static_cast<size_t>(t)];
      if (j < 0) continue;
      e += Deviation2(demos[k].states[static_cast<size_t>(j)], demos[k].controls[static_cast<size_t>(j)], target, t);
      ++n;
    }
  if (n > 0) e /= n;
  // the same floors as the inverse-variance reward (control.h), squared
  RewardFeatures floor;
  floor << 0.05, 0.05, 0.02, 0.1, 0.1, 0.1, 1.0, 0.1;
  return e.cwiseMax(floor.cwiseAbs2());
}

RewardFeatures FeaturesOf(const Flight& flight, const IntendedTrajectory& target, const RewardFeatures& teacher) {
  RewardFeatures phi = RewardFeatures::Zero();
  if (flight.Size() == 0 || target.Size() == 0) return phi;
  for (int t = 0; t < target.Size(); ++t) {
    const size_t i = static_cast<size_t>(std::min(t, flight.Size() - 1));
    phi += Deviation2(flight.states[i], flight.controls[i], target, t);
  }
  return (phi / target.Size()).cwiseQuotient(teacher);
}

Reward RewardFromWeights(const RewardFeatures& w, const RewardFeatures& teacher, int steps) {
  const RewardFeatures d = w.cwiseQuotient(teacher);
  Reward r;
  r.q.assign(static_cast<size_t>(steps), d.head<6>());
  r.r = d.tail<2>();
  return r;
}

FeatureMatching MatchFeatures(const std::vector<Flight>& demos, const IntendedTrajectory& target,
                              const std::function<std::vector<Flight>(const Reward&)>& fly, int iterations,
                              const std::function<bool(int round)>& round_done) {
  FeatureMatching m;
  m.teacher = TeacherDeviation(demos, target);
  const int T = std::max(1, iterations);
  const double beta = 1.0 / (1.0 + std::sqrt(2.0 * std::log(double{kNumRewardFeatures}) / T));
  RewardFeatures W = RewardFeatures::Ones();
  double best = -1e300;
  for (int i = 0; i < T; ++i) {
    const RewardFeatures w = W / W.sum();
    const Reward reward = RewardFromWeights(w, m.teacher, target.Size());
    RewardFeatures phi = RewardFeatures::Zero();
    const std::vector<Flight> flights = fly(reward);
    for (const Flight& f : flights) phi += FeaturesOf(f, target, m.teacher);
    if (!flights.empty()) phi /= static_cast<double>(flights.size());
    const RewardFeatures G = (RewardFeatures::Ones() - phi).cwiseMax(-1.0).cwiseMin(1.0);
    const double margin = G.minCoeff();
    if (i == 0) m.features_initial = phi, m.margin_initial = margin;
    if (margin > best) best = margin, m.weights = w, m.features = phi, m.margin = margin, m.chosen = i, m.reward = reward;
    for (int j = 0; j < kNumRewardFeatures; ++j) W[j] *= std::pow(beta, G[j]);
    ++m.iterations;
    if (round_done && !round_done(i + 1)) break;
  }
  return m;
}

}  // namespace apprentice::tasks::helicopter
