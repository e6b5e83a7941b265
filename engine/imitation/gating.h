#pragma once
// The gates of the interactive imitation learners as small pure functions and one state machine,
// so that each rule is tested exactly (tests/engine/imitation/gating_test.cpp) and the learners
// (dagger_family.h) only feed them numbers. shared ALGORITHMS.md §8 states every rule; the
// papers:
//   * HG-DAgger: Kelly, Sidrane, Driggs-Campbell, Kochenderfer 2019, ICRA — doubt ξ(o) = ‖diag C(o)‖₂
//     logged at each takeover, τ = the mean of the last 25 % of that log.
//   * EnsembleDAgger: Menda, Driggs-Campbell, Kochenderfer 2018 (arXiv 1807.08364) — the novice
//     acts only if ‖a_nov − a_exp‖ ≤ τ and doubt ≤ χ.
//   * SafeDAgger: Zhang & Cho 2016 (arXiv 1605.06450) — the safety classifier's target
//     1[‖π(o) − π*(o)‖² > τ].
//   * ThriftyDAgger: Hoque et al. 2021, CoRL, Algorithm 1 and the authors' code
//     (thrifty/algos/thriftydagger.py) — robot → human if novelty > δ_h, else if Q_G < β_h; human →
//     robot only when ‖a_R − a_H‖² < δ_r and Q_G > β_r; thresholds from the target rate α.
//
// Thread contract: values and pure functions; a ThriftySwitch belongs to one thread.

#include <vector>

#include "engine/imitation/dataset.h"

namespace apprentice::imitation {

/// HG-DAgger's τ: the mean of the last ⌈n/4⌉ entries of the takeover-doubt log (n ≥ 1; the
/// log in takeover order). NaN for an empty log.
double HgDaggerTau(const std::vector<double>& takeover_doubts);

/// EnsembleDAgger's rule: the novice acts iff `action_distance` (‖a_nov − a_exp‖₂, not squared)
/// ≤ τ and `doubt` ≤ χ (both inclusive).
bool EnsembleNoviceActs(double action_distance, double doubt, double tau, double chi);

/// SafeDAgger's safety label: 1 (unsafe) iff ‖π(o) − π*(o)‖² > τ.
inline int SafeDaggerLabel(double squared_deviation, double tau) { return squared_deviation > tau ? 1 : 0; }

/// The q-quantile of `values` by ThriftyDAgger's rule: sorted(values)[⌊q·n⌋] (clamped to the last
/// element; the authors' `sorted(...)[int(q * len)]`). NaN for no values.
double ThriftyQuantile(std::vector<double> values, double q);
/// The median (the authors' np.median: the mean of the two middle values for even n).
double Median(std::vector<double> values);

/// ThriftyDAgger's four thresholds.
struct ThriftyThresholds {
  double delta_h = 0.0;   ///< novelty above it: robot → human ("novel")
  double beta_h = 0.48;   ///< Q_G below it: robot → human ("risky")
  double delta_r = 0.0;   ///< ‖a_R − a_H‖² below it (and Q_G > β_r): human → robot
  double beta_r = 0.495;  ///< Q_G above it (and the discrepancy rule): human → robot
};

/// What the switch sees at one step. `discrepancy` is ‖a_R − a_H‖² (only read while the human
/// is in control).
struct SwitchInput {
  double novelty = 0.0;
  double q = 1.0;
  double discrepancy = 0.0;
};

/// Who controls this step and why.
struct SwitchOutput {
  bool human = false;           ///< the human (person or expert) acts at this step
  Reason reason = Reason::kNone;///< kNovel / kRisky while the human acts, else kNone
  bool switched_to_human = false;  ///< this step began an intervention
  bool switched_to_robot = false;  ///< the human hands back after this step
};

/// ThriftyDAgger's switching rule as the authors' code runs it: in robot mode the step's
/// observation is checked first for novelty, then for risk, and a switch hands this same step to
/// the human; in human mode (including the step that switched) the human acts this step, and
/// control returns to the robot from the next step when both hand-back conditions hold.
class ThriftySwitch {
 public:
  SwitchOutput Step(const SwitchInput& in, const ThriftyThresholds& t);
  bool HumanInControl() const { return human_; }
  /// Back to robot control (a new episode).
  void Reset() { human_ = false, reason_ = Reason::kNone; }

 private:
  bool human_ = false;
  Reason reason_ = Reason::kNone;
};

}  // namespace apprentice::imitation
