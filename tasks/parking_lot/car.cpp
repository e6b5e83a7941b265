#include "tasks/parking_lot/car.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>

#include "engine/hash.h"

namespace apprentice::tasks::parking {
namespace {

using engine::Json;
using engine::JsonCursor;
using engine::JsonFormatError;

double Cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

bool InTriangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  return Cross(b - a, p - a) >= 0 && Cross(c - b, p - b) >= 0 && Cross(a - c, p - c) >= 0;
}

}  // namespace

std::vector<std::array<Vec2, 3>> Triangulate(const std::vector<Vec2>& polygon) {
  std::vector<Vec2> v = polygon;
  if (SignedArea2(v) < 0) std::reverse(v.begin(), v.end());
  std::vector<std::array<Vec2, 3>> out;
  while (v.size() > 3) {
    bool clipped = false;
    const size_t n = v.size();
    for (size_t i = 0; i < n && !clipped; ++i) {
      const Vec2 &a = v[(i + n - 1) % n], &b = v[i], &c = v[(i + 1) % n];
      if (Cross(b - a, c - b) <= 0) continue;  // reflex (or flat) vertex
      bool empty = true;
      for (size_t k = 0; k < n && empty; ++k) {
        if (k == i || k == (i + n - 1) % n || k == (i + 1) % n) continue;
        if (InTriangle(v[k], a, b, c)) empty = false;
      }
      if (!empty) continue;
      out.push_back({a, b, c});
      v.erase(v.begin() + static_cast<long>(i));
      clipped = true;
    }
    if (!clipped) break;  // only for polygons that are not simple
  }
  if (v.size() == 3) out.push_back({v[0], v[1], v[2]});
  return out;
}

// ---- the simulation ----

CarSim::CarSim(const Lot& lot, CarDynamics dynamics, double dt)
    : lot_(lot), dyn_(dynamics), dt_(dt), world_(std::make_unique<b2World>(b2Vec2(0.0f, 0.0f))) {
  b2BodyDef ground_def;
  b2Body* ground = world_->CreateBody(&ground_def);
  std::vector<b2Vec2> loop;
  for (const Vec2& p : lot_.boundary) loop.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  // Box2D 2.4 chains collide on their right side only: wind the loop clockwise so that side faces in
  if (SignedArea2(lot_.boundary) > 0) std::reverse(loop.begin(), loop.end());
  b2ChainShape chain;
  chain.CreateLoop(loop.data(), static_cast<int32>(loop.size()));
  ground->CreateFixture(&chain, 0.0f);
  for (const Obstacle& o : lot_.obstacles) {
    if (o.shape == Obstacle::Shape::kBox) {
      b2PolygonShape box;
      box.SetAsBox(static_cast<float>(0.5 * o.box.length), static_cast<float>(0.5 * o.box.width),
                   b2Vec2(static_cast<float>(o.box.center.x()), static_cast<float>(o.box.center.y())),
                   static_cast<float>(o.box.heading));
      ground->CreateFixture(&box, 0.0f);
      continue;
    }
    for (const auto& tri : Triangulate(o.polygon)) {
      if (std::abs(Cross(tri[1] - tri[0], tri[2] - tri[0])) < 1e-4) continue;  // too thin for Box2D
      b2Vec2 pts[3];
      for (int k = 0; k < 3; ++k) pts[k].Set(static_cast<float>(tri[k].x()), static_cast<float>(tri[k].y()));
      b2PolygonShape shape;
      shape.Set(pts, 3);
      ground->CreateFixture(&shape, 0.0f);
    }
  }
  b2BodyDef car_def;
  car_def.type = b2_dynamicBody;
  car_def.position.Set(static_cast<float>(lot_.start.x), static_cast<float>(lot_.start.y));
  car_def.angle = static_cast<float>(lot_.start.theta);
  car_ = world_->CreateBody(&car_def);
  b2PolygonShape body;
  body.SetAsBox(static_cast<float>(0.5 * lot_.car.length), static_cast<float>(0.5 * lot_.car.width));
  car_->CreateFixture(&body, static_cast<float>(dyn_.mass / (lot_.car.length * lot_.car.width)));
}

CarSim::~CarSim() = default;

Pose CarSim::pose() const {
  const b2Vec2 p = car_->GetPosition();
  return {p.x, p.y, WrapAngle(car_->GetAngle())};
}

double CarSim::speed() const {
  const b2Vec2 f = car_->GetWorldVector(b2Vec2(1.0f, 0.0f));
  return b2Dot(f, car_->GetLinearVelocity());
}

Vec2 CarSim::velocity() const {
  const b2Vec2 v = car_->GetLinearVelocity();
  return {v.x, v.y};
}

double CarSim::angular_velocity() const { return car_->GetAngularVelocity(); }

