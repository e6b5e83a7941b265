// The highway task's drives (session.h): a keyboard demonstration recorded at 10 Hz through the
// same input path a person uses (Keys → SteerKeys), replaying a demonstration, the learned driver
// taking the wheel, the script commands, and the imitation capabilities.

#include <algorithm>
#include <cmath>

#include "tasks/highway/drivers.h"
#include "tasks/highway/environment.h"
#include "tasks/highway/mdp.h"
#include "tasks/highway/session.h"

namespace apprentice::tasks::highway {

namespace k = engine::keys;

void HighwayTask::StartSim(const TrafficSettings& traffic, uint64_t seed, Mode mode) {
  sim_.emplace(traffic, seed);
  mode_ = mode;
  trail_.clear();
  drive_mu_ = Eigen::VectorXd::Zero(kNumFeatures);
  discount_ = 1.0;
  accumulator_ = 0.0;
  steer_target_ = sim_->target();
}

void HighwayTask::Stop() {
  if (mode_ == Mode::kDriving) recording_ = {};
  mode_ = Mode::kIdle;
}

Status HighwayTask::BeginDrive() {
  if (mode_ == Mode::kDriving) return Error{"already driving: Enter keeps the drive, Escape discards it"};
  StartSim(doc_.road.traffic, doc_.road.training_seed, Mode::kDriving);
  recording_ = Demonstration{};
  recording_.driver = "keyboard";
  recording_.seed = doc_.road.training_seed;
  recording_.traffic = doc_.road.traffic;
  drive_steps_ = doc_.road.demo_steps;
  Say("driving: \u2190 \u2192 change lanes; " + std::to_string(drive_steps_) + " steps (" +
      std::to_string(drive_steps_ / 10) + " s); Backspace rewinds 3 s, Enter keeps it, Escape discards it");
  return Status::Ok();
}

Status HighwayTask::EndDrive(bool keep) {
  if (mode_ != Mode::kDriving) return Error{"no drive to end"};
  Demonstration demo = std::move(recording_);
  recording_ = {};
  mode_ = Mode::kIdle;
  if (!keep) {
    Say("drive discarded");
    return Status::Ok();
  }
  if (demo.actions.empty()) return Error{"the drive has no steps yet: nothing kept"};
  Doc before = doc_;
  const size_t samples = demo.actions.size();
  doc_.demos.push_back(std::move(demo));
  Commit(std::move(before), "keep a keyboard demonstration (" + std::to_string(samples) + " samples)", false, true);
  return Status::Ok();
}

Status HighwayTask::RewindDrive(int steps) {
  if (mode_ != Mode::kDriving) return Error{"not driving: nothing to rewind"};
  if (recording_.actions.empty()) return Error{"nothing driven yet to rewind"};
  std::vector<int> kept = std::move(recording_.actions);
  kept.resize(kept.size() > static_cast<size_t>(steps) ? kept.size() - static_cast<size_t>(steps) : 0);
  // the traffic is the seed's: the kept actions on a fresh simulator give back the same road
  StartSim(recording_.traffic, recording_.seed, Mode::kDriving);
  recording_.actions.clear();
  for (const int a : kept) {
    steer_target_ = a;
    StepSim();
  }
  if (!kept.empty()) steer_target_ = kept.back();
  Say("rewound to " + std::to_string(kept.size()) + " steps (" + std::to_string(kept.size() / 10) + "." +
      std::to_string(kept.size() % 10) + " s)");
  return Status::Ok();
}

void HighwayTask::SteerKeys(int delta) { steer_target_ = std::clamp(steer_target_ + delta, 0, kNumLanes - 1); }

Status HighwayTask::Replay(int i) {
  if (mode_ == Mode::kDriving) return Error{"finish the drive first (Enter keeps it, Escape discards it)"};
  if (i < 0 || i >= static_cast<int>(doc_.demos.size()))
    return Error{"no demonstration " + std::to_string(i + 1) + " to replay (" + std::to_string(doc_.demos.size()) + ")"};
  const Demonstration& d = doc_.demos[static_cast<size_t>(i)];
  StartSim(d.traffic, d.seed, Mode::kReplay);
  replay_index_ = i;
  drive_steps_ = static_cast<int>(d.actions.size());
  Say("replaying demonstration " + std::to_string(i + 1) + " (" + d.driver + ")");
  return Status::Ok();
}

Status HighwayTask::DriveLearned(bool unseen) {
  if (mode_ == Mode::kDriving) return Error{"finish the drive first (Enter keeps it, Escape discards it)"};
  if (!learned_policy_) return Error{"nothing learned yet: run a learner (Learn tab) first"};
  const bool have_demo = !doc_.demos.empty();
  const TrafficSettings& traffic = unseen || !have_demo ? doc_.road.traffic : doc_.demos.front().traffic;
  const uint64_t seed = unseen || !have_demo ? doc_.road.test_seed : doc_.demos.front().seed;
  StartSim(traffic, seed, Mode::kLearned);
  learned_unseen_ = unseen;
  drive_steps_ = have_demo ? static_cast<int>(doc_.demos.front().actions.size()) : doc_.road.demo_steps;
  Say("the learned driver (" + learned_label_ + ") takes the wheel in " + (unseen ? "unseen traffic" : "the demonstration's traffic"));
  return Status::Ok();
}

int HighwayTask::NextAction() {
  switch (mode_) {
    case Mode::kDriving: return steer_target_;
    case Mode::kReplay: return doc_.demos[static_cast<size_t>(replay_index_)].actions[static_cast<size_t>(sim_->steps())];
    case Mode::kLearned: {
      const int s = StateIndex(sim_->Discretise());
      return learned_policy_->IsDeterministic() ? learned_policy_->Action(s) : learned_policy_->MostLikely(s);
    }
    case Mode::kIdle: break;
  }
  return sim_->target();
}

void HighwayTask::StepSim() {
  if (!sim_ || mode_ == Mode::kIdle) return;
  if (mode_ == Mode::kReplay && (replay_index_ >= static_cast<int>(doc_.demos.size()))) return Stop();
  if (sim_->steps() >= drive_steps_) {
    if (mode_ == Mode::kDriving) (void)EndDrive(true);
    else mode_ = Mode::kIdle;
    return;
  }
  const auto [lane, distance] = ActiveFeatures(sim_->Discretise());
  drive_mu_[lane] += (1.0 - kGamma) * discount_;
  if (distance >= 0) drive_mu_[distance] += (1.0 - kGamma) * discount_;
  discount_ *= kGamma;
  const int a = NextAction();
  if (mode_ == Mode::kDriving) recording_.actions.push_back(a);
  sim_->Step(a);
  trail_.push_back({static_cast<float>(sim_->ego_y()), static_cast<float>(sim_->ego_x())});
  while (trail_.size() > 30) trail_.pop_front();  // the last 3 s
}

void HighwayTask::Advance(int steps) {
  for (int i = 0; i < steps && mode_ != Mode::kIdle; ++i) StepSim();
}

void HighwayTask::Keys(const KeyInput& keys, double dt) {
  (void)dt;
  if (mode_ == Mode::kDriving) {
    if (const std::optional<int> t = TargetFromKeys(keys, steer_target_)) SteerKeys(*t - steer_target_);
    if (keys.Pressed(k::kBackspace)) {
      if (Status s = RewindDrive(); !s) Say(s.error().message, true);
    }
    if (keys.Pressed(k::kEnter)) (void)EndDrive(true);
    else if (keys.Pressed(k::kEscape)) (void)EndDrive(false);
    return;
  }
  // ← or → starts a drive at once and steers it (issue 20: the arrow keys start a drive)
  if (TargetFromKeys(keys, 2)) {
    if (Status s = BeginDrive(); !s) return Say(s.error().message, true);
    if (const std::optional<int> t = TargetFromKeys(keys, steer_target_)) SteerKeys(*t - steer_target_);
    return;
  }
  if (keys.Pressed(k::kEnter)) (void)BeginDrive();
  else if (keys.Pressed('P') && !doc_.demos.empty()) (void)Replay(static_cast<int>(doc_.demos.size()) - 1);
  else if (keys.Pressed('T')) { if (Status s = DriveLearned(false); !s) Say(s.error().message, true); }
  else if (keys.Pressed('U')) { if (Status s = DriveLearned(true); !s) Say(s.error().message, true); }
  else if (keys.Pressed(k::kEscape)) Stop();
}

void HighwayTask::Tick(double dt) {
  if (mode_ == Mode::kIdle || !sim_) return;
  accumulator_ += std::clamp(dt, 0.0, 0.25) * rate_;
  while (accumulator_ >= 1.0 && mode_ != Mode::kIdle) {
    accumulator_ -= 1.0;
    StepSim();
  }
}

std::vector<std::pair<std::string, std::string>> HighwayTask::KeyHelp() const {
  return {{"Enter", "start a keyboard demonstration / keep it"},
          {"\u2190 \u2192", "target lane left / right (off-road included); starts a drive"},
          {"Backspace", "rewind the drive 3 s"},
          {"Esc", "discard the drive / stop"},
          {"P", "replay the last demonstration"},
          {"T / U", "the learned driver in the same / unseen traffic"}};
}

std::unique_ptr<imitation::Environment> HighwayTask::MakeEnvironment() const {
  if (!doc_.road.Validate()) return nullptr;
  return std::make_unique<HighwayEnvironment>(doc_.road.traffic, doc_.road.demo_steps);
}

std::unique_ptr<imitation::Expert> HighwayTask::MakeExpert() const {
  std::string style = "nice";
  if (!doc_.demos.empty() && IsStyle(doc_.demos.front().driver)) style = doc_.demos.front().driver;
  std::shared_ptr<const engine::TabularMdp> mdp = Mdp();
  if (!mdp) return nullptr;
  Result<std::unique_ptr<HighwayExpert>> expert = HighwayExpert::Make(*mdp, StyleWeights(style));
  if (!expert) return nullptr;
  return std::move(*expert);
}

const imitation::HumanControl* HighwayTask::Human() const {
  static const HighwayHumanControl kHuman;
  return &kHuman;
}

std::optional<Status> HighwayTask::Command(const std::vector<std::string>& words, const CommandPaths& paths) {
  (void)paths;
  if (words.empty()) return std::nullopt;
  const std::string& c = words[0];
  auto arg = [&](size_t i) { return i < words.size() ? words[i] : std::string(); };
  auto number = [&](size_t i, int lo, int hi) -> Result<int> {
    char* end = nullptr;
    const std::string s = arg(i);
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || v < lo || v > hi)
      return Error{c + ": expected a whole number " + std::to_string(lo) + " … " + std::to_string(hi) + ", got \"" + s + "\""};
    return static_cast<int>(v);
  };
  if (c == "highway-style") return AddStyleDemonstration(arg(1));
  if (c == "highway-drive") {
    if (arg(1) == "start") return BeginDrive();
    if (arg(1) == "keep") return EndDrive(true);
    if (arg(1) == "discard") return EndDrive(false);
    if (arg(1) == "rewind") return RewindDrive();
    return Status{Error{"highway-drive start|keep|discard|rewind"}};
  }
  if (c == "highway-steer") {
    KeyInput keys;
    if (arg(1) == "left") keys.pressed.push_back(k::kLeft);
    else if (arg(1) == "right") keys.pressed.push_back(k::kRight);
    else return Status{Error{"highway-steer left|right"}};
    Keys(keys, 0.0);  // through the same path as a person's key
    return Status::Ok();
  }
  if (c == "highway-replay") {
    Result<int> n = number(1, 1, 100000);
    if (!n) return Status{n.error()};
    return Replay(*n - 1);
  }
  if (c == "highway-learned") {
    if (arg(1) != "same" && arg(1) != "unseen") return Status{Error{"highway-learned same|unseen"}};
    return DriveLearned(arg(1) == "unseen");
  }
  if (c == "highway-advance") {
    Result<int> n = number(1, 0, 100000);
    if (!n) return Status{n.error()};
    Advance(*n);
    return Status::Ok();
  }
  if (c == "highway-stop") {
    Stop();
    return Status::Ok();
  }
  return std::nullopt;
}

}  // namespace apprentice::tasks::highway
