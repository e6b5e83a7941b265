#include "tasks/helicopter/environment.h"

#include <cmath>

#include "engine/hash.h"

namespace apprentice::tasks::helicopter {

HelicopterEnvironment::HelicopterEnvironment(std::shared_ptr<const IntendedTrajectory> target, double gust, const Vehicle& vehicle)
    : target_(std::move(target)), gust_(gust), vehicle_(vehicle), sim_(vehicle, target_->states.front(), Gusts{gust, 1.0}, 0) {
  space_.names = {"collective", "cyclic"};
  space_.low = Eigen::Vector2d(vehicle.collective_lo, -vehicle.cyclic_max);
  space_.high = Eigen::Vector2d(vehicle.collective_hi, vehicle.cyclic_max);
}

const std::vector<std::string>& HelicopterEnvironment::ObservationNames() const {
  static const std::vector<std::string> k = {"Δx", "Δz", "Δθ", "Δvx", "Δvz", "Δω", "phase", "u₁*", "u₂*"};
  return k;
}

void HelicopterEnvironment::Reset(uint64_t seed) {
  sim_ = Simulator(vehicle_, target_->states.front(), Gusts{gust_, 1.0}, seed);
  t_ = 0, done_ = false;
}

Eigen::VectorXd HelicopterEnvironment::Observe() const {
  const size_t i = static_cast<size_t>(std::min(t_, target_->Size() - 1));
  Eigen::VectorXd o(9);
  o.head<6>() = sim_.state() - target_->states[i];
  o[6] = static_cast<double>(t_) / target_->Size();
  o.tail<2>() = target_->controls[i];
  return o;
}

imitation::StepOutcome HelicopterEnvironment::Step(const imitation::Action& action) {
  imitation::StepOutcome out;
  if (done_) return {true, false, false};
  const Controls u = action.value.size() == 2 ? Controls(action.value) : vehicle_.Clamp(Controls(vehicle_.Hover(), 0.0));
  sim_.Step(u);
  ++t_;
  out.collision = sim_.crashed();
  if (sim_.crashed() || t_ >= target_->Size()) {
    done_ = out.done = true;
    const State d = sim_.state() - target_->states.back();
    out.success = !sim_.crashed() && d.head<2>().norm() < 1.5 && std::abs(d[2]) < 0.5;
  }
  return out;
}

uint64_t HelicopterEnvironment::StateDigest() const {
  engine::Fnv1a h;
  h.AddWord(sim_.Digest());
  h.AddWord(static_cast<uint64_t>(t_));
  h.AddWord(done_ ? 1 : 0);
  return h.Value();
}

void HelicopterEnvironment::Draw(engine::DrawList* out) const { DrawHelicopter(sim_.state(), 0xff2060d0, out, vehicle_); }

Result<imitation::Action> HelicopterExpert::Act(const imitation::Environment& env) {
  const auto* h = dynamic_cast<const HelicopterEnvironment*>(&env);
  if (!h) return Error{"the helicopter's expert flies only the helicopter's environment"};
  imitation::Action a;
  a.value = controller_.Act(h->t(), h->sim().state());
  return a;
}

Controls ControlsFromKeys(const engine::KeyInput& keys, const Vehicle& vehicle) {
  const double scale = keys.shift ? 2.0 : 1.0;
  Controls u(vehicle.Hover(), 0.0);
  if (keys.up) u[0] += 40.0 * scale;
  if (keys.down) u[0] -= 40.0 * scale;
  if (keys.left) u[1] += 6.0 * scale;
  if (keys.right) u[1] -= 6.0 * scale;
  return vehicle.Clamp(u);
}

std::optional<imitation::Action> HelicopterHumanControl::FromKeys(const engine::KeyInput& keys, const imitation::Environment&) const {
  imitation::Action a;
  a.value = ControlsFromKeys(keys);
  return a;
}

std::vector<std::pair<std::string, std::string>> HelicopterHumanControl::KeyHelp() const {
  return {{"\u2191 / W, \u2193 / S", "collective: 40 N more / less than hover"},
          {"\u2190 / A, \u2192 / D", "cyclic: pitch up (counter-clockwise) / down, 6 N\u00b7m"},
          {"Shift", "twice as much"}};
}

void DrawHelicopter(const State& s, uint32_t color, engine::DrawList* out, const Vehicle& v) {
  const double c = std::cos(s[2]), sn = std::sin(s[2]);
  auto world = [&](double bx, double bz) {
    return engine::Vec2{static_cast<float>(s[0] + c * bx - sn * bz), static_cast<float>(s[1] + sn * bx + c * bz)};
  };
  const double L = v.length / 2, H = v.height / 2;
  out->polygons.push_back({{world(-L, -H), world(L, -H), world(L, H), world(-L, H)}, color, 0xff000000, 1.5f});
  // the rotor above the body (the thrust's side), a mast, skids below, a nose dot at +x
  out->segments.push_back({world(0, H), world(0, H + 0.25), 0xff000000, 2.0f});
  out->segments.push_back({world(-1.1, H + 0.25), world(1.1, H + 0.25), 0xff303030, 3.0f});
  out->segments.push_back({world(-0.5, -H - 0.18), world(0.5, -H - 0.18), 0xff303030, 2.0f});
  out->discs.push_back({world(L - 0.1, 0), 0.08f, 0xffffffff});
}

}  // namespace apprentice::tasks::helicopter