void CarSim::Step(const CarControls& in) {
  const double throttle = std::clamp(in.throttle, 0.0, 1.0);
  const double brake = std::clamp(in.brake, 0.0, 1.0);
  const double steer = std::clamp(in.steer, -1.0, 1.0);
  const float m = car_->GetMass();
  const b2Vec2 f = car_->GetWorldVector(b2Vec2(1.0f, 0.0f));
  const b2Vec2 left = car_->GetWorldVector(b2Vec2(0.0f, 1.0f));
  const b2Vec2 v = car_->GetLinearVelocity();

  // kill the lateral velocity (the tyres' grip), capped so the car can skid
  b2Vec2 lateral = -m * b2Dot(left, v) * left;
  const float cap = static_cast<float>(dyn_.max_lateral_impulse);
  if (lateral.Length() > cap) lateral *= cap / lateral.Length();
  car_->ApplyLinearImpulseToCenter(lateral, true);

  // brake and rolling drag oppose the motion and never reverse it
  const double s = b2Dot(f, car_->GetLinearVelocity());
  const double resist = (brake * dyn_.brake_force + dyn_.rolling_drag) / dyn_.mass * dt_;
  const double ds = std::min(std::abs(s), resist);
  car_->ApplyLinearImpulseToCenter(static_cast<float>(-(s > 0 ? 1 : -1) * dyn_.mass * ds) * f, true);

  // drive force in the selected gear, up to the gear's speed limit
  double drive = 0.0;
  if (!in.reverse && s < dyn_.max_speed) drive = throttle * dyn_.drive_force;
  if (in.reverse && s > -dyn_.max_reverse_speed) drive = -throttle * dyn_.reverse_force;
  car_->ApplyForceToCenter(static_cast<float>(drive) * f, true);

  // steering: yaw rate = v·steer/ρ (the tightest turn has the lot's minimum radius)
  car_->SetAngularVelocity(static_cast<float>(s * steer / lot_.car.min_turn_radius));

  world_->Step(static_cast<float>(dt_), 8, 3);
  time_ += dt_;
  touching_ = false;
  for (b2ContactEdge* e = car_->GetContactList(); e; e = e->next)
    if (e->contact->IsTouching()) touching_ = true;
  ever_collided_ = ever_collided_ || touching_;
}

// ---- demonstrations ----

bool Demonstration::Collided() const {
  return std::any_of(samples.begin(), samples.end(), [](const DemoSample& s) { return s.collision; });
}

Path Demonstration::ToPath() const {
  Path path;
  if (samples.empty()) return path;
  path.push_back({samples.front().pose, false});
  for (const DemoSample& s : samples) {
    const Pose& last = path.back().pose;
    const Vec2 d(s.pose.x - last.x, s.pose.y - last.y);
    if (d.norm() < 0.05) continue;
    const double mid = last.theta + 0.5 * WrapAngle(s.pose.theta - last.theta);
    const bool reverse = d.x() * std::cos(mid) + d.y() * std::sin(mid) < 0;
    path.push_back({s.pose, reverse});
  }
  return path;
}

std::vector<DriveRun> SplitRuns(const Path& ref) {
  std::vector<DriveRun> runs;
  for (size_t i = 1; i < ref.size(); ++i) {
    if (runs.empty() || runs.back().reverse != ref[i].reverse) {
      DriveRun r;
      r.reverse = ref[i].reverse;
      r.poses.push_back(ref[i - 1].pose);
      r.s.push_back(0.0);
      runs.push_back(r);
    }
    DriveRun& r = runs.back();
    r.s.push_back(r.s.back() + std::hypot(ref[i].pose.x - r.poses.back().x, ref[i].pose.y - r.poses.back().y));
    r.poses.push_back(ref[i].pose);
  }
  return runs;
}


