// Fleet mode's screen (gui/fleet_mode.h, docs/fleet.md "The workbench"): a tile per robot with the
// task's world and that robot's environment drawn as the imitation scene draws it, its frame in
// the colour of who drives (a flashing red frame while it asks for help); beside the tiles the
// queue of robots waiting and why, the keys, the concentration game (click two cards) and the live
// metrics. Click a tile or press its number to take that robot; the task's keys drive it; Space
// hands back. ImGui only, UI thread; no task or learner is named here.

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "gui/fleet_mode.h"
#include "gui/imitation.h"
#include "gui/render/layer_cache.h"
#include "gui/views/fleet_views.h"
#include "gui/views/plot_canvas.h"
#include "tasks/task.h"

namespace apprentice::gui {

namespace im = imitation;
namespace ek = engine::keys;

namespace {

engine::KeyInput FleetKeys() {
  engine::KeyInput k;
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput || io.KeyCtrl) return k;
  k.shift = io.KeyShift;
  k.up = ImGui::IsKeyDown(ek::kUp) || ImGui::IsKeyDown('W');
  k.down = ImGui::IsKeyDown(ek::kDown) || ImGui::IsKeyDown('S');
  k.left = ImGui::IsKeyDown(ek::kLeft) || ImGui::IsKeyDown('A');
  k.right = ImGui::IsKeyDown(ek::kRight) || ImGui::IsKeyDown('D');
  for (int key = 'A'; key <= 'Z'; ++key)
    if (ImGui::IsKeyPressed(key, true)) k.pressed.push_back(key);
  for (int key = '1'; key <= '8'; ++key)
    if (ImGui::IsKeyPressed(key, false)) k.pressed.push_back(key);
  for (int key : {ek::kSpace, ek::kEnter, ek::kUp, ek::kDown, ek::kLeft, ek::kRight})
    if (ImGui::IsKeyPressed(key, true)) k.pressed.push_back(key);
  return k;
}

std::string Clock(double seconds) {
  char b[32];
  const int s = static_cast<int>(seconds);
  std::snprintf(b, sizeof b, "%d:%02d", s / 60, s % 60);
  return b;
}

void DrawTile(ViewContext& ctx, FleetMode& fleet, const im::FleetSnapshot& snap, int i, ImVec2 lo, ImVec2 hi,
              const std::vector<engine::CachedLayer>& cached, engine::DrawList* world) {
  const im::FleetView& view = snap.view;
  const im::RobotView& robot = view.robots[static_cast<size_t>(i)];
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const plot_canvas::Palette pal = plot_canvas::CurrentPalette();
  const float font = ImGui::GetFontSize();
  dl->AddRectFilled(lo, hi, ctx.settings.dark ? IM_COL32(30, 30, 34, 255) : IM_COL32(250, 250, 250, 255));
  Camera2D camera;
  camera.viewport = {lo.x, lo.y + font * 1.5f, hi.x - lo.x, hi.y - lo.y - font * 1.5f};
  const std::array<engine::Vec2, 2> bounds = fleet.task()->Bounds();
  camera.Fit(bounds[0], bounds[1], 8.0f);
  dl->PushClipRect(lo, hi, true);
  for (const engine::CachedLayer& layer : cached) DrawCachedLayer(ctx.renderer, layer, camera, dl);
  ctx.renderer.Draw(*world, camera, dl);
  ctx.renderer.Draw(snap.robots[static_cast<size_t>(i)], camera, dl);  // drawn by the worker
  dl->PopClipRect();
  // the frame: who drives; a request flashes (its phase from the tick: screenshots repeat)
  ImU32 frame = plot_canvas::WithAlpha(pal.text, 70);
  std::string label = std::to_string(i + 1) + " · robot drives";
  if (robot.mode == im::RobotMode::kWaiting) {
    const bool on = ((view.tick - robot.waiting_since) / 6) % 2 == 0;
    frame = on ? HelpColor() : plot_canvas::WithAlpha(HelpColor(), 90);
    label = std::to_string(i + 1) + " · asks for help: " + HelpReasonLabel(robot.reason);
  } else if (robot.mode == im::RobotMode::kHuman) {
    frame = ActorColor(im::Actor::kPerson);
    label = std::to_string(i + 1) + " · you drive";
  }
  const float t = robot.mode == im::RobotMode::kAuto ? 2.0f : 6.0f;
  dl->AddRect(ImVec2(lo.x + t * 0.5f, lo.y + t * 0.5f), ImVec2(hi.x - t * 0.5f, hi.y - t * 0.5f), frame, 0.0f, 0, t);
  char tail[64];
  std::snprintf(tail, sizeof tail, "   tasks %d", robot.successes);
  dl->AddText(ImVec2(lo.x + t + 4, lo.y + t + 1), pal.text, (label + tail).c_str());
  // a click takes this robot
  ImGui::SetCursorScreenPos(lo);
  ImGui::InvisibleButton(("tile" + std::to_string(i)).c_str(), ImVec2(hi.x - lo.x, hi.y - lo.y));
  if (ImGui::IsItemClicked()) fleet.person()->Pick(i);
}

void ShowSidePanel(FleetMode& fleet, const im::FleetSnapshot& snap) {
  const im::FleetView& view = snap.view;
  const im::FleetMetrics& m = snap.metrics;
  const double now = view.tick / view.steps_per_second;
  Heading((std::string("Fleet · ") + im::ConditionName(view.condition)).c_str());
  ImGui::Text("%s of %s simulated", Clock(now).c_str(), Clock(snap.total_ticks / view.steps_per_second).c_str());
  ImGui::TextWrapped(view.condition == im::FleetCondition::kRobotGated
                         ? "Robots ask when their state is novel or risky. 1-%d or a click takes one that asks; "
                           "its keys drive it; Space hands back."
                         : "No robot asks: watch the tiles. 1-%d or a click takes a robot; its keys drive it; "
                           "Space hands back.",
                     static_cast<int>(view.robots.size()));
  Heading("Waiting for help");
  if (view.queue.empty()) ImGui::TextDisabled("nobody");
  for (int r : view.queue) {
    const im::RobotView& rv = view.robots[static_cast<size_t>(r)];
    ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(HelpColor()), "Robot %d: %s, %.1f s", r + 1,
                       HelpReasonLabel(rv.reason).c_str(), (view.tick - rv.waiting_since) / view.steps_per_second);
  }
  // the concentration game: click two cards; refused while you drive a robot
  Heading("Concentration (side task)");
  const im::MemoryGame g = fleet.person()->Game();
  const bool driving = fleet.person()->driving();
  const int cols = 4;
  const float w = std::min(ImGui::GetContentRegionAvail().x / cols - ImGui::GetStyle().ItemSpacing.x, ImGui::GetFontSize() * 2.6f);
  static const char* kFaces[] = {"A", "B", "C", "D", "E", "F", "G", "H", "I", "J", "K", "L", "M", "N", "O", "P"};
  for (int c = 0; c < g.cards(); ++c) {
    if (c % cols) ImGui::SameLine();
    ImGui::PushID(c);
    const bool up = g.face_up(c), out = g.out(c);
    const char* face = out ? " " : up ? kFaces[g.value(c) % 16] : "?";
    ImGui::BeginDisabled(out || driving);
    if (ImGui::Button(face, ImVec2(w, w * 0.62f))) fleet.person()->Turn(c);
    ImGui::EndDisabled();
    ImGui::PopID();
  }
  ImGui::Text("pairs found %d (moves %d)", g.pairs_found(), g.moves());
  Heading("This session");
  ImGui::Text("interventions %d", m.interventions);
  ImGui::Text("  novel %d · risky %d · person %d", m.interventions_novel, m.interventions_risky, m.interventions_person);
  ImGui::Text("your time at the robots %.1f s", m.human_seconds);
  ImGui::Text("robots idle %.1f s", m.idle_seconds);
  ImGui::Text("tasks done %d", m.successes);
  ImGui::Text("  %.2f per robot per minute", m.throughput);
  ImGui::Text("autonomous success %.0f %% of %d", 100.0 * m.autonomous_success_rate, m.autonomous_episodes);
  ImGui::Text("data set %d, %d fits", m.dataset_size, static_cast<int>(m.fits.size()));
}

}  // namespace

