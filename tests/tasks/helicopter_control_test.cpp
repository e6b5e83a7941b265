// The helicopter's optimal control (tasks/helicopter/ilqr.h, docs/helicopter.md): iLQR against an
// independent reference (on a linear model with a quadratic cost, the condensed quadratic
// programme solved as one linear system), the learned model's analytic Jacobians against central
// differences, and the receding-horizon iLQR flying a flip in the true Box2D simulator.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>

#include "engine/rng.h"
#include "tasks/helicopter/ilqr.h"
#include "tasks/helicopter/learning.h"

namespace apprentice::tasks::helicopter {
namespace {

// x' = A x + B u + c
class LinearStepModel final : public StepModel {
 public:
  LinearStepModel(StateMatrix a, ControlMatrix b, State c) : a_(a), b_(b), c_(c) {}
  State Next(const State& x, const Controls& u) const override { return a_ * x + b_ * u + c_; }
  void Jacobians(const State&, const Controls&, StateMatrix* a, ControlMatrix* b) const override { *a = a_, *b = b_; }
  StateMatrix a_;
  ControlMatrix b_;
  State c_;
};

double Uniform(engine::Rng& rng, double lo, double hi) { return lo + (hi - lo) * rng.Uniform(); }

// The optimum of the LQ problem by condensing: x_t = S_t U + f_t, then J(U) is one quadratic in U,
// minimised by (Σ S_tᵀQ_tS_t + R̄) U = Σ S_tᵀQ_t(x*_t − f_t) + R̄ U*. No Riccati recursion.
Eigen::VectorXd CondensedOptimum(const LinearStepModel& m, const TrackingCost& cost, const State& x0) {
  const int T = cost.Steps();
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2 * T, 2 * T);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(2 * T);
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(6, 2 * T);
  State f = x0;
  for (int t = 0; t <= T; ++t) {
    const Eigen::MatrixXd Q = cost.q[static_cast<size_t>(t)].asDiagonal();
    H += S.transpose() * Q * S;
    g += S.transpose() * Q * (cost.x_ref[static_cast<size_t>(t)] - f);
    if (t == T) break;
    H.block<2, 2>(2 * t, 2 * t) += Eigen::Matrix2d(cost.r.asDiagonal());
    g.segment<2>(2 * t) += cost.r.cwiseProduct(cost.u_ref[static_cast<size_t>(t)]);
    S = (m.a_ * S).eval();
    S.block<6, 2>(0, 2 * t) += m.b_;
    f = m.a_ * f + m.c_;
  }
  return H.ldlt().solve(g);
}

TEST(HelicopterIlqr, OnALinearModelWithQuadraticCostOneIterationIsTheExactLqrOptimum) {
  engine::Rng rng(5);
  StateMatrix a = StateMatrix::Identity();
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) a(i, j) += Uniform(rng, -0.05, 0.05);
  ControlMatrix b;
  for (int i = 0; i < 6; ++i) b.row(i) << Uniform(rng, -0.2, 0.2), Uniform(rng, -0.2, 0.2);
  State c;
  for (int i = 0; i < 6; ++i) c[i] = Uniform(rng, -0.1, 0.1);
  const LinearStepModel model(a, b, c);
  const int T = 40;
  TrackingCost cost;
  for (int t = 0; t <= T; ++t) {
    State xr, q;
    for (int i = 0; i < 6; ++i) xr[i] = std::sin(0.1 * t + i), q[i] = Uniform(rng, 0.5, 5.0);
    cost.x_ref.push_back(xr), cost.q.push_back(q);
    if (t < T) cost.u_ref.push_back(Controls(Uniform(rng, -1, 1), Uniform(rng, -1, 1)));
  }
  cost.r = Controls(0.3, 0.7);
  State x0;
  x0 << 1, -2, 0.5, 0, 0.3, -1;
  IlqrOptions one;
  one.max_iterations = 1;
  const IlqrSolution s = SolveIlqr(model, cost, x0, std::vector<Controls>(T, Controls(5.0, -3.0)), one);
  const Eigen::VectorXd ref = CondensedOptimum(model, cost, x0);
  double worst = 0.0;
  for (int t = 0; t < T; ++t) worst = std::max(worst, (s.controls[static_cast<size_t>(t)] - ref.segment<2>(2 * t)).cwiseAbs().maxCoeff());
  EXPECT_EQ(s.iterations, 1);
  EXPECT_LT(worst, 1e-9 * std::max(1.0, ref.cwiseAbs().maxCoeff())) << "one iLQR iteration is the LQ optimum";
  // the feedback gain is the optimum's sensitivity to the start: ∂u*_0/∂x0 = K_0 (U* is affine in x0)
  for (int i = 0; i < 6; ++i) {
    State x1 = x0;
    x1[i] += 1.0;
    const Eigen::VectorXd ref1 = CondensedOptimum(model, cost, x1);
    EXPECT_LT((ref1.head<2>() - ref.head<2>() - s.gains[0].col(i)).cwiseAbs().maxCoeff(), 1e-8);
  }
  // a second iteration finds nothing left to improve
  const IlqrSolution more = SolveIlqr(model, cost, x0, std::vector<Controls>(T, Controls(5.0, -3.0)));
  EXPECT_TRUE(more.converged);
  EXPECT_NEAR(more.cost, s.cost, 1e-9 * s.cost);
}

