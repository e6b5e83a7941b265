// The gates' rules exactly (engine/imitation/gating.h; shared ALGORITHMS.md §8 and its "Checks a
// test suite can make" 8): ThriftyDAgger's switching on a scripted sequence with hand-derived
// switch times, its quantile thresholds on fresh draws, HG-DAgger's τ on a fixed log, and
// EnsembleDAgger's truth table.

#include "engine/imitation/gating.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/rng.h"

namespace apprentice::imitation {
namespace {

TEST(ThriftySwitch, ScriptedSequenceSwitchesAtTheHandDerivedSteps) {
  ThriftyThresholds t;
  t.delta_h = 0.5, t.beta_h = 0.4, t.delta_r = 0.1, t.beta_r = 0.6;
  struct Row {
    SwitchInput in;
    bool human;        // who acts at this step
    Reason reason;
    bool to_human, to_robot;
  };
  const std::vector<Row> script = {
      {{0.1, 0.9, 0.0}, false, Reason::kNone, false, false},   // 0: familiar and safe: robot
      {{0.7, 0.2, 0.5}, true, Reason::kNovel, true, false},    // 1: novel AND risky: novelty is checked first
      {{0.1, 0.9, 0.05}, true, Reason::kNovel, false, true},   // 2: human acts, both hand-back tests hold
      {{0.1, 0.3, 0.0}, true, Reason::kRisky, true, false},    // 3: not novel but Q < β_h: risky
      {{0.1, 0.5, 0.05}, true, Reason::kRisky, false, false},  // 4: discrepancy small but Q ≤ β_r: stay
      {{0.1, 0.9, 0.2}, true, Reason::kRisky, false, false},   // 5: Q high but discrepancy ≥ δ_r: stay
      {{0.1, 0.9, 0.05}, true, Reason::kRisky, false, true},   // 6: both hold: back after this step
      {{0.5, 0.4, 9.0}, false, Reason::kNone, false, false},   // 7: at the thresholds exactly: robot (strict)
      {{0.6, 0.9, 0.01}, true, Reason::kNovel, true, true},    // 8: switch and hand back on one step
      {{0.1, 0.9, 9.0}, false, Reason::kNone, false, false},   // 9: robot again
  };
  ThriftySwitch sw;
  for (size_t k = 0; k < script.size(); ++k) {
    SCOPED_TRACE("step " + std::to_string(k));
    const SwitchOutput out = sw.Step(script[k].in, t);
    EXPECT_EQ(out.human, script[k].human);
    EXPECT_EQ(out.reason, script[k].reason);
    EXPECT_EQ(out.switched_to_human, script[k].to_human);
    EXPECT_EQ(out.switched_to_robot, script[k].to_robot);
  }
  // the discrepancy never matters while the robot drives
  ThriftySwitch robot;
  EXPECT_FALSE(robot.Step({0.1, 0.9, 100.0}, t).human);
}

TEST(ThriftyThresholds, QuantileRuleAndMedianMatchTheAuthorsIndexing) {
  const std::vector<double> v = {5, 1, 4, 2, 3, 9, 8, 7, 6, 10};  // sorted 1..10
  EXPECT_EQ(ThriftyQuantile(v, 0.99), 10);  // sorted[⌊9.9⌋] = sorted[9]
  EXPECT_EQ(ThriftyQuantile(v, 0.5), 6);    // sorted[5]
  EXPECT_EQ(ThriftyQuantile(v, 0.01), 1);   // sorted[0]
  EXPECT_EQ(ThriftyQuantile(v, 1.0), 10);   // clamped
  EXPECT_EQ(Median(v), 5.5);
  EXPECT_TRUE(std::isnan(ThriftyQuantile({}, 0.5)));
}

// ALGORITHMS.md check 8: δ_h from 1e4 i.i.d. values flags 0.010 ± 0.0009 of 1e5 new draws. The
// ± 0.0009 is 3 standard errors of the fresh draws' binomial count (√(0.01·0.99/1e5) = 3.1e-4)
// around the rate the threshold really has, P(X > δ_h) = e^{−δ_h} for Exp(1) values; that rate
// itself differs from α by the threshold's estimation from 1e4 values (SE √(0.01·0.99/1e4) =
// 1e-3), which the ± 0.0009 does not cover (seed 1 flags 0.01109). So: the fresh draws within
// 0.0009 of e^{−δ_h}; e^{−δ_h} within 3 of its SEs of α; and 20 seeds' mean within 3 SEs of α.
struct Flagged {
  double fraction;  // of 1e5 fresh draws above δ_h
  double rate;      // e^{−δ_h}, the exact exceedance probability of the estimated threshold
};
Flagged FlaggedFraction(uint64_t seed, double alpha) {
  engine::Rng rng(seed);
  std::vector<double> held_out(10000);
  for (double& x : held_out) x = -std::log(1.0 - rng.Uniform());  // exponential novelty values
  const double delta_h = ThriftyQuantile(held_out, 1.0 - alpha);
  int flagged = 0;
  for (int i = 0; i < 100000; ++i) flagged += -std::log(1.0 - rng.Uniform()) > delta_h ? 1 : 0;
  return {flagged / 1e5, std::exp(-delta_h)};
}

TEST(ThriftyThresholds, NoveltyThresholdFlagsTheTargetRateOfFreshDraws) {
  const Flagged one = FlaggedFraction(1, 0.01);
  EXPECT_NEAR(one.fraction, one.rate, 0.0009);
  EXPECT_NEAR(one.rate, 0.010, 3 * std::sqrt(0.01 * 0.99 / 1e4));
  double sum = 0.0;
  const int seeds = 20;
  for (int s = 0; s < seeds; ++s) sum += FlaggedFraction(100 + s, 0.01).fraction;
  const double se = std::sqrt(0.01 * 0.99 / 1e4 + 0.01 * 0.99 / 1e5) / std::sqrt(seeds);
  EXPECT_NEAR(sum / seeds, 0.010, 3 * se);
}

TEST(HgDaggerTau, MeanOfTheLastQuarterOfTheTakeoverLog) {
  EXPECT_DOUBLE_EQ(HgDaggerTau({0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6}), 1.5);  // last 2 of 8
  EXPECT_DOUBLE_EQ(HgDaggerTau({1, 2, 3, 4, 5}), 4.5);                          // ⌈5/4⌉ = 2
  EXPECT_DOUBLE_EQ(HgDaggerTau({3, 9, 1, 2, 8, 4, 7, 5, 6, 0, 2, 4}), 2.0);      // last 3 of 12: 0, 2, 4 (order kept)
  EXPECT_DOUBLE_EQ(HgDaggerTau({0.7}), 0.7);
}

TEST(EnsembleDagger, TruthTableOfTheNoviceRule) {
  const double tau = 0.5, chi = 0.1;
  EXPECT_TRUE(EnsembleNoviceActs(0.2, 0.05, tau, chi));   // close and sure
  EXPECT_FALSE(EnsembleNoviceActs(0.8, 0.05, tau, chi));  // far
  EXPECT_FALSE(EnsembleNoviceActs(0.2, 0.30, tau, chi));  // unsure
  EXPECT_FALSE(EnsembleNoviceActs(0.8, 0.30, tau, chi));  // both
  EXPECT_TRUE(EnsembleNoviceActs(0.5, 0.1, tau, chi));    // both at their bounds: ≤ is inclusive
}

TEST(SafeDagger, LabelIsTheStrictDeviationTest) {
  EXPECT_EQ(SafeDaggerLabel(0.3, 0.25), 1);
  EXPECT_EQ(SafeDaggerLabel(0.25, 0.25), 0);
  EXPECT_EQ(SafeDaggerLabel(0.0, 0.25), 0);
}

}  // namespace
}  // namespace apprentice::imitation
