// The highway task's scene (session.h): the road from above, scrolling with the ego car (x: metres
// across the road from the left edge of the off-road-left lane; y: metres along the road, the ego
// at 0, ahead up), lane markings and shoulders, the traffic, the ego car and its trail of the last
// 3 s, and beside the road the feature expectations of the drive filling in over the
// demonstrations' μ̂_E.

#include <cmath>
#include <cstdio>

#include "tasks/highway/drivers.h"
#include "tasks/highway/mdp.h"
#include "tasks/highway/session.h"
#include "engine/palette.h"

namespace apprentice::tasks::highway {

namespace {

using engine::PackRgba;
using engine::Vec2;

// colours, each with one meaning
constexpr uint32_t kAsphalt = PackRgba(70, 72, 78);
constexpr uint32_t kShoulder = PackRgba(150, 140, 110);
constexpr uint32_t kMarking = PackRgba(245, 245, 245);
constexpr uint32_t kTraffic = PackRgba(175, 180, 190);
constexpr uint32_t kHit = engine::palette::kDanger;
constexpr uint32_t kDemoCar = engine::palette::kDemonstration;     // a demonstration (keyboard or style)
constexpr uint32_t kLearnedCar = engine::palette::kLearner;  // the learned driver
constexpr uint32_t kInk = PackRgba(20, 20, 25);
constexpr uint32_t kPanel = PackRgba(250, 250, 250);

constexpr float kRoadWidth = static_cast<float>(kNumLanes * kLaneWidth);
constexpr float kAhead = 42.0f, kBehind = -24.0f;
constexpr float kPanelX = 21.0f, kPanelRight = 54.0f;

engine::Polygon Box(float x0, float y0, float x1, float y1, uint32_t fill, uint32_t outline = 0, float width = 0.0f) {
  return engine::Polygon{{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, fill, outline, width};
}

// a car centred at (x, y), heading `h` (rad, positive to the right of the road)
engine::Polygon CarShape(float x, float y, float h, uint32_t fill) {
  const float hl = static_cast<float>(kCarLength / 2), hw = static_cast<float>(kCarWidth / 2);
  const float c = std::cos(h), s = std::sin(h);
  auto P = [&](float along, float across) { return Vec2{x + across * c + along * s, y + along * c - across * s}; };
  return engine::Polygon{{P(-hl, -hw), P(-hl, hw), P(hl, hw), P(hl, -hw)}, fill, kInk, 1.5f};
}

}  // namespace

std::array<engine::Vec2, 2> HighwayTask::Bounds() const { return {Vec2{-1.0f, kBehind}, Vec2{kPanelRight, kAhead}}; }

void HighwayTask::DrawRoad(engine::DrawList* out) const {
  const Simulator fallback(doc_.road.traffic, doc_.road.training_seed);
  const Simulator& sim = sim_ ? *sim_ : fallback;
  const double ego = sim.ego_x();
  const float lw = static_cast<float>(kLaneWidth);
  out->polygons.push_back(Box(0, kBehind, lw, kAhead, kShoulder));
  out->polygons.push_back(Box(4 * lw, kBehind, kRoadWidth, kAhead, kShoulder));
  out->polygons.push_back(Box(lw, kBehind, 4 * lw, kAhead, kAsphalt));
  // edge lines solid, lane lines dashed (3 m every 12 m), scrolling with the road
  for (float x : {lw, 4 * lw}) out->segments.push_back({{x, kBehind}, {x, kAhead}, kMarking, 3.0f});
  const float phase = static_cast<float>(std::fmod(ego, 12.0));
  for (float x : {2 * lw, 3 * lw})
    for (float y = kBehind - phase; y < kAhead; y += 12.0f)
      out->segments.push_back({{x, std::max(y, kBehind)}, {x, std::min(y + 3.0f, kAhead)}, kMarking, 2.0f});
  // traffic
  for (const Car& c : sim.cars()) {
    const float y = static_cast<float>(c.x - ego);
    if (y < kBehind + 2.5f || y > kAhead - 2.5f) continue;
    out->polygons.push_back(CarShape(static_cast<float>((c.lane + 0.5) * kLaneWidth), y, 0.0f, c.hit ? kHit : kTraffic));
  }
  // the trail of the last 3 s, then the ego car
  const uint32_t ego_color = mode_ == Mode::kLearned ? kLearnedCar : kDemoCar;
  if (trail_.size() >= 2) {
    engine::Polyline trail;
    trail.color = (ego_color & 0x00ffffffu) | 0xb0000000u;
    trail.width = 4.0f;
    for (const Vec2& p : trail_)
      if (p.y - ego > kBehind) trail.points.push_back({p.x, static_cast<float>(p.y - ego)});
    if (trail.points.size() >= 2) out->polylines.push_back(std::move(trail));
  }
  out->polygons.push_back(CarShape(static_cast<float>(sim.ego_y()), 0.0f, static_cast<float>(sim.heading()), ego_color));
  // the target lane, a tick on the road's lower edge
  const float tx = static_cast<float>((sim.target() + 0.5) * kLaneWidth);
  out->polygons.push_back(engine::Polygon{{{tx - 1.2f, kBehind + 0.3f}, {tx + 1.2f, kBehind + 0.3f}, {tx, kBehind + 2.3f}}, ego_color, kInk, 1.0f});
}

void HighwayTask::DrawPanel(engine::DrawList* out) const {
  // one row per feature: μ̂_E of the demonstrations (outlined, blue) and μ of the drive so far
  // (filled, the car's colour); bars are 24 m long at μ = 1
  const Eigen::VectorXd demo = DemoMu();
  const bool have_demo = !doc_.demos.empty();
  const uint32_t drive_color = mode_ == Mode::kLearned ? kLearnedCar : kDemoCar;
  out->polygons.push_back(Box(kPanelX - 1.0f, kBehind, kPanelRight, kAhead, kPanel, PackRgba(200, 200, 205), 1.0f));
  char buf[96];
  const int steps = sim_ ? sim_->steps() : 0;
  std::snprintf(buf, sizeof buf, "t = %.1f s \u00b7 %d collision(s)", steps * kDt, sim_ ? sim_->collisions() : 0);
  out->texts.push_back({{kPanelX, kAhead - 0.8f}, buf, kInk, 1.0f, false});
  out->texts.push_back({{kPanelX, kAhead - 4.2f}, "\u03bc = (1\u2212\u03b3) \u03a3 \u03b3^t \u03c6(s_t)", kInk, 1.0f, false});
  const float x0 = kPanelX + 12.0f, len = kPanelRight - x0 - 1.0f;
  const float top = kAhead - 9.5f, row = 3.85f;
  for (int k = 0; k < kNumFeatures; ++k) {
    const float y = top - row * k;
    out->texts.push_back({{kPanelX, y + 1.0f}, FeatureNames()[static_cast<size_t>(k)], kInk, 0.95f, false});
    out->polygons.push_back(Box(x0, y - 1.2f, x0 + len, y + 1.2f, PackRgba(232, 232, 236)));
    if (drive_mu_.size() == kNumFeatures && drive_mu_[k] > 0)
      out->polygons.push_back(Box(x0, y - 0.8f, x0 + len * static_cast<float>(std::min(1.0, drive_mu_[k])), y + 0.8f, drive_color));
    if (have_demo && demo[k] > 0)
      out->polygons.push_back(
          Box(x0, y - 1.2f, x0 + len * static_cast<float>(std::min(1.0, demo[k])), y + 1.2f, 0, kDemoCar, 2.0f));
  }
}

void HighwayTask::Draw(engine::DrawList* out) {
  DrawRoad(out);
  DrawPanel(out);
}

std::string HighwayTask::Caption() const {
  std::string drivers;
  for (const Demonstration& d : doc_.demos) drivers += (drivers.empty() ? "" : ", ") + (IsStyle(d.driver) ? StyleLabel(d.driver) : d.driver);
  std::string s = doc_.road.name + " road \u00b7 " + (doc_.demos.empty() ? "no demonstration" : drivers);
  switch (mode_) {
    case Mode::kDriving: s += " \u00b7 recording a keyboard demonstration"; break;
    case Mode::kReplay: s += " \u00b7 replaying demonstration " + std::to_string(replay_index_ + 1); break;
    case Mode::kLearned: s += " \u00b7 learned (" + learned_label_ + "), " + (learned_unseen_ ? "unseen traffic" : "same traffic"); break;
    case Mode::kIdle: break;
  }
  return s;
}

std::vector<LegendEntry> HighwayTask::Legend(bool learned) const {
  (void)learned;
  return {{kDemoCar, "demonstration, \u03bc\u0302_E", true},
          {kLearnedCar, "learned driver", true},
          {kTraffic, "traffic", true},
          {kHit, "hit", true}};
}

std::string HighwayTask::StatusText() const {
  if (!sim_) return "Enter: drive a demonstration with \u2190 \u2192";
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s lane \u00b7 step %d of %d \u00b7 %d collision(s)", LaneNames()[static_cast<size_t>(sim_->lane())].c_str(),
                sim_->steps(), drive_steps_, sim_->collisions());
  return buf;
}

}  // namespace apprentice::tasks::highway
