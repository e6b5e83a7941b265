// The helicopter's scene (session.h): the ground, the teacher's flights of the manoeuvre (thin)
// with each one's helicopter at the sample DTW aligned to the replay's step (so the flights are
// shown aligned in time), the learned target (thick), the controller's flight, the controller's
// helicopter beside the best demonstration's, and a panel of the reward weights and errors.

#include <cmath>
#include <cstdio>

#include "tasks/helicopter/session.h"
#include "engine/palette.h"

namespace apprentice::tasks::helicopter {
namespace {

constexpr uint32_t kGround = engine::PackRgba(120, 160, 90);
constexpr uint32_t kFlight = engine::PackRgba(235, 160, 0, 150);  // palette::kDemonstration, faint: many
constexpr uint32_t kTarget = engine::palette::kLearner;
constexpr uint32_t kController = engine::palette::kLearnerReverse;  // the learned model flown: the learner's family
constexpr uint32_t kBest = engine::palette::kDemonstrationReverse;  // one demonstration, the darker amber
constexpr uint32_t kFlying = engine::palette::kPerson;
constexpr uint32_t kText = engine::PackRgba(20, 20, 20);

std::vector<engine::Vec2> PathOf(const std::vector<State>& states) {
  std::vector<engine::Vec2> out;
  out.reserve(states.size());
  for (const State& s : states) out.push_back({static_cast<float>(s[0]), static_cast<float>(s[1])});
  return out;
}

std::string Fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

// the panel's lines: `step` world units apart (a 24th of the view's height, ≈ 25 px when fitted)
struct Panel {
  float x, y, step;
  void Line(engine::DrawList* out, const std::string& text, uint32_t color = kText) {
    out->texts.push_back({{x, y}, text, color, 1.0f, false});
    y -= step;
  }
};

}  // namespace

// The view: the manoeuvre's flights padded by 1 m in the lower 58 % of a box 1.05 times as wide as
// high, the panel of weights and errors above them.
std::array<engine::Vec2, 2> HelicopterTask::Bounds() const {
  float lo_x = 1e9f, hi_x = -1e9f, lo_z = 1e9f, hi_z = -1e9f;
  for (const Flight& f : doc_.flights)
    if (f.manoeuvre == doc_.airfield.manoeuvre)
      for (const State& s : f.states) {
        lo_x = std::min(lo_x, static_cast<float>(s[0])), hi_x = std::max(hi_x, static_cast<float>(s[0]));
        lo_z = std::min(lo_z, static_cast<float>(s[1])), hi_z = std::max(hi_z, static_cast<float>(s[1]));
      }
  if (lo_x > hi_x) lo_x = -3, hi_x = 3, lo_z = 8, hi_z = 12;
  lo_x -= 1.0f, hi_x += 1.0f, lo_z -= 1.0f, hi_z += 1.0f;
  const float height = std::max((hi_z - lo_z) / 0.58f, (hi_x - lo_x) / 1.05f);
  const float width = 1.05f * height, cx = 0.5f * (lo_x + hi_x);
  return {engine::Vec2{cx - 0.5f * width, lo_z}, engine::Vec2{cx + 0.5f * width, lo_z + height}};
}

void HelicopterTask::Draw(engine::DrawList* out) {
  const auto [lo, hi] = Bounds();
  if (lo.y < 0) {
    out->polygons.push_back({{{lo.x, lo.y}, {hi.x, lo.y}, {hi.x, 0}, {lo.x, 0}}, kGround});
    out->segments.push_back({{lo.x, 0}, {hi.x, 0}, engine::PackRgba(60, 90, 40), 2.0f});
  }
  const Result<Apprenticeship>& a = Learned();
  const int t = ReplayStep();
  for (const Flight& f : doc_.flights)
    if (f.manoeuvre == doc_.airfield.manoeuvre) out->polylines.push_back({PathOf(f.states), kFlight, 1.0f});
  const float line = (hi.y - lo.y) / 24.0f;
  Panel panel{lo.x + 0.3f * line, hi.y - 0.5f * line, line};
  panel.Line(out, "Helicopter: " + ManoeuvreLabel(doc_.airfield.manoeuvre));
  if (a) {
    out->polylines.push_back({PathOf(a->target.states), kTarget, 4.0f});
    out->polylines.push_back({PathOf(a->flight.states), kController, 2.0f});
    // the flights aligned in time: each one's sample matched to the replay's step
    std::vector<const Flight*> demos;
    for (const Flight& f : doc_.flights)
      if (f.manoeuvre == doc_.airfield.manoeuvre) demos.push_back(&f);
    const size_t step = static_cast<size_t>(std::min(t, a->target.Size() - 1));
    const State* best = nullptr;
    for (size_t k = 0; k < demos.size() && k < a->target.aligned_index.size(); ++k) {
      const int j = a->target.aligned_index[k][step];
      if (j < 0) continue;
      const State& s = demos[k]->states[static_cast<size_t>(j)];
      if (static_cast<int>(k) == a->best_flight) best = &s;
      else out->discs.push_back({{static_cast<float>(s[0]), static_cast<float>(s[1])}, 0.012f * (hi.y - lo.y), kFlight, 0xff000000, 1.0f});
    }
    const State& target = a->target.states[step];
    out->discs.push_back({{static_cast<float>(target[0]), static_cast<float>(target[1])}, 0.015f * (hi.y - lo.y), kTarget, 0xff000000, 1.0f});
    // the controller's helicopter, the best demonstration's over it half transparent
    DrawHelicopter(a->flight.states[std::min(step, a->flight.states.size() - 1)], kController, out);
    if (best) DrawHelicopter(*best, (kBest & 0x00ffffffu) | 0x90000000u, out);
    const StateWeights q = a->reward.MeanQ();
    panel.Line(out, Fmt("t = %.2f s of %.2f s", step * kDt, a->target.Size() * kDt));
    panel.Line(out, "Reward weights (1/variance, mean over t):");
    panel.Line(out, Fmt("  x %.0f, z %.0f /m²;  θ %.0f /rad²", q[0], q[1], q[2]));
    panel.Line(out, Fmt("  vx %.1f, vz %.1f /(m/s)²;  ω %.1f /(rad/s)²", q[3], q[4], q[5]));
    panel.Line(out, Fmt("  collective %.3f /N²  cyclic %.2f /(N·m)²", a->reward.r[0], a->reward.r[1]));
    panel.Line(out, Fmt("Model error (held out): %.3f %.3f m/s², %.3f rad/s²", a->held_out.rms[0], a->held_out.rms[1], a->held_out.rms[2]));
    panel.Line(out, Fmt("LQR flight: %.3f m, %.3f rad RMS", a->error.position, a->error.pitch), kController);
    panel.Line(out, Fmt("Best demonstration: %.3f m, %.3f rad (aligned)", a->best_aligned.position, a->best_aligned.pitch), kBest);
    panel.Line(out, Fmt("Open-loop mean controls: %.2f m, %.2f rad", a->error_open_loop.position, a->error_open_loop.pitch),
         kText);
  } else {
    panel.Line(out, a.error().message, kFlying);
  }
  if (mode_ == Mode::kFlying && flying_) {
    out->polylines.push_back({PathOf(recording_.states), kFlying, 2.0f});
    DrawHelicopter(flying_->state(), kFlying, out);
    panel.Line(out, Fmt("Flying: collective %.0f N, cyclic %.1f N·m", keys_controls_[0], keys_controls_[1]), kFlying);
  }
}

std::string HelicopterTask::Caption() const {
  int n = 0;
  for (const Flight& f : doc_.flights) n += f.manoeuvre == doc_.airfield.manoeuvre;
  return doc_.airfield.name + " · " + ManoeuvreLabel(doc_.airfield.manoeuvre) + " · " + std::to_string(n) +
         " teacher flight(s) · gusts " + Fmt("%.1f m/s", doc_.airfield.gust);
}

std::vector<LegendEntry> HelicopterTask::Legend(bool) const {
  return {{kFlight, "teacher's flights"}, {kTarget, "learned target"}, {kController, "LQR flight (learned model)"},
          {kBest, "best demonstration", true}, {kFlying, "keyboard flight"}};
}

std::string HelicopterTask::StatusText() const {
  if (mode_ == Mode::kFlying) return "flying (Enter keeps, Escape discards)";
  return message_.empty() ? "F: fly with the keyboard" : message_;
}

}  // namespace apprentice::tasks::helicopter
