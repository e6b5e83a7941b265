#include "tasks/helicopter/ilqr.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace apprentice::tasks::helicopter {

void LearnedStepModel::Jacobians(const State& x, const Controls& u, StateMatrix* a, ControlMatrix* b) const {
  // â = W φ(x, u) with φ = [1, vx, vz, ω, u₁ sin θ, u₁ cos θ, u₂]; v' = v + Δt â, p' = p + Δt v'
  const double s = std::sin(x[2]), c = std::cos(x[2]);
  Eigen::Matrix<double, kNumDynamicsFeatures, 6> dphi_dx = Eigen::Matrix<double, kNumDynamicsFeatures, 6>::Zero();
  dphi_dx(1, 3) = 1.0, dphi_dx(2, 4) = 1.0, dphi_dx(3, 5) = 1.0;
  dphi_dx(4, 2) = u[0] * c, dphi_dx(5, 2) = -u[0] * s;
  Eigen::Matrix<double, kNumDynamicsFeatures, 2> dphi_du = Eigen::Matrix<double, kNumDynamicsFeatures, 2>::Zero();
  dphi_du(4, 0) = s, dphi_du(5, 0) = c, dphi_du(6, 1) = 1.0;
  const Eigen::Matrix<double, 3, 6> da_dx = model_.weights * dphi_dx;
  const Eigen::Matrix<double, 3, 2> da_du = model_.weights * dphi_du;
  Eigen::Matrix<double, 3, 6> dv_dx = kDt * da_dx;
  dv_dx.rightCols<3>() += Eigen::Matrix3d::Identity();
  a->bottomRows<3>() = dv_dx;
  a->topRows<3>() = kDt * dv_dx;
  a->topLeftCorner<3, 3>() += Eigen::Matrix3d::Identity();
  b->bottomRows<3>() = kDt * da_du;
  b->topRows<3>() = kDt * kDt * da_du;
}

double TrackingCost::Evaluate(const std::vector<State>& x, const std::vector<Controls>& u) const {
  double j = 0.0;
  for (int t = 0; t <= Steps(); ++t) {
    const State d = x[static_cast<size_t>(t)] - x_ref[static_cast<size_t>(t)];
    j += d.dot(q[static_cast<size_t>(t)].cwiseProduct(d));
    if (t < Steps()) {
      const Controls e = u[static_cast<size_t>(t)] - u_ref[static_cast<size_t>(t)];
      j += e.dot(r.cwiseProduct(e));
    }
  }
  return j;
}

Controls IlqrSolution::Act(int t, const State& x, const Vehicle* limits) const {
  const size_t i = static_cast<size_t>(std::clamp(t, 0, static_cast<int>(controls.size()) - 1));
  const Controls u = controls[i] + gains[i] * (x - states[i]);
  return limits ? limits->Clamp(u) : u;
}

namespace {

constexpr double kMuMin = 1e-6, kDelta0 = 2.0, kMuMax = 1e10;

struct Pass {
  std::vector<Eigen::Matrix<double, 2, 6>> K;
  std::vector<Controls> k;
  double dv1 = 0.0, dv2 = 0.0;  ///< Σ kᵀQ_u and ½ Σ kᵀQ_uu k
};

// The backward pass about (x, u); false when Q̃_uu is not positive definite somewhere.
bool Backward(const std::vector<StateMatrix>& A, const std::vector<ControlMatrix>& B, const TrackingCost& cost,
              const std::vector<State>& x, const std::vector<Controls>& u, double mu, Pass* p) {
  const int T = cost.Steps();
  State vx = 2.0 * cost.q[static_cast<size_t>(T)].cwiseProduct(x[static_cast<size_t>(T)] - cost.x_ref[static_cast<size_t>(T)]);
  StateMatrix vxx = StateMatrix(2.0 * cost.q[static_cast<size_t>(T)].asDiagonal());
  p->dv1 = p->dv2 = 0.0;
  const Eigen::Matrix2d luu = 2.0 * cost.r.asDiagonal();
  for (int t = T - 1; t >= 0; --t) {
    const size_t i = static_cast<size_t>(t);
    const StateMatrix& a = A[i];
    const ControlMatrix& b = B[i];
    const State lx = 2.0 * cost.q[i].cwiseProduct(x[i] - cost.x_ref[i]);
    const Controls lu = 2.0 * cost.r.cwiseProduct(u[i] - cost.u_ref[i]);
    const State qx = lx + a.transpose() * vx;
    const Controls qu = lu + b.transpose() * vx;
    const Eigen::Matrix<double, 2, 6> btv = b.transpose() * vxx;
    const StateMatrix qxx = StateMatrix(2.0 * cost.q[i].asDiagonal()) + a.transpose() * vxx * a;
    const Eigen::Matrix2d quu = luu + btv * b;
    const Eigen::Matrix<double, 2, 6> qux = btv * a;
    const Eigen::Matrix2d quu_reg = quu + mu * b.transpose() * b;
    const Eigen::Matrix<double, 2, 6> qux_reg = qux + mu * b.transpose() * a;
    const Eigen::LLT<Eigen::Matrix2d> llt(quu_reg);
    if (llt.info() != Eigen::Success) return false;
    const Controls k = -llt.solve(qu);
    const Eigen::Matrix<double, 2, 6> K = -llt.solve(qux_reg);
    p->k[i] = k, p->K[i] = K;
    p->dv1 += k.dot(qu), p->dv2 += 0.5 * k.dot(quu * k);
    vx = qx + K.transpose() * quu * k + K.transpose() * qu + qux.transpose() * k;
    vxx = qxx + K.transpose() * quu * K + K.transpose() * qux + qux.transpose() * K;
    vxx = 0.5 * (vxx + vxx.transpose()).eval();
  }
  return true;
}

}  // namespace

