#include "tasks/highway/mdp.h"

#include <algorithm>
#include <cmath>

namespace apprentice::tasks::highway {

const std::vector<std::string>& FeatureNames() {
  static const std::vector<std::string> kNames = [] {
    std::vector<std::string> n(LaneNames().begin(), LaneNames().end());
    for (int bin = -7; bin <= 2; ++bin)
      n.push_back(bin == 0 ? "collision" : bin < 0 ? "car \u2212" + std::to_string(-bin) : "car +" + std::to_string(bin));
    return n;
  }();
  return kNames;
}

int BinOfCell(int cell) {
  if (cell == kNoCar) return kNoCar;
  if (cell >= 1) return cell <= 2 ? cell : kNoCar;  // [k, k+1): bins 1, 2
  if (cell >= -1) return 0;                          // [−1, 1): the collision
  return cell >= -8 ? cell + 1 : kNoCar;             // [k−1, k): bins −1 … −7
}

int BinOfDistance(double d) {
  if (d >= -1.0 && d < 1.0) return 0;
  for (int k = 1; k <= 2; ++k)
    if (d >= k && d < k + 1) return k;
  for (int k = -1; k >= -7; --k)
    if (d >= k - 1 && d < k) return k;
  return kNoCar;
}

namespace {
int Code(int cell) { return cell == kNoCar ? 0 : cell - kWindowBehind + 1; }
int CellOfCode(int code) { return code == 0 ? kNoCar : code - 1 + kWindowBehind; }
}  // namespace

int StateIndex(const DiscreteState& s) {
  int i = s.lateral;
  for (int l = 0; l < kNumTrafficLanes; ++l) i = i * kLaneCodes + Code(s.cell[static_cast<size_t>(l)]);
  return i;
}

DiscreteState StateOf(int index) {
  DiscreteState s;
  for (int l = kNumTrafficLanes - 1; l >= 0; --l) {
    s.cell[static_cast<size_t>(l)] = CellOfCode(index % kLaneCodes);
    index /= kLaneCodes;
  }
  s.lateral = index;
  return s;
}

std::pair<int, int> ActiveFeatures(const DiscreteState& s) {
  const int lane = LaneOfLateral(s.lateral);
  int distance = -1;
  if (lane >= 1 && lane <= kNumTrafficLanes) {
    const int bin = BinOfCell(s.cell[static_cast<size_t>(lane - 1)]);
    if (bin != kNoCar) distance = DistanceFeature(bin);
  }
  return {lane, distance};
}

Eigen::VectorXd Features(const DiscreteState& s) {
  Eigen::VectorXd phi = Eigen::VectorXd::Zero(kNumFeatures);
  const auto [lane, distance] = ActiveFeatures(s);
  phi[lane] = 1.0;
  if (distance >= 0) phi[distance] = 1.0;
  return phi;
}

TrafficChain ChainOf(const TrafficSettings& traffic) {
  TrafficChain c;
  const double mean_gap = 0.5 * (traffic.gap_lo + traffic.gap_hi);
  const double window = (kWindowAhead - kWindowBehind) * kCarLength;
  for (int l = 0; l < kNumTrafficLanes; ++l) {
    const double closing = kEgoSpeed - 0.5 * (traffic.speed_lo[l] + traffic.speed_hi[l]);
    c.move[l] = std::min(1.0, closing * kDt / kCarLength);
    c.arrive[l] = std::min(1.0, kDt * closing / (mean_gap - window));
  }
  return c;
}

Result<engine::TabularMdp> BuildHighwayMdp(const TrafficSettings& traffic) {
  if (Status s = traffic.Validate(); !s) return s.error();
  const TrafficChain chain = ChainOf(traffic);
  engine::TransitionsBuilder builder(kNumStates, kNumActions);
  std::vector<Eigen::Triplet<double, int32_t>> features;
  for (int s = 0; s < kNumStates; ++s) {
    const DiscreteState ds = StateOf(s);
    const auto [lane, distance] = ActiveFeatures(ds);
    features.emplace_back(s, lane, 1.0);
    if (distance >= 0) features.emplace_back(s, distance, 1.0);
    // each lane's two outcomes: (code, probability)
    std::array<std::array<std::pair<int, double>, 2>, kNumTrafficLanes> outcomes;
    for (int l = 0; l < kNumTrafficLanes; ++l) {
      const int code = Code(ds.cell[static_cast<size_t>(l)]);
      if (code == 0) outcomes[l] = {{{Code(kWindowAhead - 1), chain.arrive[l]}, {0, 1.0 - chain.arrive[l]}}};
      else outcomes[l] = {{{code - 1, chain.move[l]}, {code, 1.0 - chain.move[l]}}};  // code 1 − 1 = none
    }
    for (int a = 0; a < kNumActions; ++a) {
      const int p = NextLateral(ds.lateral, a);
      for (int k = 0; k < 8; ++k) {
        double prob = 1.0;
        int next = p;
        for (int l = 0; l < kNumTrafficLanes; ++l) {
          const auto& [code, q] = outcomes[l][(k >> l) & 1];
          prob *= q;
          next = next * kLaneCodes + code;
        }
        if (prob > 0.0) builder.Add(s, a, next, prob);
      }
    }
  }
  Result<engine::Transitions> transitions = std::move(builder).Build();
  if (!transitions) return transitions.error();
  engine::TabularMdp mdp;
  mdp.transitions = std::move(*transitions);
  mdp.state_features.resize(kNumStates, kNumFeatures);
  mdp.state_features.setFromTriplets(features.begin(), features.end());
  mdp.feature_names = FeatureNames();
  mdp.initial = Eigen::VectorXd::Zero(kNumStates);
  mdp.initial[StateIndex(DiscreteState{})] = 1.0;
  mdp.gamma = kGamma;
  if (Status st = mdp.Validate(); !st) return st.error();
  return mdp;
}

}  // namespace apprentice::tasks::highway
