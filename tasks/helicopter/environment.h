#pragma once
// The helicopter's imitation capabilities (engine/imitation/environment.h):
//   * HelicopterEnvironment: the true simulator (sim.h) flying the learned target's clock; two
//     continuous actions (collective N, cyclic N·m) in the vehicle's limits (clamped); observation:
//     the deviation from the target x − x*_t (6), the phase t/N and the target's controls u*_t;
//     Reset(seed) starts at x*_0 with the gusts of `seed`; an episode is the target's length; a
//     crash ends it (`collision`); success: completed (control.h, TrackingError::completed).
//   * HelicopterExpert: the receding-horizon iLQR of the learned model and reward (ilqr.h), the
//     controller the workbench flies: it re-plans from the state it is asked about every 5 steps
//     of the environment's clock (and afresh when the clock goes back, a new episode).
//   * HelicopterHumanControl: the keyboard mapping of docs/helicopter.md ("Flying"):
//     ↑/W collective +40 N over hover, ↓/S −40 N, ←/A cyclic +6 N·m (pitch up, counter-clockwise),
//     →/D −6 N·m; Shift doubles both; no key: hover collective, no cyclic.
// Thread contract: the interfaces' (one thread each; Clone for more).

#include <memory>

#include "engine/imitation/environment.h"
#include "tasks/helicopter/control.h"
#include "tasks/helicopter/ilqr.h"

namespace apprentice::tasks::helicopter {

class HelicopterEnvironment final : public imitation::Environment {
 public:
  HelicopterEnvironment(std::shared_ptr<const IntendedTrajectory> target, double gust, const Vehicle& vehicle = {});
  const imitation::ActionSpace& Actions() const override { return space_; }
  const std::vector<std::string>& ObservationNames() const override;
  void Reset(uint64_t seed) override;
  Eigen::VectorXd Observe() const override;
  imitation::StepOutcome Step(const imitation::Action& action) override;
  std::unique_ptr<imitation::Environment> Clone() const override { return std::make_unique<HelicopterEnvironment>(*this); }
  int MaxSteps() const override { return target_->Size(); }
  uint64_t StateDigest() const override;
  void Draw(engine::DrawList* out) const override;
  const Simulator& sim() const { return sim_; }
  int t() const { return t_; }

 private:
  std::shared_ptr<const IntendedTrajectory> target_;
  double gust_;
  Vehicle vehicle_;
  imitation::ActionSpace space_;
  Simulator sim_;
  int t_ = 0;
  bool done_ = false;
};

class HelicopterExpert final : public imitation::Expert {
 public:
  explicit HelicopterExpert(RecedingController c) : controller_(std::move(c)) {}
  /// Fails unless `env` is a HelicopterEnvironment.
  Result<imitation::Action> Act(const imitation::Environment& env) override;

 private:
  RecedingController controller_;
};

/// The controls the keys ask for (see the file comment).
Controls ControlsFromKeys(const engine::KeyInput& keys, const Vehicle& vehicle = {});

class HelicopterHumanControl final : public imitation::HumanControl {
 public:
  std::optional<imitation::Action> FromKeys(const engine::KeyInput& keys, const imitation::Environment& env) const override;
  std::vector<std::pair<std::string, std::string>> KeyHelp() const override;
};

/// Draws a helicopter at `s` (body, rotor, skids) in `color` (0xAABBGGRR).
void DrawHelicopter(const State& s, uint32_t color, engine::DrawList* out, const Vehicle& vehicle = {});

}  // namespace apprentice::tasks::helicopter
