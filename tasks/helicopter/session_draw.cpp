// The helicopter's scene (session.h): the ground, the teacher's flights of the manoeuvre (thin)
// with each one's helicopter at the sample DTW aligned to the replay's step (so the flights are
// shown aligned in time), the learned target (thick), the receding iLQR's live flight and
// helicopter beside the best demonstration's, and a panel of the reward weights and errors; or
// (View::kAligned) the demonstrations as time plots before and after alignment.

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
  RequestLearning();
  AdvanceLive();
  const auto [lo, hi] = Bounds();
  const Apprenticeship* a = Ready();
  const float line = (hi.y - lo.y) / 24.0f;
  if (a && view_ == View::kAligned && mode_ != Mode::kFlying) return DrawAligned(out, *a);
  if (lo.y < 0) {
    out->polygons.push_back({{{lo.x, lo.y}, {hi.x, lo.y}, {hi.x, 0}, {lo.x, 0}}, kGround});
    out->segments.push_back({{lo.x, 0}, {hi.x, 0}, engine::PackRgba(60, 90, 40), 2.0f});
  }
  const int t = ReplayStep();
  for (const Flight& f : doc_.flights)
    if (f.manoeuvre == doc_.airfield.manoeuvre) out->polylines.push_back({PathOf(f.states), kFlight, 1.0f});
  Panel panel{lo.x + 0.3f * line, hi.y - 0.5f * line, line};
  panel.Line(out, "Helicopter: " + ManoeuvreLabel(doc_.airfield.manoeuvre));
  if (a) {
    out->polylines.push_back({PathOf(a->target.states), kTarget, 4.0f});
    // the controller in the loop: the receding iLQR's flight so far, and where it is now
    std::vector<State> flown = live_ ? live_->flight.states : std::vector<State>{};
    if (live_) flown.push_back(live_->sim.state());
    out->polylines.push_back({PathOf(flown), kController, 2.0f});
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
    if (live_) DrawHelicopter(live_->sim.state(), kController, out);
    if (best) DrawHelicopter(*best, (kBest & 0x00ffffffu) | 0x90000000u, out);
    const StateWeights q = a->reward.MeanQ();
    panel.Line(out, Fmt("t = %.2f s of %.2f s", step * kDt, a->target.Size() * kDt));
    panel.Line(out, "Reward weights (1/variance, mean over t):");
    panel.Line(out, Fmt("  x %.0f, z %.0f /m²;  θ %.0f /rad²", q[0], q[1], q[2]));
    panel.Line(out, Fmt("  vx %.1f, vz %.1f /(m/s)²;  ω %.1f /(rad/s)²", q[3], q[4], q[5]));
    panel.Line(out, Fmt("  collective %.3f /N²  cyclic %.2f /(N·m)²", a->reward.r[0], a->reward.r[1]));
    panel.Line(out, Fmt("Model error (held out): %.3f %.3f m/s², %.3f rad/s²", a->held_out.rms[0], a->held_out.rms[1], a->held_out.rms[2]));
    panel.Line(out, Fmt("iLQR flight (receding %.0f s): %.3f m, %.3f rad RMS", a->receding.horizon_steps * kDt, a->error.position, a->error.pitch),
               kController);
    panel.Line(out, Fmt("Best demonstration: %.3f m, %.3f rad (aligned)", a->best_aligned.position, a->best_aligned.pitch), kBest);
    panel.Line(out, Fmt("TV-LQR %.3f m;  open-loop mean controls %.2f m", a->error_tvlqr.position, a->error_open_loop.position), kText);
  } else if (Learning()) {
    const auto [fraction, stage] = LearningProgress();
    panel.Line(out, "Learning: " + stage + Fmt(" (%.0f %%)", 100.0 * fraction));
    panel.Line(out, "Escape cancels; the window stays usable meanwhile");
  } else if (cancelled_) {
    panel.Line(out, "The learning was cancelled: L learns again", kFlying);
  } else if (learned_ && learned_->version == versions_.version()) {
    panel.Line(out, learned_->result.error().message, kFlying);
  }
  if (mode_ == Mode::kFlying && flying_) {
    out->polylines.push_back({PathOf(recording_.states), kFlying, 2.0f});
    DrawHelicopter(flying_->state(), kFlying, out);
    panel.Line(out, Fmt("Flying: collective %.0f N, cyclic %.1f N·m", keys_controls_[0], keys_controls_[1]), kFlying);
  }
}