void ShowFleetMode(ViewContext& ctx, FleetMode& fleet, engine::DrawList* world) {
  if (!fleet.active()) return;
  if (!ImGui::GetIO().WantTextInput) fleet.person()->Feed(FleetKeys());
  const std::shared_ptr<const im::FleetSnapshot> snap = fleet.snapshot();  // the worker's newest
  if (const std::string e = fleet.NewError(); !e.empty()) ctx.Fail(e);
  const im::FleetView& view = snap->view;
  world->Clear();
  // the task's static layers (a parking lot) come from textures: three tiles, one texture each
  std::vector<engine::CachedLayer> cached;
  if (auto* scene = dynamic_cast<engine::CachedScene*>(fleet.task())) scene->DrawWithCache(&cached, world);
  else fleet.task()->Draw(world);

  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float panel_w = std::clamp(avail.x * 0.32f, 300.0f, 460.0f);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const int n = static_cast<int>(view.robots.size());
  const int cols = n <= 1 ? 1 : n <= 4 ? 2 : n <= 6 ? 3 : 4;
  const int rows = (n + cols - 1) / cols;
  const float gap = 6.0f;
  const float tw = (avail.x - panel_w - gap * cols) / cols, th = (avail.y - gap * (rows - 1)) / rows;
  ImGui::BeginChild("fleet-tiles", ImVec2(avail.x - panel_w - gap, avail.y), false,
                    ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse | ImGuiWindowFlags_NoBackground);
  for (int i = 0; i < n; ++i) {
    const ImVec2 lo(origin.x + (i % cols) * (tw + gap), origin.y + (i / cols) * (th + gap));
    DrawTile(ctx, fleet, *snap, i, lo, ImVec2(lo.x + tw, lo.y + th), cached, world);
  }
  ImGui::EndChild();
  ImGui::SameLine();
  ImGui::BeginChild("fleet-panel", ImVec2(0, avail.y), true);
  ShowSidePanel(fleet, *snap);
  ImGui::EndChild();
}

void FleetModeMenuItems(ViewContext ctx) {
  for (const auto c : {im::FleetCondition::kRobotGated, im::FleetCondition::kHumanGated}) {
    const std::string label = std::string("Fleet mode, 3 robots, ") + im::ConditionName(c);
    if (ImGui::MenuItem(label.c_str()))
      if (Status st = ctx.ws.fleet().Start(ctx.ws.active(), c, 3, 1, true); !st) ctx.Fail(st.error().message);
  }
  if (ImGui::MenuItem("Leave fleet mode", nullptr, false, ctx.ws.fleet().active())) ctx.ws.fleet().Stop();
  const bool comparing = ctx.ws.fleet().showing_comparison();
  if (ImGui::MenuItem("Fleet comparison (the last session of each condition)", nullptr, comparing))
    ctx.ws.fleet().ShowComparison(!comparing);
}

}  // namespace apprentice::gui
