// Q_risk (engine/imitation/q_risk.h) against the exact discounted success probability of a small
// chain: positions 0..3 and a goal 4; each step moves right with probability 0.8 and falls into an
// pit with probability 0.2, which ends the episode without reward (a fatal end is terminal; only
// time limits are not). With r = 1 on the step that reaches the goal,
// Q(s) = Σ_k γ^k P(reach at step k+1) = 0.8^{4−s} γ^{3−s}.

#include "engine/imitation/q_risk.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/rng.h"

namespace apprentice::imitation {
namespace {

constexpr int kPit = 5, kGoal = 4;

Eigen::VectorXd OneHot(int s) {
  Eigen::VectorXd o = Eigen::VectorXd::Zero(6);
  o[s] = 1.0;
  return o;
}

TEST(QRisk, MatchesTheExactSuccessProbabilityOnASmallChain) {
  const double gamma = 0.9999;
  engine::Rng rng(3);
  std::vector<QTransition> data;
  const Eigen::VectorXd a = Eigen::VectorXd::Zero(1);  // the robot's one action
  for (int episode = 0; episode < 400; ++episode) {
    int s = static_cast<int>(rng.UniformInt(4));
    for (int t = 0; t < 10; ++t) {
      const int next = rng.Uniform() < 0.8 ? s + 1 : kPit;
      const bool success = next == kGoal;
      data.push_back({OneHot(s), a, OneHot(next), success ? 1.0 : 0.0, success || next == kPit});
      if (success || next == kPit) break;
      s = next;
    }
  }
  QRiskOptions o;
  o.gamma = gamma;
  o.steps = 6000;
  o.seed = 5;
  QRisk q(6, 1, o);
  Result<double> loss = q.Train(data, [&](const Eigen::VectorXd&) { return a; });
  ASSERT_TRUE(loss.ok()) << loss.error().message;
  double mae = 0.0;
  for (int s : {0, 1, 2, 3}) {
    const double exact = std::pow(0.8, 4 - s) * std::pow(gamma, 3 - s);
    const double learned = q.Value(OneHot(s), a);
    mae += std::abs(learned - exact) / 4.0;
    EXPECT_NEAR(learned, exact, 0.1) << "state " << s;
  }
  EXPECT_LT(mae, 0.05);
}

TEST(QRisk, UntrainedIsAHalfAndBadInputFails) {
  QRisk q(2, 1, {});
  EXPECT_EQ(q.Value(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(1)), 0.5);
  EXPECT_FALSE(q.Train({}, [](const Eigen::VectorXd&) { return Eigen::VectorXd::Zero(1); }).ok());
  std::vector<QTransition> bad = {{Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(1), Eigen::VectorXd::Zero(3), 0, false}};
  EXPECT_FALSE(q.Train(bad, [](const Eigen::VectorXd&) { return Eigen::VectorXd::Zero(1); }).ok());
}

}  // namespace
}  // namespace apprentice::imitation