// The aligned demonstrations as time plots in the scene's box: x, z and θ against time, on each
// flight's own clock (left) and DTW-aligned to the target's (right), where the flights collapse
// onto the target; the target's ±2σ band on the right.
void HelicopterTask::DrawAligned(engine::DrawList* out, const Apprenticeship& a) {
  const auto [lo, hi] = Bounds();
  const float W = hi.x - lo.x, H = hi.y - lo.y, line = H / 24.0f;
  Panel panel{lo.x + 0.3f * line, hi.y - 0.5f * line, line};
  std::vector<const Flight*> demos;
  for (const Flight& f : doc_.flights)
    if (f.manoeuvre == doc_.airfield.manoeuvre) demos.push_back(&f);
  panel.Line(out, "Helicopter: " + ManoeuvreLabel(doc_.airfield.manoeuvre) + " · " + std::to_string(demos.size()) +
                      " teacher flights, before and after alignment");
  int longest = a.target.Size();
  for (const Flight* f : demos) longest = std::max(longest, f->Size());
  const double seconds = longest * kDt;
  const char* names[3] = {"x (m)", "z (m)", "θ (rad)"};
  const float left = lo.x + 0.09f * W, gap = 0.04f * W, pw = (W - 0.09f * W - 0.03f * W - gap) / 2.0f;
  const float top = hi.y - 2.6f * line, ph = (top - lo.y - 1.8f * line - 2.0f * 0.9f * line) / 3.0f;
  for (int row = 0; row < 3; ++row) {
    const int c = row;  // state component: x, z, θ
    double vlo = 1e300, vhi = -1e300;
    for (const Flight* f : demos)
      for (const State& s : f->states) vlo = std::min(vlo, s[c]), vhi = std::max(vhi, s[c]);
    if (!(vhi > vlo)) vlo -= 1, vhi += 1;
    const double pad = 0.08 * (vhi - vlo);
    vlo -= pad, vhi += pad;
    const float y0 = top - (row + 1) * ph - row * 0.9f * line;
    for (int col = 0; col < 2; ++col) {
      const float x0 = left + col * (pw + gap);
      auto P = [&](double t, double v) {
        return engine::Vec2{x0 + static_cast<float>(t / seconds) * pw, y0 + static_cast<float>((v - vlo) / (vhi - vlo)) * ph};
      };
      // the frame, the zero line where it is inside, the value range and the time axis
      const uint32_t axis = engine::PackRgba(90, 90, 90);
      out->segments.push_back({{x0, y0}, {x0 + pw, y0}, axis, 1.0f});
      out->segments.push_back({{x0, y0}, {x0, y0 + ph}, axis, 1.0f});
      out->segments.push_back({{x0 + pw, y0}, {x0 + pw, y0 + ph}, axis, 1.0f});
      out->segments.push_back({{x0, y0 + ph}, {x0 + pw, y0 + ph}, axis, 1.0f});
      if (col == 1) {  // ±2σ of the aligned flights around the target
        std::vector<engine::Vec2> band;
        for (int t = 0; t < a.target.Size(); ++t)
          band.push_back(P(t * kDt, a.target.states[static_cast<size_t>(t)][c] + 2.0 * std::sqrt(a.target.state_variance[static_cast<size_t>(t)][c])));
        for (int t = a.target.Size() - 1; t >= 0; --t)
          band.push_back(P(t * kDt, a.target.states[static_cast<size_t>(t)][c] - 2.0 * std::sqrt(a.target.state_variance[static_cast<size_t>(t)][c])));
        // a strip of quads: the band need not be convex
        for (int t = 0; t + 1 < a.target.Size(); ++t) {
          const size_t i = static_cast<size_t>(t), n = band.size();
          engine::Polygon quad;  // counter-clockwise: lower(t), lower(t+1), upper(t+1), upper(t)
          quad.points = {band[n - 1 - i], band[n - 2 - i], band[i + 1], band[i]};
          quad.fill = (kTarget & 0x00ffffffu) | 0x40000000u;
          quad.antialiased = false;  // no seams between the strip's pieces
          out->polygons.push_back(std::move(quad));
        }
      }
      for (size_t k = 0; k < demos.size(); ++k) {
        std::vector<engine::Vec2> pts;
        if (col == 0) {
          for (int t = 0; t < demos[k]->Size(); ++t) pts.push_back(P(t * kDt, demos[k]->states[static_cast<size_t>(t)][c]));
        } else if (k < a.target.aligned_index.size()) {
          for (int t = 0; t < a.target.Size(); ++t)
            if (const int j = a.target.aligned_index[k][static_cast<size_t>(t)]; j >= 0)
              pts.push_back(P(t * kDt, demos[k]->states[static_cast<size_t>(j)][c]));
        }
        out->polylines.push_back({pts, static_cast<int>(k) == a.best_flight ? kBest : kFlight, 1.5f});
      }
      if (col == 1) {
        std::vector<engine::Vec2> pts;
        for (int t = 0; t < a.target.Size(); ++t) pts.push_back(P(t * kDt, a.target.states[static_cast<size_t>(t)][c]));
        out->polylines.push_back({pts, kTarget, 3.0f});
      }
      // labels: the quantity and its range left of the first column, the time under the last row
      if (col == 0) {
        out->texts.push_back({{lo.x + 0.2f * line, y0 + 0.5f * ph + 0.4f * line}, names[row], kText, 1.0f, false});
        out->texts.push_back({{lo.x + 0.2f * line, y0 + ph - 0.1f * line}, Fmt("%.1f", vhi), kText, 1.0f, false});
        out->texts.push_back({{lo.x + 0.2f * line, y0 + 0.9f * line}, Fmt("%.1f", vlo), kText, 1.0f, false});
      }
      if (row == 0)
        out->texts.push_back({{x0, y0 + ph + 1.0f * line},
                              col == 0 ? std::string("as flown (own clocks)") : std::string("DTW-aligned (target clock)"),
                              kText, 1.0f, false});
      if (row == 2) {
        out->texts.push_back({{x0, y0 - 0.25f * line}, "0 s", kText, 1.0f, false});
        out->texts.push_back({{x0 + pw - 2.2f * line, y0 - 0.25f * line}, Fmt("%.1f s", seconds), kText, 1.0f, false});
      }
    }
  }
}

