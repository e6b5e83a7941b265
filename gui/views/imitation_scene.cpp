// The scene while an imitation learner runs (imitation_views.h): the states visited as dots in
// the colour of who acted there (the expert's demonstrations and labels against the states the
// robot visited itself: the distribution shift DAgger corrects; LiveFrame::visits, live), the environment now (its own
// drawing, over the task's world), a badge with who is in control, the key help while the person
// drives, and the robot's request for help: a red banner with the reason and a flashing red frame
// (its phase from the learner's step count, so headless screenshots repeat).

#include <imgui.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <string>
#include <unordered_set>

#include "gui/views/imitation_views.h"
#include "gui/views/plot_canvas.h"

namespace apprentice::gui {

namespace im = imitation;

namespace {

ImU32 WithAlphaU(uint32_t c, int alpha) { return (c & 0x00ffffffu) | (static_cast<uint32_t>(alpha) << 24); }

// a box of lines at (x, y) (right-aligned at x when `right`), white text on `bg`; returns its bottom
float TextBox(ImDrawList* dl, float x, float y, const std::vector<std::string>& lines, ImU32 bg, ImU32 fg, bool right,
              float size = 0.0f) {
  const float font = size > 0 ? size : ImGui::GetFontSize(), pad = ImGui::GetFontSize() * 0.45f;
  float w = 0;
  for (const std::string& l : lines) w = std::max(w, plot_canvas::RichText(nullptr, ImVec2(0, 0), 0, l, font));
  const float line = std::round(font * 1.2f);
  const float bw = w + 2 * pad, bh = line * static_cast<float>(lines.size()) + pad;
  const float x0 = right ? x - bw : x;
  dl->AddRectFilled(ImVec2(x0, y), ImVec2(x0 + bw, y + bh), bg, 6.0f);
  for (size_t i = 0; i < lines.size(); ++i)
    plot_canvas::RichText(dl, ImVec2(x0 + pad, y + pad * 0.5f + line * static_cast<float>(i)), fg, lines[i], font);
  return y + bh;
}

// "Robot in control" over "iteration 2 · episode 3 · step 147"
std::vector<std::string> BadgeLines(const im::LiveFrame& f) {
  char line[160];
  std::snprintf(line, sizeof line, "%s in control", ActorLabel(f.actor));
  std::string badge = line;
  badge[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(badge[0])));
  std::snprintf(line, sizeof line, "iteration %d · episode %d · step %d", f.iteration, f.episode, f.step);
  return {badge, line};
}

}  // namespace

ImVec2 ImitationBadgeSize(const im::LiveFrame& frame) {
  const float font = ImGui::GetFontSize(), pad = font * 0.45f;
  float w = 0;
  const std::vector<std::string> lines = BadgeLines(frame);
  for (const std::string& l : lines) w = std::max(w, plot_canvas::RichText(nullptr, ImVec2(0, 0), 0, l, font));
  return ImVec2(w + 2 * pad, std::round(font * 1.2f) * static_cast<float>(lines.size()) + pad);  // as TextBox
}

namespace {

// who drove where: the frame's visits (the initial demonstrations and every training step, live;
// an environment that places nothing leaves none)
template <typename F>
void ForEachVisit(const ImitationSceneInput& in, F&& f) {
  for (const auto& chunk : in.frame->visits)
    for (const im::Visit& v : *chunk) f(v.position, v.actor);
}

}  // namespace

void DrawImitationWorld(const ImitationSceneInput& in, const Camera2D& camera, DrawListRenderer& renderer,
                        ImDrawList* dl, engine::DrawList* scratch) {
  scratch->Clear();
  // the distribution-shift picture: dots of a fixed size on the screen, the supervisors' states
  // under the robot's own (drawn in that order), each in its actor's colour; one dot per actor and
  // dot-sized square of the world (a gridworld's visits all sit on cell centres: thousands of
  // dots drawn over each other would cost the frame and show nothing more)
  const float r = 3.5f / std::max(1e-6f, camera.pixels_per_unit);
  std::unordered_set<uint64_t> drawn;
  for (im::Actor who : {im::Actor::kExpert, im::Actor::kPerson, im::Actor::kRobot})
    ForEachVisit(in, [&](const Eigen::Vector2f& p, im::Actor actor) {
      if (actor != who) return;
      const auto cell = [r](float v) { return static_cast<uint64_t>(static_cast<uint32_t>(static_cast<int32_t>(std::floor(v / r)))); };
      const uint64_t key = ((cell(p.x()) << 32) | cell(p.y())) * 3 + static_cast<uint64_t>(who);
      if (drawn.insert(key).second) scratch->discs.push_back({{p.x(), p.y()}, r, WithAlphaU(ActorColor(who), 190), 0, 0.0f});
    });
  renderer.Draw(*scratch, camera, dl);
  renderer.Draw(in.frame->scene, camera, dl);
}

