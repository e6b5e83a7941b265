// The parking-lot task's keys: driving the Box2D car at its fixed physics step with recording at
// 10 Hz, and the replay of a demonstration (session.h).

#include "tasks/parking_lot/session.h"

#include "tasks/parking_lot/environment.h"
#include "tasks/parking_lot/session_internal.h"

namespace apprentice::tasks::parking {

using namespace detail;

// ---- keys and driving ----

void ParkingTask::Keys(const KeyInput& keys, double dt) {
  (void)dt;  // Tick steps the physics; Keys only takes the keys
  held_ = keys;
  if (driving()) {
    ApplyGearKey(keys, &drive_->controls);  // R
    if (keys.Pressed(engine::keys::kBackspace)) {
      if (Status s = RewindDrive(); !s) Say(s.error().message, true);
      return;
    }
    if (keys.Pressed(engine::keys::kEnter) || keys.Pressed(engine::keys::kKeypadEnter)) {
      if (Status s = EndDrive(); !s) Say(s.error().message, true);
    }
    if (keys.Pressed(engine::keys::kEscape)) {
      CancelDrive();
      Say("drive cancelled");
    }
    return;
  }
  // ↑ or ↓ starts a drive at once (issue 20: nothing happened until "Drive a demonstration"); the
  // held key then drives from the first frame
  if (tool_ != Tool::kIsland && (keys.Pressed(engine::keys::kUp) || keys.Pressed(engine::keys::kDown))) {
    if (Status s = BeginDrive(); !s) Say(s.error().message, true);
    return;
  }
  static const std::pair<int, Tool> kToolKeys[] = {{'V', Tool::kSelect}, {'C', Tool::kCar},   {'I', Tool::kIsland},
                                                   {'N', Tool::kLane},   {'T', Tool::kStart}, {'G', Tool::kGoal}};
  for (const auto& [key, t] : kToolKeys)
    if (keys.Pressed(key)) SetTool(t);
  if (keys.Pressed('Q') || keys.Pressed('E')) {
    if (Status s = RotateSelection(keys.Pressed('Q') ? 15.0 : -15.0); !s) Say(s.error().message, true);
  }
  if (keys.Pressed(engine::keys::kDelete)) {
    if (Status s = DeleteSelection(); !s) Say(s.error().message, true);
  }
  if (tool_ == Tool::kIsland) {
    if (keys.Pressed(engine::keys::kEnter) || keys.Pressed(engine::keys::kKeypadEnter)) {
      if (Status s = CloseIsland(); !s) Say(s.error().message, true);
    }
    if (keys.Pressed(engine::keys::kBackspace) && !island_.empty()) island_.pop_back();
    if (keys.Pressed(engine::keys::kEscape)) island_.clear();
  } else if (keys.Pressed(engine::keys::kEscape)) {
    selection_ = {};
  }
  if (keys.Pressed(engine::keys::kSpace) && selected_demo_ >= 0) SetPlaying(!playing_);
}

Status ParkingTask::BeginDrive() {
  if (driving()) return Error{"already driving: Enter ends the drive, Escape cancels it"};
  if (const Status& v = Validity(); !v) return Error{"fix the lot first: " + v.error().message};
  drive_ = std::make_unique<Drive>();
  drive_->sim = std::make_unique<pk::CarSim>(doc_.lot);
  drive_->demo.style = "driven";
  drive_->demo.rate = kSampleRate;
  playing_ = false;
  SampleDrive(false);
  Say("driving: ↑/W throttle, ↓/S brake, ←/→ or A/D steer, R reverse gear, Backspace rewinds 3 s, Enter ends, Escape cancels");
  return Status::Ok();
}

void ParkingTask::SampleDrive(bool touched) {
  Drive& d = *drive_;
  pk::DemoSample s;
  s.t = d.sim->time();
  s.pose = d.sim->pose();
  s.speed = d.sim->speed();
  s.controls = d.controls;
  s.collision = touched;
  d.demo.samples.push_back(s);
  d.next_sample = static_cast<double>(d.demo.samples.size()) / kSampleRate;
}

void ParkingTask::ToggleReverse() {
  if (!drive_) return;
  drive_->controls.reverse = !drive_->controls.reverse;
}

void ParkingTask::Tick(double dt) {
  PollPlan();
  if (drive_ && !drive_->ended) {
    Drive& d = *drive_;
    // the keys set the controls (environment.h: the same mapping as ParkingHumanControl's)
    ApplyHeldDriveKeys(held_, dt, &d.controls);
    // the clock starts when the car does: standing at the start before the first throttle is no
    // part of the demonstration (its duration, its features)
    const bool standing = d.demo.samples.size() == 1 && d.sim->speed() == 0.0 && d.controls.throttle <= 0.0;
    // the physics runs at its fixed step whatever the frame rate (an accumulator, at most 0.25 s a frame)
    if (!standing) d.accumulator += std::min(dt, 0.25);
    while (d.accumulator >= d.sim->dt() - 1e-9) {  // the tolerance: 60 frames of 1/60 s are 60 steps
      d.sim->Step(d.controls);
      d.step_controls.push_back(d.controls);
      d.accumulator -= d.sim->dt();
      d.touched_since_sample = d.touched_since_sample || d.sim->touching();
      if (d.sim->time() + 1e-9 >= d.next_sample) {
        SampleDrive(d.touched_since_sample);
        d.touched_since_sample = false;
      }
    }
  }
  if (playing_ && !driving()) {
    replay_t_ += dt;
    if (replay_t_ >= ReplayLength()) {
      replay_t_ = ReplayLength();
      playing_ = false;
    }
  }
}

Eigen::VectorXd ParkingTask::DriveFeatures() const {
  if (!drive_) return Eigen::VectorXd::Zero(pk::kNumFeatures);
  return PathFeatures(drive_->demo.ToPath());
}

Status ParkingTask::EndDrive() {
  if (!drive_) return Error{"not driving: press ↑ (or \"Drive a demonstration\") first"};
  if (drive_->demo.samples.size() < 2) return Error{"drive a little first (hold ↑ or W)"};
  if (drive_->demo.Collided() || drive_->sim->ever_collided()) {
    drive_->ended = true;
    Say("the car touched something: Backspace rewinds past the touch, or keep the drive with the collision flagged, or "
        "discard it", true);
    return Status::Ok();
  }
  FinishDrive(true);
  return Status::Ok();
}

Status ParkingTask::KeepDrive() {
  if (!drive_) return Error{"not driving"};
  if (drive_->demo.samples.size() < 2) return Error{"drive a little first (hold ↑ or W)"};
  FinishDrive(true);
  return Status::Ok();
}

Status ParkingTask::RewindDrive(double seconds) {
  if (!drive_) return Error{"not driving: nothing to rewind"};
  Drive& d = *drive_;
  if (d.step_controls.empty()) return Error{"nothing driven yet to rewind"};
  // keep the samples up to `seconds` before now (the first, at the start, always)
  const double keep_until = std::max(0.0, d.sim->time() - seconds);
  size_t kept = 1;
  while (kept < d.demo.samples.size() && d.demo.samples[kept].t <= keep_until + 1e-9) ++kept;
  d.demo.samples.resize(kept);
  // the physics steps up to the last kept sample, replayed on a fresh car
  const auto steps = std::min(d.step_controls.size(), static_cast<size_t>(std::lround(d.demo.samples.back().t / d.sim->dt())));
  d.step_controls.resize(steps);
  d.sim = std::make_unique<pk::CarSim>(doc_.lot);
  for (const pk::CarControls& c : d.step_controls) d.sim->Step(c);
  d.controls = d.demo.samples.back().controls;
  d.controls.throttle = 0.0;  // the car rolls on only when a key says so
  d.accumulator = 0.0;
  d.next_sample = static_cast<double>(kept) / kSampleRate;
  d.touched_since_sample = false;
  d.ended = false;
  Say("rewound to " + Fixed(d.sim->time()) + " s" + (d.sim->ever_collided() ? " (still after a touch)" : ""));
  return Status::Ok();
}

void ParkingTask::DiscardDrive() {
  if (!drive_) return;
  drive_.reset();
  Say("drive discarded");
}

void ParkingTask::CancelDrive() { drive_.reset(); }

void ParkingTask::FinishDrive(bool keep) {
  if (!keep || !drive_) return DiscardDrive();
  pk::Demonstration demo = DriveSoFar();
  const bool flagged = demo.Collided();
  drive_.reset();
  Doc before = doc_;
  doc_.demos.push_back(std::move(demo));
  doc_.demos_label = std::to_string(doc_.demos.size()) + " demonstration(s)";
  Commit(std::move(before), "drive a demonstration", false, true);
  selected_demo_ = static_cast<int>(doc_.demos.size()) - 1;
  replay_t_ = 0.0;
  Say(flagged ? "drive kept with its collision flagged" : "drive kept");
}

pk::Demonstration ParkingTask::DriveSoFar() const {
  if (!drive_ || drive_->demo.samples.empty()) return {};
  pk::Demonstration demo = drive_->demo;
  // the contact fell between samples' flags
  if (drive_->sim->ever_collided() && !demo.Collided()) demo.samples.back().collision = true;
  // its goal: the nearest spot to where the car stopped; reached when parked within 1 m and 20°
  const pk::Pose end = demo.samples.back().pose;
  double best = 1e300;
  for (int g = 0; g < static_cast<int>(doc_.lot.goals.size()); ++g) {
    const double d = (doc_.lot.goals[g].pose.Position() - end.Position()).norm();
    if (d < best) best = d, demo.goal = g;
  }
  if (!doc_.lot.goals.empty()) {
    const double dth = std::abs(pk::WrapAngle(end.theta - doc_.lot.goals[demo.goal].pose.theta));
    demo.reached_goal = best < 1.0 && (dth < 20 * kDeg || std::abs(dth - kPi) < 20 * kDeg);
  }
  return demo;
}

// ---- replay ----

double ParkingTask::ReplayLength() const {
  if (selected_demo_ < 0 || selected_demo_ >= static_cast<int>(doc_.demos.size())) return 0.0;
  const auto& s = doc_.demos[selected_demo_].samples;
  return s.empty() ? 0.0 : s.back().t - s.front().t;
}

void ParkingTask::SetReplayTime(double t) { replay_t_ = std::clamp(t, 0.0, ReplayLength()); }

void ParkingTask::SetPlaying(bool on) {
  if (on && selected_demo_ < 0) on = false;
  if (on && replay_t_ >= ReplayLength()) replay_t_ = 0.0;
  playing_ = on;
}

}  // namespace apprentice::tasks::parking
