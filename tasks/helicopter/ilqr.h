#pragma once
// Iterative LQR (iLQR, the Gauss–Newton form of DDP) on a step model and a quadratic tracking
// cost, and a receding-horizon controller built on it (docs/helicopter.md, "Control by iLQR").
//
// Li & Todorov, "Iterative linear quadratic regulator design for nonlinear biological movement
// systems", ICINCO 2004: linearise the dynamics about the current trajectory, solve the LQ
// sub-problem by a Riccati-like backward pass, roll the new controls out on the nonlinear model.
// Tassa, Erez & Todorov, "Synthesis and stabilization of complex behaviors through online
// trajectory optimization", IROS 2012: the regularisation and the line search used here:
//   - backward pass: with V' the next step's value,
//       Q_x = l_x + Aᵀ V'_x,  Q_u = l_u + Bᵀ V'_x,  Q_xx = l_xx + Aᵀ V'_xx A,
//       Q̃_uu = l_uu + Bᵀ (V'_xx + μ I) B,  Q̃_ux = Bᵀ (V'_xx + μ I) A,
//       k = −Q̃_uu⁻¹ Q_u,  K = −Q̃_uu⁻¹ Q̃_ux,
//       V_x = Q_x + Kᵀ Q_uu k + Kᵀ Q_u + Q_uxᵀ k,  V_xx = Q_xx + Kᵀ Q_uu K + Kᵀ Q_ux + Q_uxᵀ K
//    ; a Q̃_uu that is not positive definite raises μ and restarts the pass;
//   - μ's schedule: on a raise Δ ← max(Δ₀, Δ Δ₀), μ ← max(μ_min, μ Δ); on a
//     success Δ ← min(1/Δ₀, Δ/Δ₀), μ ← μ Δ, or 0 below μ_min; Δ₀ = 2, μ_min = 1e-6; μ starts at 0,
//     so on a linear model with a quadratic cost the first iteration is the exact LQR solution;
//   - forward pass with a backtracking line search over α ∈ {1, ½, ¼, …, 2⁻¹⁰}:
//       û_t = u_t + α k_t + K_t (x̂_t − x_t),  x̂_{t+1} = f(x̂_t, û_t),
//     accepted when the actual reduction is at least 1e-4 times the expected one,
//     ΔJ(α) = −(α Σ kᵀQ_u + α²/2 Σ kᵀQ_uu k).
// Control limits are applied by clamping û in the forward pass (not Tassa's box-QP); with no limit
// active this is plain iLQR.
//
// The cost: J = Σ_{t<T} (δx_tᵀ Q_t δx_t + δu_tᵀ R δu_t) + δx_Tᵀ Q_T δx_T with δx = x − x*, δu = u − u*.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "tasks/helicopter/control.h"
#include "tasks/helicopter/model.h"

namespace apprentice::tasks::helicopter {

using StateMatrix = Eigen::Matrix<double, 6, 6>;
using ControlMatrix = Eigen::Matrix<double, 6, 2>;

/// A discrete-time model x' = f(x, u) with its Jacobians A = ∂f/∂x, B = ∂f/∂u.
class StepModel {
 public:
  virtual ~StepModel() = default;
  virtual State Next(const State& x, const Controls& u) const = 0;
  virtual void Jacobians(const State& x, const Controls& u, StateMatrix* a, ControlMatrix* b) const = 0;
};

/// The learned (or true) dynamics model of model.h, with its analytic Jacobians.
class LearnedStepModel final : public StepModel {
 public:
  explicit LearnedStepModel(const DynamicsModel& model) : model_(model) {}
  State Next(const State& x, const Controls& u) const override { return model_.Next(x, u); }
  void Jacobians(const State& x, const Controls& u, StateMatrix* a, ControlMatrix* b) const override;

 private:
  DynamicsModel model_;
};

/// The tracking cost over T steps: x_ref and q have T + 1 entries, u_ref has T.
struct TrackingCost {
  std::vector<State> x_ref;
  std::vector<Controls> u_ref;
  std::vector<StateWeights> q;
  Controls r = Controls::Ones();
  int Steps() const { return static_cast<int>(u_ref.size()); }
  double Evaluate(const std::vector<State>& x, const std::vector<Controls>& u) const;
};

struct IlqrOptions {
  int max_iterations = 30;
  double tolerance = 1e-6;  ///< stop when the relative cost reduction is below this
  const Vehicle* limits = nullptr;  ///< clamp the controls to these limits, when given
};

struct IlqrSolution {
  std::vector<State> states;      ///< T + 1
  std::vector<Controls> controls;  ///< T
  std::vector<Eigen::Matrix<double, 2, 6>> gains;  ///< K_t of the last backward pass
  double cost = 0.0;
  int iterations = 0;  ///< accepted iterations
  bool converged = false;
  /// The feedback law about the solution: u_t + K_t (x − x_t), clamped when limits are given.
  Controls Act(int t, const State& x, const Vehicle* limits) const;
};

/// iLQR from x0, starting from the controls `u_init` (T of them; cost.Steps() must equal T).
IlqrSolution SolveIlqr(const StepModel& model, const TrackingCost& cost, const State& x0, std::vector<Controls> u_init,
                       const IlqrOptions& options = {});

/// The receding-horizon controller: every `replan_every` steps, iLQR over the next
/// `horizon_steps` of the target from the vehicle's state, warm-started from the last plan shifted;
/// in between, the last plan's feedback law.
struct RecedingOptions {
  int horizon_steps = 100;
  int replan_every = 5;
  int iterations_per_plan = 10;
};

/// The receding-horizon iLQR as a stateful policy, for a loop that steps the true simulator one
/// step at a time (the workbench at 100 Hz, the imitation expert, FlyReceding). Act(t, x) re-plans
/// from x when no plan was made yet, when `replan_every` steps have passed since the last one, or
/// when t is before the last plan's start (a new flight: it starts over, with no warm start).
/// Not thread safe (it keeps its plan); copies are independent.
class RecedingController {
 public:
  RecedingController(std::shared_ptr<const StepModel> model, std::shared_ptr<const IntendedTrajectory> target, Reward reward,
                     const RecedingOptions& options = {}, const Vehicle& vehicle = {});
  /// The controls at step t of the target's clock from the measured state x, clamped to the limits.
  Controls Act(int t, const State& x);
  void Reset();
  int Plans() const { return plans_; }
  int Iterations() const { return iterations_; }  ///< accepted iLQR iterations, all plans together
  const IntendedTrajectory& target() const { return *target_; }
  const RecedingOptions& options() const { return options_; }

 private:
  std::shared_ptr<const StepModel> model_;
  std::shared_ptr<const IntendedTrajectory> target_;
  Reward reward_;
  RecedingOptions options_;
  Vehicle vehicle_;
  IlqrSolution plan_;
  int plan_start_ = 0, plans_ = 0, iterations_ = 0;
};

struct RecedingFlight {
  Flight flight;
  int plans = 0;
  double mean_iterations = 0.0;
};
/// A flight of the RecedingController in the true simulator from the target's first state with
/// the gusts of `seed`, over the target's length (or to a crash).
RecedingFlight FlyReceding(const StepModel& model, const IntendedTrajectory& target, const Reward& reward, double gust,
                           uint64_t seed, const RecedingOptions& options = {}, const Vehicle& vehicle = {});

/// The cost of tracking `target` from step `begin` over `steps` steps with `reward`.
TrackingCost WindowCost(const IntendedTrajectory& target, const Reward& reward, int begin, int steps);

}  // namespace apprentice::tasks::helicopter