CarControls PursueRun(const DriveRun& r, size_t idx, const Pose& p, double u, double remaining, double rho,
                      const DriverOptions& opt) {
  const Vec2 pos = p.Position();
  const double dir = r.reverse ? -1.0 : 1.0;
  CarControls controls;
  // the look-ahead point; past the run's end, extend along its final heading
  const double lookahead = opt.lookahead + opt.lookahead_per_speed * std::abs(u);
  size_t k = idx;
  while (k + 1 < r.poses.size() && r.s[k] - r.s[idx] < lookahead) ++k;
  Vec2 target = r.poses[k].Position();
  const double short_by = lookahead - (r.s[k] - r.s[idx]);
  if (k + 1 == r.poses.size() && short_by > 0) {
    const double th = r.poses[k].theta;
    target += dir * short_by * Vec2(std::cos(th), std::sin(th));
  }
  const double travel = r.reverse ? p.theta + std::numbers::pi : p.theta;
  const Vec2 d = target - pos;
  const double alpha = WrapAngle(std::atan2(d.y(), d.x()) - travel);
  const double kappa = 2.0 * std::sin(alpha) / std::max(0.5, d.norm());
  controls.reverse = r.reverse;
  controls.steer = std::clamp(dir * kappa * rho, -1.0, 1.0);
  const double cruise = r.reverse ? opt.reverse_speed : opt.cruise_speed;
  // distance still to go, measured along the run's final heading (negative once past the end)
  const Pose& end = r.poses.back();
  const double ahead = dir * ((end.x - p.x) * std::cos(end.theta) + (end.y - p.y) * std::sin(end.theta));
  const double to_go = std::max(std::min(ahead, remaining + 0.5), 0.0);
  const double target_speed = ahead < 0.05 ? 0.0 : std::min(cruise, std::sqrt(2.0 * opt.decel * to_go) + 0.1);
  if (u < -0.05) {
    controls.throttle = 0.0;
    controls.brake = 1.0;
  } else {
    controls.throttle = std::clamp(2.0 * (target_speed - u), 0.0, 1.0);
    controls.brake = std::clamp(2.0 * (u - target_speed), 0.0, 1.0);
  }
  return controls;
}


Demonstration DriveAlong(const Lot& lot, const Path& reference, const std::string& style, int goal,
                         const DriverOptions& opt, double rate) {
  CarSim sim(lot);
  Demonstration demo;
  demo.style = style;
  demo.goal = goal;
  demo.rate = rate;
  const std::vector<DriveRun> runs = SplitRuns(reference);
  const int record_every = std::max(1, static_cast<int>(std::lround(1.0 / (rate * sim.dt()))));
  const double rho = lot.car.min_turn_radius;
  size_t run = 0, idx = 0;
  CarControls controls;
  auto record = [&] {
    demo.samples.push_back({sim.time(), sim.pose(), sim.speed(), controls, sim.touching()});
  };
  record();
  for (long step = 0; !runs.empty() && sim.time() < opt.max_time; ++step) {
    const DriveRun& r = runs[run];
    const Pose p = sim.pose();
    const Vec2 pos = p.Position();
    const double dir = r.reverse ? -1.0 : 1.0;
    // progress: the nearest reference point, searched forward only
    while (idx + 1 < r.poses.size() &&
           (r.poses[idx + 1].Position() - pos).norm() <= (r.poses[idx].Position() - pos).norm())
      ++idx;
    const double remaining = r.s.back() - r.s[idx];
    const double to_end = (r.poses.back().Position() - pos).norm();
    const double u = dir * sim.speed();  // speed in the run's direction
    if ((idx + 1 == r.poses.size() || remaining < opt.goal_tolerance) && to_end < opt.goal_tolerance + 0.2 &&
        std::abs(u) < 0.05) {
      if (run + 1 == runs.size()) {
        demo.reached_goal = true;
        break;
      }
      ++run;
      idx = 0;
      continue;
    }
    controls = PursueRun(r, idx, p, u, remaining, rho, opt);
    sim.Step(controls);
    if ((step + 1) % record_every == 0) record();
  }
  controls = {};
  record();
  return demo;
}

uint64_t HashDemonstration(const Demonstration& demo) {
  engine::Fnv1a hash;
  for (const DemoSample& s : demo.samples) {
    for (double v : {s.t, s.pose.x, s.pose.y, s.pose.theta, s.speed, s.controls.throttle, s.controls.brake,
                     s.controls.steer, s.controls.reverse ? 1.0 : 0.0, s.collision ? 1.0 : 0.0})
      hash.AddDouble(v);
  }
  return hash.Value();
}

// ---- files ----

Json DemonstrationsToJson(const std::string& lot_name, const std::vector<Demonstration>& demos) {
  Json list = Json::array();
  for (const Demonstration& d : demos) {
    Json samples = Json::array();
    for (const DemoSample& s : d.samples)
      samples.push_back(Json::array({s.t, s.pose.x, s.pose.y, s.pose.theta, s.speed, s.controls.throttle,
                                     s.controls.brake, s.controls.steer, s.controls.reverse ? -1 : 1,
                                     s.collision ? 1 : 0}));
    list.push_back(Json{{"style", d.style},
                        {"goal", d.goal},
                        {"rate", d.rate},
                        {"reached_goal", d.reached_goal},
                        {"columns", "t x y heading speed throttle brake steer gear collision"},
                        {"samples", samples}});
  }
  return Json{{"format", kDemoFormat}, {"version", kDemoVersion}, {"task", "parking_lot"},
              {"lot", lot_name},       {"demonstrations", list}};
}

Status SaveDemonstrations(const std::string& path, const std::string& lot_name,
                          const std::vector<Demonstration>& demos) {
  return engine::SaveJson(path, DemonstrationsToJson(lot_name, demos));
}

