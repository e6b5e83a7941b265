// The gate rules of gating.h (shared ALGORITHMS.md §8; each paper cited there).

#include "engine/imitation/gating.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace apprentice::imitation {

double HgDaggerTau(const std::vector<double>& takeover_doubts) {
  const size_t n = takeover_doubts.size();
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  // Kelly et al. 2019 §IV: "the mean of the last 25 % of the doubt values logged at the
  // interventions"; ⌈n/4⌉ so that a short log still gives a value
  const size_t count = std::max<size_t>(1, (n + 3) / 4);
  const double sum = std::accumulate(takeover_doubts.end() - static_cast<long>(count), takeover_doubts.end(), 0.0);
  return sum / static_cast<double>(count);
}

bool EnsembleNoviceActs(double action_distance, double doubt, double tau, double chi) {
  return action_distance <= tau && doubt <= chi;
}

double ThriftyQuantile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double position = std::floor(q * static_cast<double>(values.size()));
  const size_t index = std::min(values.size() - 1, static_cast<size_t>(std::max(0.0, position)));
  return values[index];
}

double Median(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

SwitchOutput ThriftySwitch::Step(const SwitchInput& in, const ThriftyThresholds& t) {
  SwitchOutput out;
  if (!human_) {
    // robot mode: novelty is checked before risk (Hoque et al. 2021, Alg. 1; the authors' code
    // `continue`s so the human acts on this same observation)
    if (in.novelty > t.delta_h) {
      human_ = true, reason_ = Reason::kNovel;
    } else if (in.q < t.beta_h) {
      human_ = true, reason_ = Reason::kRisky;
    }
    out.switched_to_human = human_;
  }
  out.human = human_;
  out.reason = human_ ? reason_ : Reason::kNone;
  if (human_) {
    // human mode (also on the step that switched: the authors' loop `continue`s into expert mode
    // on the same observation): the human acts, then hands back only when the robot would act
    // like the human AND its Q_G is high enough
    if (in.discrepancy < t.delta_r && in.q > t.beta_r) {
      out.switched_to_robot = true;
      human_ = false, reason_ = Reason::kNone;
    }
  }
  return out;
}

}  // namespace apprentice::imitation