IlqrSolution SolveIlqr(const StepModel& model, const TrackingCost& cost, const State& x0, std::vector<Controls> u_init,
                       const IlqrOptions& options) {
  const int T = cost.Steps();
  IlqrSolution s;
  s.controls = std::move(u_init);
  s.controls.resize(static_cast<size_t>(T), Controls::Zero());
  if (options.limits)
    for (Controls& u : s.controls) u = options.limits->Clamp(u);
  s.states.assign(static_cast<size_t>(T + 1), x0);
  for (int t = 0; t < T; ++t) s.states[static_cast<size_t>(t + 1)] = model.Next(s.states[static_cast<size_t>(t)], s.controls[static_cast<size_t>(t)]);
  s.cost = cost.Evaluate(s.states, s.controls);
  s.gains.assign(static_cast<size_t>(T), Eigen::Matrix<double, 2, 6>::Zero());
  if (T == 0) return s;
  std::vector<StateMatrix> A(static_cast<size_t>(T));
  std::vector<ControlMatrix> B(static_cast<size_t>(T));
  Pass pass{std::vector<Eigen::Matrix<double, 2, 6>>(static_cast<size_t>(T)), std::vector<Controls>(static_cast<size_t>(T))};
  std::vector<State> xn(static_cast<size_t>(T + 1));
  std::vector<Controls> un(static_cast<size_t>(T));
  double mu = 0.0, delta = 1.0;
  auto raise = [&] {
    delta = std::max(kDelta0, delta * kDelta0);
    mu = std::max(kMuMin, mu * delta);
  };
  for (int iter = 0; iter < options.max_iterations; ++iter) {
    for (int t = 0; t < T; ++t)
      model.Jacobians(s.states[static_cast<size_t>(t)], s.controls[static_cast<size_t>(t)], &A[static_cast<size_t>(t)], &B[static_cast<size_t>(t)]);
    bool ok = false;
    while (mu <= kMuMax && !(ok = Backward(A, B, cost, s.states, s.controls, mu, &pass))) raise();
    if (!ok) break;
    bool accepted = false;
    for (double alpha = 1.0; alpha >= 1.0 / 1024.0; alpha *= 0.5) {
      xn[0] = x0;
      for (int t = 0; t < T; ++t) {
        const size_t i = static_cast<size_t>(t);
        Controls u = s.controls[i] + alpha * pass.k[i] + pass.K[i] * (xn[i] - s.states[i]);
        if (options.limits) u = options.limits->Clamp(u);
        un[i] = u;
        xn[i + 1] = model.Next(xn[i], u);
      }
      const double jn = cost.Evaluate(xn, un);
      const double expected = -(alpha * pass.dv1 + alpha * alpha * pass.dv2);
      if (std::isfinite(jn) && jn < s.cost && (expected <= 0.0 || (s.cost - jn) >= 1e-4 * expected)) {
        const double reduction = (s.cost - jn) / std::max(s.cost, 1e-300);
        s.states.swap(xn), s.controls.swap(un), s.gains = pass.K, s.cost = jn;
        ++s.iterations;
        accepted = true;
        delta = std::min(1.0 / kDelta0, delta / kDelta0);
        mu = mu * delta >= kMuMin ? mu * delta : 0.0;
        if (reduction < options.tolerance) s.converged = true;
        break;
      }
    }
    if (s.converged) break;
    if (!accepted) {
      // no step improves the cost: a (local) optimum when the expected reduction is round-off
      s.gains = pass.K;
      if (-(pass.dv1 + pass.dv2) <= options.tolerance * std::max(s.cost, 1e-300)) {
        s.converged = true;
        break;
      }
      raise();
      if (mu > kMuMax) break;
    }
  }
  return s;
}

