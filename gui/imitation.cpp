#include "gui/imitation.h"

#include "engine/palette.h"

#include <utility>

#include "engine/draw_list.h"
#include "tasks/imitation_run.h"
#include "tasks/task.h"

namespace apprentice::gui {

namespace im = imitation;

// ---- KeyboardPerson ----

void KeyboardPerson::Feed(const engine::KeyInput& keys) {
  std::lock_guard lock(mutex_);
  held_ = keys;
  held_.pressed.clear();
  for (int k : keys.pressed) {
    if (k == kTakeoverKey)
      wants_control_ = !wants_control_;
    else
      pressed_.push_back(k);
  }
  if (pressed_.size() > 64) pressed_.erase(pressed_.begin(), pressed_.end() - 64);  // nobody reads: keep it bounded
}

void KeyboardPerson::SetControl(bool on) {
  std::lock_guard lock(mutex_);
  wants_control_ = on;
}

bool KeyboardPerson::InControl() const {
  std::lock_guard lock(mutex_);
  return wants_control_;
}

bool KeyboardPerson::AskedForHelp(im::Reason* reason) const {
  std::lock_guard lock(mutex_);
  if (reason) *reason = reason_;
  return asking_;
}

void KeyboardPerson::Clear() {
  std::lock_guard lock(mutex_);
  held_ = {};
  pressed_.clear();
  wants_control_ = asking_ = false;
  reason_ = im::Reason::kNone;
}

bool KeyboardPerson::WantsControl(const im::Environment& env) {
  (void)env;
  std::lock_guard lock(mutex_);
  return wants_control_;
}

std::optional<im::Action> KeyboardPerson::Act(const im::Environment& env) {
  engine::KeyInput keys;
  {
    std::lock_guard lock(mutex_);
    keys = held_;
    keys.pressed = std::exchange(pressed_, {});
  }
  const im::HumanControl* human = human_.load();
  if (!human) return std::nullopt;
  return human->FromKeys(keys, env);  // the task's mapping, outside the lock
}

void KeyboardPerson::HelpRequested(bool asking, im::Reason reason) {
  std::lock_guard lock(mutex_);
  asking_ = asking;
  reason_ = asking ? reason : im::Reason::kNone;
}

// ---- the backend ----

ImitationBackend DefaultImitationBackend() {
  ImitationBackend b;
  b.catalog = [](const tasks::Task& task) {
    std::vector<learners::LearnerInfo> out;
    if (!task.MakeEnvironment()) return out;  // the task offers no environment (now)
    learners::Capabilities caps;
    caps.has_environment = true;
    for (const learners::LearnerInfo& info : learners::DefaultRegistry().All())
      if (info.requirements.environment && caps.Meets(info.requirements)) out.push_back(info);
    return out;
  };
  b.build = [](tasks::Task& task, const learners::LearnerInfo& info, const learners::ParamValues& params,
               const ImitationHost& host) -> Result<learners::BuiltRun> {
    // the task-agnostic imitation run (tasks/imitation_run.h) with the workbench's person and rate
    tasks::ImitationRunOptions options;
    options.person = host.person;
    options.steps_per_second = host.steps_per_second;
    return tasks::BuildImitationRun(task, info, params, task.DocumentVersion(), std::move(options));
  };
  return b;
}

std::shared_ptr<const im::LiveFrame> LiveOf(const learners::LearnerRun* run) {
  if (!run || !run->imitation) return nullptr;
  return run->imitation->Live();
}

// ---- words and colours ----

const char* ActorLabel(im::Actor actor) {
  switch (actor) {
    case im::Actor::kRobot: return "robot";
    case im::Actor::kExpert: return "expert";
    case im::Actor::kPerson: return "person";
  }
  return "robot";
}

std::string HelpReasonLabel(im::Reason reason) {
  switch (reason) {
    case im::Reason::kNovel: return "novel state";
    case im::Reason::kRisky: return "risky state";
    case im::Reason::kUnsafe: return "unsafe state";
    case im::Reason::kDiscrepancy: return "discrepancy";
    case im::Reason::kPersonTookOver: return "the person took over";
    case im::Reason::kMixture: return "DAgger's mixture";
    case im::Reason::kDemonstration: return "demonstration";
    case im::Reason::kNone: return "help";
  }
  return "help";
}

std::string HelpReasonExplanation(im::Reason reason) {
  switch (reason) {
    case im::Reason::kNovel: return "the ensemble disagrees here";
    case im::Reason::kRisky: return "the goal looks unlikely from here";
    case im::Reason::kUnsafe: return "the safety classifier predicts a large error";
    case im::Reason::kDiscrepancy: return "its action is far from the expert's";
    default: return "";
  }
}

uint32_t ActorColor(im::Actor actor) {
  switch (actor) {
    case im::Actor::kRobot: return engine::palette::kRobot;            // the learned policy: the learner's blue
    case im::Actor::kExpert: return engine::palette::kDemonstration;   // the expert demonstrates: amber
    case im::Actor::kPerson: return engine::palette::kPerson;
  }
  return engine::palette::kRobot;
}

uint32_t HelpColor() { return engine::palette::kDanger; }  // red: only requests and thresholds

bool FlashOn(const im::LiveFrame& frame) { return (frame.step / 8) % 2 == 0; }

}  // namespace apprentice::gui
