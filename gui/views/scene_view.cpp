// The scene view: the world drawn through the camera, pan (right/middle drag, or the pan tool),
// zoom (wheel, around the cursor), tool input, a legend and a caption.

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gui/views/view.h"

namespace apprentice::gui {

namespace {

std::string Format(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, std::abs(v) >= 100 ? "%.0f" : "%.2g", v);
  if (std::abs(v) < 100 && std::abs(v) >= 1) std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

// a box in a corner of the scene with a colour bar or terrain swatches
void DrawLegend(const ViewContext& ctx, const ImVec2& lo, const ImVec2& hi) {
  const Workspace& ws = ctx.ws;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float font = ImGui::GetFontSize();
  const float pad = font * 0.5f;
  const ImU32 bg = IM_COL32(255, 255, 255, 235), fg = IM_COL32(20, 20, 20, 255);
  const CellFill fill = ws.overlays().fill;
  if (fill == CellFill::kTerrain) {
    const auto& terrains = ws.world().terrains;
    if (terrains.size() < 2) return;
    // one row of swatches, so the legend stays below the world
    const float row = font * 1.3f;
    float w = pad;
    for (const auto& t : terrains) w += font + pad * 0.6f + ImGui::CalcTextSize(t.name.c_str()).x + pad * 1.6f;
    const ImVec2 size(w, row + 2 * pad);
    const ImVec2 p(lo.x + pad, hi.y - size.y - pad);
    dl->AddRectFilled(p, ImVec2(p.x + size.x, p.y + size.y), bg, 6.0f);
    float x = p.x + pad;
    const float y = p.y + pad + (row - font) * 0.5f;
    for (const auto& t : terrains) {
      dl->AddRectFilled(ImVec2(x, y), ImVec2(x + font, y + font), t.color);
      dl->AddRect(ImVec2(x, y), ImVec2(x + font, y + font), fg);
      x += font + pad * 0.6f;
      dl->AddText(ImVec2(x, y), fg, t.name.c_str());
      x += ImGui::CalcTextSize(t.name.c_str()).x + pad * 1.6f;
    }
    return;
  }
  const gw::ColorScale& scale = ws.fill_scale();
  const char* caption = fill == CellFill::kReward ? "reward r(s) = w·φ(s)" : "value V*(s) under w";
  const float bar_w = std::min(font * 15.0f, (hi.x - lo.x) * 0.45f), bar_h = font * 0.9f;
  const ImVec2 size(bar_w + 2 * pad + font * 2.0f, font * 3.4f + 2 * pad);
  const ImVec2 p(lo.x + pad, hi.y - size.y - pad);
  dl->AddRectFilled(p, ImVec2(p.x + size.x, p.y + size.y), bg, 6.0f);
  dl->AddText(ImVec2(p.x + pad, p.y + pad), fg, caption);
  const float bx = p.x + pad + font, by = p.y + pad + font * 1.3f;
  const int steps = 64;
  for (int i = 0; i < steps; ++i) {
    const double v = scale.lo + (scale.hi - scale.lo) * (i + 0.5) / steps;
    dl->AddRectFilled(ImVec2(bx + bar_w * i / steps, by), ImVec2(bx + bar_w * (i + 1) / steps + 0.5f, by + bar_h),
                      scale.ColorOf(v));
  }
  dl->AddRect(ImVec2(bx, by), ImVec2(bx + bar_w, by + bar_h), fg);
  auto tick = [&](double v) {
    const float x = bx + static_cast<float>((v - scale.lo) / (scale.hi - scale.lo)) * bar_w;
    dl->AddLine(ImVec2(x, by + bar_h), ImVec2(x, by + bar_h + 4), fg, 1.5f);
    const std::string s = Format(v);
    const ImVec2 ts = ImGui::CalcTextSize(s.c_str());
    dl->AddText(ImVec2(x - ts.x * 0.5f, by + bar_h + 4), fg, s.c_str());
  };
  tick(scale.lo);
  tick(scale.hi);
  if (scale.diverging || (scale.lo < 0 && scale.hi > 0)) tick(0.0);
}

}  // namespace

void SceneView::Show(ViewContext& ctx) {
  Workspace& ws = ctx.ws;
  const gw::GridWorld& world = ws.world();
  ImGuiIO& io = ImGui::GetIO();
  const ImVec2 pos = ImGui::GetCursorScreenPos();
  ImVec2 size = ImGui::GetContentRegionAvail();
  size.x = std::max(size.x, 50.0f);
  size.y = std::max(size.y, 50.0f);
  Camera2D& camera = ws.camera();
  camera.viewport = {pos.x, pos.y, size.x, size.y};
  const float font = ImGui::GetFontSize();
  if (ws.TakeFitRequest() || !fitted_) {
    // leave room for the caption above the world and the legend below it
    const float side = font * 0.8f;
    camera.FitWithMargins({0, 0}, {static_cast<float>(world.width), static_cast<float>(world.height)}, side,
                          font * 2.2f, side, font * 4.6f);
    fitted_ = true;
  }

  ImGui::InvisibleButton("scene", size,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  const bool hovered = ImGui::IsItemHovered();
  const bool active = ImGui::IsItemActive();
  const Vec2 mouse_world = camera.ScreenToWorld({io.MousePos.x, io.MousePos.y});
  const gw::Cell cell{static_cast<int>(std::floor(mouse_world.x)), static_cast<int>(std::floor(mouse_world.y))};
  const gw::Cell clamped{std::clamp(cell.x, 0, world.width - 1), std::clamp(cell.y, 0, world.height - 1)};
  ws.SetHovered(hovered && world.Contains(cell) ? std::optional<gw::Cell>(cell) : std::nullopt);

  // pan and zoom
  const bool pan_drag = active && (ImGui::IsMouseDragging(ImGuiMouseButton_Right, 0.0f) ||
                                   ImGui::IsMouseDragging(ImGuiMouseButton_Middle, 0.0f) ||
                                   (ws.tool() == Tool::kPan && ImGui::IsMouseDragging(ImGuiMouseButton_Left, 0.0f)));
  if (pan_drag) camera.Pan(io.MouseDelta.x, io.MouseDelta.y);
  if (hovered && io.MouseWheel != 0.0f) camera.ZoomAt({io.MousePos.x, io.MousePos.y}, std::pow(1.2f, io.MouseWheel));

  // tools: left button only
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left) && world.Contains(cell) && ws.tool() != Tool::kPan) {
    left_down_ = true;
    ws.PointerDown(cell);
  } else if (left_down_ && ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    ws.PointerDrag(clamped);
  }
  if (left_down_ && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    left_down_ = false;
    ws.PointerUp(clamped);
  }