Result<std::vector<Demonstration>> LoadDemonstrations(const std::string& path, const Lot& lot) {
  std::vector<Demonstration> demos;
  Status st = engine::LoadJsonDocument(path, [&](const JsonCursor& root) {
    engine::CheckHeader(root, kDemoFormat, kDemoVersion);
    if (root["task"].String() != "parking_lot") root["task"].Fail("a parking-lot file (task \"parking_lot\")");
    const JsonCursor list = root["demonstrations"];
    if (list.ArraySizeAtMost(kMaxDemonstrations, "demonstrations") == 0) list.Fail("at least one demonstration");
    for (size_t i = 0; i < list.ArraySize(); ++i) {
      const JsonCursor d = list.At(i);
      Demonstration demo;
      demo.style = d["style"].String();
      demo.goal = static_cast<int>(d["goal"].Int(0, static_cast<int64_t>(lot.goals.size()) - 1));
      demo.rate = d["rate"].Number(0.1, 1000.0);
      demo.reached_goal = d["reached_goal"].Bool();
      const JsonCursor samples = d["samples"];
      if (samples.ArraySizeAtMost(kMaxDemoSamples, "samples") < 2) samples.Fail("at least two samples");
      for (size_t j = 0; j < samples.ArraySize(); ++j) {
        const JsonCursor row = samples.At(j);
        if (!row.raw().is_array() || row.raw().size() != 10)
          row.Fail("a sample [t, x, y, heading, speed, throttle, brake, steer, gear, collision]");
        DemoSample s;
        s.t = row.At(0).Number();
        s.pose = {row.At(1).Number(), row.At(2).Number(), row.At(3).Number(-100.0, 100.0)};
        s.speed = row.At(4).Number();
        s.controls.throttle = row.At(5).Number(0.0, 1.0);
        s.controls.brake = row.At(6).Number(0.0, 1.0);
        s.controls.steer = row.At(7).Number(-1.0, 1.0);
        const int64_t gear = row.At(8).Int(-1, 1);
        if (gear == 0) row.At(8).Fail("a gear: 1 forward or −1 reverse");
        s.controls.reverse = gear < 0;
        s.collision = row.At(9).Int(0, 1) == 1;
        if (!PointInPolygon(s.pose.Position(), lot.boundary))
          throw JsonFormatError{row.pointer(), "the demonstration leaves the lot: the car's centre (" +
                                                   std::to_string(s.pose.x) + ", " + std::to_string(s.pose.y) +
                                                   ") is outside the boundary of \"" + lot.name + "\""};
        demo.samples.push_back(s);
      }
      demos.push_back(std::move(demo));
    }
  });
  if (!st) return st.error();
  return demos;
}

Status ValidateDemonstration(const CollisionChecker& checker, const Demonstration& demo, int index) {
  const Lot& lot = checker.lot();
  const std::string name = "demonstration " + std::to_string(index) + " (" + (demo.style.empty() ? "?" : demo.style) +
                           ", goal " + std::to_string(demo.goal) + ")";
  if (demo.goal < 0 || demo.goal >= static_cast<int>(lot.goals.size()))
    return Error{name + ": the lot \"" + lot.name + "\" has no goal " + std::to_string(demo.goal) + " (it has " +
                 std::to_string(lot.goals.size()) + ")"};
  if (demo.samples.size() < 2) return Error{name + ": needs at least two samples"};
  for (size_t k = 0; k < demo.samples.size(); ++k) {
    const DemoSample& s = demo.samples[k];
    char where[96];
    std::snprintf(where, sizeof where, "sample %zu at t = %.2f s, car at (%.2f, %.2f)", k, s.t, s.pose.x, s.pose.y);
    if (!std::isfinite(s.pose.x) || !std::isfinite(s.pose.y) || !std::isfinite(s.pose.theta) || !std::isfinite(s.t))
      return Error{name + ": sample " + std::to_string(k) + ": the pose or time is not finite"};
    if (!checker.InsideBoundary(s.pose))
      return Error{name + ": " + where + " leaves the lot: the car is not inside the boundary of \"" + lot.name + "\""};
    const int hit = checker.FirstOverlap(s.pose);
    if (hit >= 0)
      return Error{name + ": " + where + " collides: the car overlaps obstacle " + std::to_string(hit) + " (" +
                   lot.obstacles[static_cast<size_t>(hit)].kind + ")"};
    if (s.collision) return Error{name + ": " + where + " collides: the recording flags a collision"};
  }
  return Status::Ok();
}

Status ValidateDemonstrations(const CollisionChecker& checker, const std::vector<Demonstration>& demos) {
  for (size_t i = 0; i < demos.size(); ++i)
    if (Status st = ValidateDemonstration(checker, demos[i], static_cast<int>(i)); !st) return st;
  return Status::Ok();
}

}  // namespace apprentice::tasks::parking