void DrawImitationOverlay(const ImitationSceneInput& in, ImVec2 lo, ImVec2 hi) {
  const im::LiveFrame& f = *in.frame;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float font = ImGui::GetFontSize(), pad = font * 0.5f;
  const bool person_drives = f.actor == im::Actor::kPerson;

  // who is in control: a badge in the actor's colour at the top right
  float y = TextBox(dl, hi.x - pad, in.badge_top, BadgeLines(f), ActorColor(f.actor), IM_COL32(255, 255, 255, 255), true);

  // the keys while the person drives (or has asked to)
  const bool wants = in.person && in.person->InControl();
  if ((person_drives || wants) && in.person) {
    std::vector<std::string> rows{wants ? "You drive: Space hands back to the robot" : "Space: hand back"};
    if (const im::HumanControl* human = in.person->human())
      for (const auto& [keys, what] : human->KeyHelp()) rows.push_back(keys + "   " + what);
    y = TextBox(dl, hi.x - pad, y + pad * 0.5f, rows, IM_COL32(255, 255, 255, 235), IM_COL32(20, 20, 20, 255), true);
  }

  if (!f.asking_for_help) return;
  // the request: a banner under the caption and a flashing frame round the scene
  const ImU32 red = HelpColor();
  const float t = std::max(6.0f, font * 0.4f);
  const ImU32 frame = FlashOn(f) ? red : WithAlphaU(red, 80);
  dl->AddRect(ImVec2(lo.x + t * 0.5f, lo.y + t * 0.5f), ImVec2(hi.x - t * 0.5f, hi.y - t * 0.5f), frame, 0.0f, 0, t);
  // large text (App::LoadFonts' second font) when it fits the scene, else the UI font
  const std::string first = "The robot asks for help: " + HelpReasonLabel(f.reason);
  const std::string why = HelpReasonExplanation(f.reason);
  const std::string second = (why.empty() ? "" : why + " · ") + (person_drives || wants ? "you have control" : "Space: take over");
  auto width_at = [&](float size) {
    return std::max(plot_canvas::RichText(nullptr, ImVec2(0, 0), 0, first, size),
                    plot_canvas::RichText(nullptr, ImVec2(0, 0), 0, second, size)) + 2 * pad;
  };
  ImFontAtlas* atlas = ImGui::GetIO().Fonts;
  const float room = hi.x - lo.x - 2 * (t + pad);
  const bool large = atlas->Fonts.Size > 1 && atlas->Fonts[1]->IsLoaded() && width_at(atlas->Fonts[1]->FontSize) <= room;
  if (large) ImGui::PushFont(atlas->Fonts[1]);
  const float size = ImGui::GetFontSize();
  const float w = width_at(size);
  const float x = lo.x + std::max(pad + t, (hi.x - lo.x - w) * 0.5f);
  const float top = std::max(in.caption_bottom + 6.0f, y + pad * 0.5f);  // under the badge: never over it
  dl->PushClipRect(ImVec2(lo.x + t, lo.y), ImVec2(hi.x - t, hi.y), true);
  TextBox(dl, x, top, {first, second}, WithAlphaU(red, 230), IM_COL32(255, 255, 255, 255), false, size);
  dl->PopClipRect();
  if (large) ImGui::PopFont();
}

namespace {
const char* DroveLabel(im::Actor actor) {
  switch (actor) {
    case im::Actor::kExpert: return "expert drove here";
    case im::Actor::kRobot: return "robot drove here";
    case im::Actor::kPerson: return "person drove here";
  }
  return "";
}
constexpr im::Actor kActors[] = {im::Actor::kExpert, im::Actor::kRobot, im::Actor::kPerson};
}  // namespace

std::vector<tasks::LegendEntry> ImitationLegend(const ImitationSceneInput& in) {
  bool present[3] = {false, false, false};
  ForEachVisit(in, [&](const Eigen::Vector2f&, im::Actor actor) { present[static_cast<int>(actor)] = true; });
  std::vector<tasks::LegendEntry> out;
  for (im::Actor a : kActors)
    if (present[static_cast<int>(a)]) out.push_back({ActorColor(a), DroveLabel(a), true});
  return out;
}

}  // namespace apprentice::gui