  // draw
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 hi(pos.x + size.x, pos.y + size.y);
  dl->PushClipRect(pos, hi, true);
  // no background fill: the frame's clear colour shows through (llvmpipe pays for every pixel filled)
  ctx.renderer.Draw(ws.fill_layer(), camera, dl);
  if (ws.overlays().arrows) {
    const int stride = std::max(1, static_cast<int>(std::ceil(26.0f / camera.pixels_per_unit)));
    ctx.renderer.Draw(ws.arrows_layer(stride), camera, dl);
  }
  ctx.renderer.Draw(ws.DynamicLayer(), camera, dl);

  // caption
  std::string caption = world.name + "  ·  " + std::to_string(world.width) + "×" + std::to_string(world.height);
  switch (ws.overlays().fill) {
    case CellFill::kTerrain: caption += "  ·  terrain"; break;
    case CellFill::kReward: caption += "  ·  reward under " + ws.WeightsSource(); break;
    case CellFill::kValue: caption += "  ·  value under " + ws.WeightsSource(); break;
  }
  if (ws.overlays().arrows) caption += " + greedy policy";
  if (ws.PlanPending() && (ws.overlays().fill == CellFill::kValue || ws.overlays().arrows)) caption += "  (planning…)";
  const ImVec2 cs = ImGui::CalcTextSize(caption.c_str());
  const ImU32 caption_bg = ImGui::GetColorU32(ImGuiCol_WindowBg, 0.85f);
  dl->AddRectFilled(ImVec2(pos.x + 6, pos.y + 4), ImVec2(pos.x + 14 + cs.x, pos.y + 8 + cs.y), caption_bg, 4.0f);
  dl->AddText(ImVec2(pos.x + 10, pos.y + 6), ImGui::GetColorU32(ImGuiCol_Text), caption.c_str());
  DrawLegend(ctx, pos, hi);
  dl->PopClipRect();
}

void Tooltip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

}  // namespace apprentice::gui
