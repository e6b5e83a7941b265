// The scripted person (scripted_person.h).

#include "engine/imitation/scripted_person.h"

namespace apprentice::imitation {

void ScriptedPerson::NewEpisode(const Environment&) {
  step_ = 0, holding_ = 0, deviations_ = 0, in_control_ = false;
  expected_.reset();
}

bool ScriptedPerson::WantsControl(const Environment& env) {
  bool wants = holding_ > 0;
  for (const auto& [first, last] : script_.windows) wants = wants || (step_ >= first && step_ < last);
  // what the expert would do here, for the risk rule after the step
  expected_.reset();
  if (!wants && script_.deviation >= 0) {
    Result<Action> a = expert_->Act(env);
    if (a) expected_ = *a;
  }
  if (wants && !in_control_) ++takeovers_;
  in_control_ = wants;
  return wants;
}

std::optional<Action> ScriptedPerson::Act(const Environment& env) {
  Result<Action> a = expert_->Act(env);
  if (!a) return std::nullopt;
  return *a;
}

void ScriptedPerson::HelpRequested(bool asking, Reason) {
  if (asking) ++requests_;
}

void ScriptedPerson::Saw(const Environment& env, const Action& applied, Actor actor) {
  ++step_;
  if (actor == Actor::kPerson) {
    if (holding_ > 0) --holding_;
    return;
  }
  if (actor != Actor::kRobot || !expected_ || script_.deviation < 0) return;
  const bool deviates = ActionDistanceSquared(applied, *expected_, env.Actions()) > script_.deviation;
  deviations_ = deviates ? deviations_ + 1 : 0;
  if (deviations_ >= script_.patience) holding_ = script_.hold, deviations_ = 0;
}

}  // namespace apprentice::imitation