TEST(HelicopterIlqr, TheLearnedModelsJacobiansMatchCentralDifferences) {
  const LearnedStepModel m(TrueDynamics(Vehicle{}));
  State x;
  x << 1.0, 8.0, 2.4, 1.5, -0.7, 3.0;
  const Controls u(55.0, -4.0);
  StateMatrix a;
  ControlMatrix b;
  m.Jacobians(x, u, &a, &b);
  for (int i = 0; i < 6; ++i) {
    State d = State::Zero();
    d[i] = 1e-6;
    EXPECT_LT((a.col(i) - (m.Next(x + d, u) - m.Next(x - d, u)) / 2e-6).cwiseAbs().maxCoeff(), 1e-7) << "column " << i;
  }
  for (int j = 0; j < 2; ++j) {
    Controls d = Controls::Zero();
    d[j] = 1e-6;
    EXPECT_LT((b.col(j) - (m.Next(x, u + d) - m.Next(x, u - d)) / 2e-6).cwiseAbs().maxCoeff(), 1e-7) << "column " << j;
  }
}

const Apprenticeship& Flip() {
  static const Apprenticeship a = [] {
    Airfield field;
    field.manoeuvre = "flip";
    return LearnManoeuvre(LoadFlights(APPRENTICE_ASSETS_DIR "/helicopter/flights-flip.json").value(), field).value();
  }();
  return a;
}

TEST(HelicopterIlqr, RecedingHorizonIlqrOnTheLearnedModelFliesTheFlipInTheTrueSimulator) {
  const Apprenticeship& a = Flip();
  const RecedingFlight r = FlyReceding(LearnedStepModel(a.model), a.target, a.reward, 0.6, 1000);
  const TrackingError e = Tracking(r.flight, a.target);
  const double turned = r.flight.states.back()[2] - r.flight.states.front()[2];
  std::printf("flip, receding iLQR: %.3f m %.3f rad, %d plans, %.2f iterations each, turned %.2f rad\n", e.position,
              e.pitch, r.plans, r.mean_iterations, turned);
  EXPECT_FALSE(e.crashed) << "no ground contact";
  EXPECT_TRUE(e.completed);
  EXPECT_NEAR(turned, 2 * M_PI, 0.3) << "a full rotation";
  double lowest = 1e9;
  for (const State& x : r.flight.states) lowest = std::min(lowest, x[1]);
  EXPECT_GT(lowest, 0.5);
  EXPECT_LT(e.position, 0.3);
  EXPECT_LT(e.pitch, 0.1);
  // open loop, the same mean controls crash: the feedback is what flies it
  EXPECT_TRUE(Tracking(FlyTarget(a.target, nullptr, 0.6, 1000), a.target).crashed);
}

TEST(HelicopterReward, FeatureMatchingMovesTheWeightsAndImprovesTheWorstFeatureOnUnseenGusts) {
  const Apprenticeship& a = Flip();
  const FeatureMatching& m = a.matching;
  std::printf("flip, MWAL: margin uniform %.3f -> learned %.3f (iterate %d)\n  w  ", m.margin_initial, m.margin, m.chosen);
  for (int j = 0; j < kNumRewardFeatures; ++j) std::printf(" %s %.3f", RewardFeatureNames()[static_cast<size_t>(j)].c_str(), m.weights[j]);
  std::printf("\n  φ uniform");
  for (int j = 0; j < kNumRewardFeatures; ++j) std::printf(" %.3f", m.features_initial[j]);
  std::printf("\n  φ learned");
  for (int j = 0; j < kNumRewardFeatures; ++j) std::printf(" %.3f", m.features[j]);
  std::printf("\n");
  EXPECT_GT((m.weights - m.initial).cwiseAbs().maxCoeff(), 0.02) << "the learned weights are not the initial ones";
  EXPECT_NEAR(m.weights.sum(), 1.0, 1e-12);
  EXPECT_GT(m.margin, m.margin_initial) << "the worst feature relative to the teacher improved in training";
  // on the test gusts (seed 1000, not trained on), the receding iLQR with each reward: MWAL's
  // objective, the worst feature relative to the teacher, is at least as good with the learned
  // weights (position and pitch RMS are printed; docs/helicopter.md reports them)
  const LearnedStepModel model(a.model);
  const Flight fu = FlyReceding(model, a.target, a.reward_uniform, 0.6, 1000).flight;
  const Flight fl = FlyReceding(model, a.target, m.reward, 0.6, 1000).flight;
  const TrackingError uniform = Tracking(fu, a.target), learned = Tracking(fl, a.target);
  const double margin_u = (RewardFeatures::Ones() - FeaturesOf(fu, a.target, m.teacher)).minCoeff();
  const double margin_l = (RewardFeatures::Ones() - FeaturesOf(fl, a.target, m.teacher)).minCoeff();
  std::printf("flip, receding iLQR on the test gusts: uniform %.3f m %.3f rad margin %.3f, feature matching %.3f m %.3f rad margin %.3f\n",
              uniform.position, uniform.pitch, margin_u, learned.position, learned.pitch, margin_l);
  EXPECT_TRUE(learned.completed);
  EXPECT_GE(margin_l, margin_u);
}

}  // namespace
}  // namespace apprentice::tasks::helicopter