TrackingCost WindowCost(const IntendedTrajectory& target, const Reward& reward, int begin, int steps) {
  TrackingCost c;
  c.r = reward.r;
  for (int t = begin; t <= begin + steps; ++t) {
    c.x_ref.push_back(target.states[static_cast<size_t>(t)]);
    c.q.push_back(reward.q[static_cast<size_t>(t)]);
    if (t < begin + steps) c.u_ref.push_back(target.controls[static_cast<size_t>(t)]);
  }
  return c;
}

RecedingController::RecedingController(std::shared_ptr<const StepModel> model, std::shared_ptr<const IntendedTrajectory> target,
                                       Reward reward, const RecedingOptions& options, const Vehicle& vehicle)
    : model_(std::move(model)), target_(std::move(target)), reward_(std::move(reward)), options_(options), vehicle_(vehicle) {}

void RecedingController::Reset() { plan_ = IlqrSolution{}, plan_start_ = 0, plans_ = 0, iterations_ = 0; }

Controls RecedingController::Act(int t, const State& x) {
  const IntendedTrajectory& target = *target_;
  const int N = target.Size();
  if (N < 1) return vehicle_.Clamp(Controls(vehicle_.Hover(), 0.0));
  if (plans_ > 0 && t < plan_start_) Reset();  // a new flight
  const int steps = std::min(options_.horizon_steps, N - 1 - t);
  if (steps >= 1 && (plans_ == 0 || t - plan_start_ >= options_.replan_every)) {
    // warm start: the last plan's controls from t on, then the target's
    std::vector<Controls> init;
    init.reserve(static_cast<size_t>(steps));
    for (int s = 0; s < steps; ++s) {
      const int j = t - plan_start_ + s;
      init.push_back(plans_ > 0 && j < static_cast<int>(plan_.controls.size()) ? plan_.controls[static_cast<size_t>(j)]
                                                                               : target.controls[static_cast<size_t>(t + s)]);
    }
    IlqrOptions io;
    io.max_iterations = options_.iterations_per_plan;
    io.limits = &vehicle_;
    plan_ = SolveIlqr(*model_, WindowCost(target, reward_, t, steps), x, std::move(init), io);
    plan_start_ = t, iterations_ += plan_.iterations, ++plans_;
  }
  if (plans_ > 0 && !plan_.controls.empty()) return plan_.Act(t - plan_start_, x, &vehicle_);
  return vehicle_.Clamp(target.controls[static_cast<size_t>(std::clamp(t, 0, N - 1))]);
}

RecedingFlight FlyReceding(const StepModel& model, const IntendedTrajectory& target, const Reward& reward, double gust,
                           uint64_t seed, const RecedingOptions& options, const Vehicle& vehicle) {
  RecedingFlight out;
  const int N = target.Size();
  if (N < 2) return out;
  // non-owning: the controller lives only in this call
  RecedingController controller(std::shared_ptr<const StepModel>(&model, [](const StepModel*) {}),
                                std::shared_ptr<const IntendedTrajectory>(&target, [](const IntendedTrajectory*) {}), reward, options,
                                vehicle);
  Simulator sim(vehicle, target.states.front(), Gusts{gust, 1.0}, seed);
  out.flight.pilot = "scripted", out.flight.seed = seed;
  for (int t = 0; t < N && !sim.crashed(); ++t) {
    const Controls u = controller.Act(t, sim.state());
    out.flight.states.push_back(sim.state()), out.flight.controls.push_back(u);
    sim.Step(u);
  }
  out.plans = controller.Plans();
  out.mean_iterations = out.plans > 0 ? static_cast<double>(controller.Iterations()) / out.plans : 0.0;
  return out;
}

}  // namespace apprentice::tasks::helicopter