std::string HelicopterTask::Caption() const {
  int n = 0;
  for (const Flight& f : doc_.flights) n += f.manoeuvre == doc_.airfield.manoeuvre;
  return doc_.airfield.name + " · " + ManoeuvreLabel(doc_.airfield.manoeuvre) + " · " + std::to_string(n) +
         " teacher flight(s) · gusts " + Fmt("%.1f m/s", doc_.airfield.gust);
}

std::vector<LegendEntry> HelicopterTask::Legend(bool) const {
  if (view_ == View::kAligned)
    return {{kFlight, "teacher's flights"}, {kBest, "best demonstration"}, {kTarget, "learned target (±2σ band)"}};
  return {{kFlight, "teacher's flights"}, {kTarget, "learned target"}, {kController, "iLQR flight (learned model, live)"},
          {kBest, "best demonstration", true}, {kFlying, "keyboard flight"}};
}

std::string HelicopterTask::StatusText() const {
  if (mode_ == Mode::kFlying) return "flying (Enter keeps, Escape discards)";
  if (Learning()) {
    const auto [fraction, stage] = LearningProgress();
    return "learning: " + stage + Fmt(" (%.0f %%); Escape cancels", 100.0 * fraction);
  }
  // the last message is the host's (Say hands it on), shown beside this text: not repeated here
  return view_ == View::kAligned ? "V: back to the flight view · F: fly with the keyboard" : "F: fly with the keyboard · V: aligned view";
}

}  // namespace apprentice::tasks::helicopter
