// The scene view: the world drawn through the camera, pan (right/middle drag, or the pan tool),
// zoom (wheel, around the cursor), tool input, a legend and a caption.

#include <imgui.h>
#include <imgui_internal.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>

#include "gui/learning.h"
#include "gui/platform/keys.h"
#include "gui/render/layer_cache.h"
#include "gui/task_views.h"
#include "gui/views/imitation_views.h"
#include "gui/views/learning_plots.h"
#include "gui/views/view.h"

namespace apprentice::gui {

namespace {

// Teach mode: a banner under the caption saying what the selected iteration did, in large text
// (App::LoadFonts' second font when there is one, else the UI font scaled), its lines wrapped at
// spaces to the scene's width, so large text or a narrow scene never cuts a word off
struct BannerText {
  std::vector<std::string> lines;
  float size = 0.0f, line = 0.0f, pad = 0.0f, width = 0.0f;  // font pixels, line pitch, padding, widest line
  bool large = false;  // in the large font (else the UI's, where the large one would take over four lines)
};

BannerText LayOutTeachBanner(const Learning& L, float scene_width, bool allow_large = true) {
  BannerText b;
  if (!L.teach()) return b;
  std::string text = L.TeachCaption();
  if (text.empty()) text = "Teach mode: press Next step (L) to run one iteration";
  ImFontAtlas* atlas = ImGui::GetIO().Fonts;
  const bool large = allow_large && atlas->Fonts.Size > 1 && atlas->Fonts[1]->IsLoaded();
  b.large = large;
  b.pad = ImGui::GetFontSize() * 0.5f;
  if (large) ImGui::PushFont(atlas->Fonts[1]);
  b.size = large ? ImGui::GetFontSize() : std::round(ImGui::GetFontSize() * (allow_large ? 1.3f : 1.0f));
  b.line = std::round(b.size * 1.2f);
  const float max_w = std::max(b.size * 4.0f, scene_width - 4 * b.pad);
  const auto width = [&](const std::string& t) { return PlotText(nullptr, ImVec2(0, 0), 0, t, b.size); };
  for (size_t a = 0; a <= text.size();) {  // the plots' markup (μ_E, μ̄), one call per line
    const size_t e = std::min(text.find('\n', a), text.size());
    std::string line;
    for (size_t w = a; w < e;) {
      const size_t sp = std::min(text.find(' ', w), e);
      const std::string word = text.substr(w, sp - w);
      const std::string candidate = line.empty() ? word : line + " " + word;
      if (!line.empty() && width(candidate) > max_w) b.lines.push_back(line), line = word;
      else line = candidate;
      w = sp + 1;
    }
    b.lines.push_back(line);
    a = e + 1;
  }
  for (const std::string& l : b.lines) b.width = std::max(b.width, width(l));
  if (large) ImGui::PopFont();
  // large text in a narrow scene: the UI's font, so the banner leaves the world room
  if (allow_large && b.lines.size() > 4) return LayOutTeachBanner(L, scene_width, false);
  return b;
}

// Draws the banner at `top`; returns false when a line (one word wider than the scene) was cut
bool DrawTeachBanner(const BannerText& b, const ImVec2& lo, const ImVec2& hi, float top, ScreenRect* rect) {
  *rect = {};
  if (b.lines.empty()) return true;
  ImDrawList* dl = ImGui::GetWindowDrawList();
  ImFontAtlas* atlas = ImGui::GetIO().Fonts;
  const bool large = b.large;
  if (large) ImGui::PushFont(atlas->Fonts[1]);
  const float pad = b.pad;
  const float bw = std::min(b.width + 2 * pad, hi.x - lo.x - 2 * pad);
  const ImVec2 p0(lo.x + std::max(pad, (hi.x - lo.x - bw) * 0.5f), top);
  const ImVec2 p1(p0.x + bw, top + b.line * static_cast<float>(b.lines.size()) + pad);
  *rect = {p0.x, p0.y, p1.x - p0.x, p1.y - p0.y};
  dl->AddRectFilled(p0, p1, IM_COL32(15, 20, 35, 205), 6.0f);
  dl->PushClipRect(p0, p1, true);
  for (size_t j = 0; j < b.lines.size(); ++j)
    PlotText(dl, ImVec2(p0.x + pad, p0.y + pad * 0.5f + b.line * static_cast<float>(j)), IM_COL32(255, 255, 255, 255),
             b.lines[j], b.size);
  dl->PopClipRect();
  if (large) ImGui::PopFont();
  return b.width + 2 * pad <= bw + 0.5f;
}

// The keys a task session gets this frame (Task::Keys): none while a text field or a popup
// has the keyboard; Esc closes the shortcut overlay when it is shown (App::HandleShortcuts)
KeyInput TaskKeys(bool help_shown) {
  KeyInput k;
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput || ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel)) return k;
  k.shift = io.KeyShift;
  k.ctrl = io.KeyCtrl;
  if (k.ctrl) return k;  // Ctrl+… is the workbench's
  k.up = ImGui::IsKeyDown(keys::kUp) || ImGui::IsKeyDown('W');
  k.down = ImGui::IsKeyDown(keys::kDown) || ImGui::IsKeyDown('S');
  k.left = ImGui::IsKeyDown(keys::kLeft) || ImGui::IsKeyDown('A');
  k.right = ImGui::IsKeyDown(keys::kRight) || ImGui::IsKeyDown('D');
  static const int kOthers[] = {keys::kEnter, keys::kKeypadEnter, keys::kEscape, keys::kBackspace, keys::kDelete,
                                keys::kSpace, keys::kTab, keys::kUp, keys::kDown, keys::kLeft, keys::kRight};
  for (int key = 'A'; key <= 'Z'; ++key)
    if (key != 'L' && key != 'K' && ImGui::IsKeyPressed(key, true)) k.pressed.push_back(key);
  for (int key = '1'; key <= '9'; ++key)
    if (ImGui::IsKeyPressed(key, true)) k.pressed.push_back(key);
  for (int key : kOthers)
    if (ImGui::IsKeyPressed(key, true) && !(help_shown && key == keys::kEscape)) k.pressed.push_back(key);
  return k;
}

// A task's legend laid out in rows that fit the scene's width (one row, more when one is too narrow)
struct LegendLayout {
  std::vector<std::vector<size_t>> rows;
  float width = 0.0f, height = 0.0f;  // the box, pixels
};

LegendLayout LayOutLegend(const std::vector<LegendEntry>& entries, float scene_width) {
  LegendLayout out;
  if (entries.empty()) return out;
  const float font = ImGui::GetFontSize(), pad = font * 0.5f, swatch = font * 1.2f;
  out.rows.resize(1);
  std::vector<float> widths(1, pad);
  const float max_w = scene_width - 2 * pad;
  for (size_t i = 0; i < entries.size(); ++i) {
    const float w = swatch + pad * 0.6f + ImGui::CalcTextSize(entries[i].label.c_str()).x + pad * 1.2f;
    if (!out.rows.back().empty() && widths.back() + w > max_w) out.rows.emplace_back(), widths.push_back(pad);
    out.rows.back().push_back(i);
    widths.back() += w;
  }
  out.width = *std::max_element(widths.begin(), widths.end());
  out.height = font * 1.3f * static_cast<float>(out.rows.size()) + pad;
  return out;
}

// The legend at the scene's bottom left; returns its box (min, max), or an empty box
std::pair<ImVec2, ImVec2> DrawTaskLegend(const std::vector<LegendEntry>& entries, const ImVec2& lo, const ImVec2& hi) {
  if (entries.empty()) return {hi, hi};
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const float font = ImGui::GetFontSize(), pad = font * 0.5f, swatch = font * 1.2f;
  const ImU32 bg = IM_COL32(255, 255, 255, 235), fg = IM_COL32(20, 20, 20, 255), outline = IM_COL32(20, 20, 20, 220);
  const LegendLayout layout = LayOutLegend(entries, hi.x - lo.x);
  const std::vector<std::vector<size_t>>& rows = layout.rows;
  const float line = font * 1.3f;
  const float box_w = layout.width;
  const float box_h = layout.height;
  const ImVec2 p(lo.x + pad, hi.y - box_h - pad * 0.5f);
  dl->AddRectFilled(p, ImVec2(p.x + box_w, p.y + box_h), bg, 6.0f);
  for (size_t r = 0; r < rows.size(); ++r) {
    float x = p.x + pad;
    const float y = p.y + pad * 0.5f + line * static_cast<float>(r) + (line - font) * 0.5f, cy = y + font * 0.5f;
    for (size_t i : rows[r]) {
      const LegendEntry& e = entries[i];
      if (e.dot) {
        dl->AddCircleFilled(ImVec2(x + swatch * 0.5f, cy), font * 0.38f, outline);
        dl->AddCircleFilled(ImVec2(x + swatch * 0.5f, cy), font * 0.3f, e.color);
      } else {
        dl->AddLine(ImVec2(x, cy), ImVec2(x + swatch, cy), outline, 6.0f);
        dl->AddLine(ImVec2(x, cy), ImVec2(x + swatch, cy), e.color, 3.5f);
      }
      x += swatch + pad * 0.6f;
      dl->AddText(ImVec2(x, y), fg, e.label.c_str());
      x += ImGui::CalcTextSize(e.label.c_str()).x + pad * 1.2f;
    }
  }
  return {p, ImVec2(p.x + box_w, p.y + box_h)};
}

}  // namespace

SceneView::Canvas SceneView::BeginCanvas(ViewContext& ctx, Vec2 lo, Vec2 hi, float bottom, bool left_pans, float top_extra) {
  Workspace& ws = ctx.ws;
  ImGuiIO& io = ImGui::GetIO();
  Canvas c;
  const ImVec2 pos = ImGui::GetCursorScreenPos();
  ImVec2 size = ImGui::GetContentRegionAvail();
  size.x = std::max(size.x, 50.0f);
  size.y = std::max(size.y, 50.0f);
  c.pos = {pos.x, pos.y};
  c.hi = {pos.x + size.x, pos.y + size.y};
  Camera2D& camera = ws.camera();
  camera.viewport = {pos.x, pos.y, size.x, size.y};
  const float font = ImGui::GetFontSize();
  const bool teach = ws.learning().teach();
  if (ws.TakeFitRequest() || !fitted_ || teach != fitted_teach_ || top_extra != fitted_top_extra_ || bottom != fitted_bottom_ ||
      font != fitted_font_) {
    // leave room for the caption above the world and the legend below it, and in Teach mode for
    // the banner under the caption (two lines of 1.3× text)
    const float side = font * 0.8f;
    // (two lines; a banner wrapped to more adds them to top_extra)
    const float banner = teach ? std::round(std::round(font * 1.3f) * 1.2f) * 2.0f + font * 0.5f + 6.0f : 0.0f;
    camera.FitWithMargins(lo, hi, side, font * 2.2f + banner + top_extra, side, bottom);
    fitted_ = true;
    fitted_top_extra_ = top_extra;
    fitted_bottom_ = bottom;
    fitted_teach_ = teach;
    fitted_font_ = font;
  }
  ImGui::InvisibleButton("scene", size,
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight |
                             ImGuiButtonFlags_MouseButtonMiddle);
  c.hovered = ImGui::IsItemHovered();
  const bool active = ImGui::IsItemActive();
  c.mouse_world = camera.ScreenToWorld({io.MousePos.x, io.MousePos.y});
  // pan (right or middle drag, or left with the pan tool) and zoom around the cursor
  const bool pan_drag = active && (ImGui::IsMouseDragging(ImGuiMouseButton_Right, 0.0f) ||
                                   ImGui::IsMouseDragging(ImGuiMouseButton_Middle, 0.0f) ||
                                   (left_pans && ImGui::IsMouseDragging(ImGuiMouseButton_Left, 0.0f)));
  if (pan_drag) camera.Pan(io.MouseDelta.x, io.MouseDelta.y);
  if (c.hovered && io.MouseWheel != 0.0f) camera.ZoomAt({io.MousePos.x, io.MousePos.y}, std::pow(1.2f, io.MouseWheel));
  return c;
}

void SceneView::ShowTask(ViewContext& ctx, Task& task) {
  problems_.clear();
  // Large text in a small scene (2× on a 1024×768 projector): the scene's caption, banner and legend
  // grow with the text size only as far as 1/24 of the scene's height, never below the 1× size, so
  // the world keeps most of the scene (the side panel and the plots keep the full size)
  ImGui::SetWindowFontScale(1.0f);
  const float ui_font = ImGui::GetFontSize();
  const float one_x = ui_font / std::max(0.5f, ctx.settings.font_scale);
  const float scene_font = std::max(one_x, std::min(ui_font, std::round(ImGui::GetContentRegionAvail().y / 24.0f)));
  ImGui::SetWindowFontScale(scene_font / ui_font);
  geometry_ = {};
  geometry_.font = ImGui::GetFontSize();
  Workspace& ws = ctx.ws;
  ImGuiIO& io = ImGui::GetIO();
  const auto [lo, hi_world] = task.Bounds();
  const tasks::SceneOptions options = task.Scene();
  // a mixture learner's stop: the note saying which of its policies the scene shows, under the
  // caption, wrapped to the scene's width (the world is fitted below it)
  const std::string note = ws.learning().scene_follows() ? ws.learning().SceneNote() : std::string();
  const float note_wrap = std::max(100.0f, ImGui::GetContentRegionAvail().x - 24.0f);
  const float note_h = note.empty() ? 0.0f : ImGui::CalcTextSize(note.c_str(), nullptr, false, note_wrap).y + 8.0f;
  const BannerText banner = LayOutTeachBanner(ws.learning(), ImGui::GetContentRegionAvail().x);
  const std::string caption = task.Caption();
  const float caption_wrap = std::max(100.0f, ImGui::GetContentRegionAvail().x - 24.0f);
  const float caption_extra = ImGui::CalcTextSize(caption.c_str(), nullptr, false, caption_wrap).y - ImGui::GetFontSize();
  const float banner_extra = banner.lines.size() > 2 ? banner.line * static_cast<float>(banner.lines.size() - 2) : 0.0f;
  // the bottom margin leaves room for the legend's rows under the world (more than the task's
  // lines when a narrow scene wraps it)
  const Learning& L = ws.learning();
  // an imitation run: the states it visited and its environment now, drawn over the task's world; it learns
  // a policy, not the task's weights, so no learned path (nor its legend entries, which would
  // cover the world and reuse colours the actors have)
  const std::shared_ptr<const imitation::LiveFrame> live = L.run() && !L.stale() ? LiveOf(L.run()) : nullptr;
  ImitationSceneInput imitation_in{live.get(), &ws.person()};
  const bool imitating = live != nullptr;
  // the who-is-in-control badge sits at the caption's right; where the two do not fit on one row
  // it goes under the caption and the world is fitted below it (never a badge over the caption)
  const float badge_pad = ImGui::GetFontSize() * 0.5f;
  const ImVec2 badge = imitating ? ImitationBadgeSize(*live) : ImVec2(0, 0);
  const float caption_w = ImGui::CalcTextSize(caption.c_str(), nullptr, false, caption_wrap).x;
  const bool badge_below = imitating && 14 + caption_w + badge_pad > ImGui::GetContentRegionAvail().x - badge_pad - badge.x;
  const float badge_room = badge_below ? badge.y + badge_pad * 0.5f : 0.0f;
  // the one scene view's last fit: refit when the legend's rows or the badge's row change
  static int fitted_imitating = 0;
  if (const int state = imitating ? (badge_below ? 2 : 1) : 0; state != fitted_imitating) ws.RequestFit(), fitted_imitating = state;
  const bool learned = !imitating && ws.overlays().learned_path && L.run() &&
                       L.run()->document_version == task.DocumentVersion() && L.SelectedRecord();
  std::vector<LegendEntry> legend = task.Legend(learned);
  if (live)
    for (LegendEntry& e : ImitationLegend(imitation_in)) legend.push_back(std::move(e));
  const float legend_h = LayOutLegend(legend, ImGui::GetContentRegionAvail().x).height;
  const float bottom = std::max(ImGui::GetFontSize() * options.bottom_margin_lines,
                                legend_h > 0 ? legend_h + ImGui::GetFontSize() * 0.5f : 0.0f);
  const Canvas canvas = BeginCanvas(ctx, lo, hi_world, std::round(bottom), options.left_drag_pans, note_h + banner_extra + std::max(0.0f, caption_extra) + badge_room);
  const ImVec2 pos(canvas.pos.x, canvas.pos.y);
  const bool hovered = canvas.hovered;
  const Vec2 mouse_world = canvas.mouse_world;
  Camera2D& camera = ws.camera();
  KeyInput keys = TaskKeys(ctx.settings.show_help);
  if (ws.ImitationActive()) {
    // an imitation run has the keyboard: Space (not repeated while held) takes over or hands
    // back, the task's keys drive the learner's environment instead of the task's own tools
    std::erase(keys.pressed, keys::kSpace);
    if (!keys.ctrl && !ImGui::GetIO().WantTextInput && ImGui::IsKeyPressed(keys::kSpace, false))
      keys.pressed.push_back(keys::kSpace);
    ws.person().Feed(keys);
    keys = KeyInput{};
  }
  task.Hover(hovered ? std::optional<Vec2>(mouse_world) : std::nullopt);
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    left_down_ = true;
    task.PointerDown(mouse_world, keys);
  } else if (left_down_ && ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    task.PointerDrag(mouse_world, keys);
  }
  if (left_down_ && !ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    left_down_ = false;
    task.PointerUp(mouse_world, keys);
  }
  task.Keys(keys, io.DeltaTime);

  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 hi(canvas.hi.x, canvas.hi.y);
  dl->PushClipRect(pos, hi, true);
  scene_list_.Clear();
  layers_.clear();
  if (task.DrawLayers(camera.pixels_per_unit, &layers_)) {
    for (const engine::DrawList* layer : layers_) ctx.renderer.Draw(*layer, camera, dl);
  } else if (auto* cached = dynamic_cast<engine::CachedScene*>(&task)) {  // its static layers from textures
    std::vector<engine::CachedLayer> static_layers;
    cached->DrawWithCache(&static_layers, &scene_list_);
    for (const engine::CachedLayer& layer : static_layers) DrawCachedLayer(ctx.renderer, layer, camera, dl);
  } else {
    task.Draw(&scene_list_);
  }
  if (learned) task.DrawLearned(*L.run(), L.SelectedRecord(), &scene_list_);
  if (!scene_list_.Empty() || layers_.empty()) ctx.renderer.Draw(scene_list_, camera, dl);
  if (live) DrawImitationWorld(imitation_in, camera, ctx.renderer, dl, &imitation_list_);
  // the caption, wrapped to the scene's width (large text, a narrow scene)
  const ImVec2 cs = ImGui::CalcTextSize(caption.c_str(), nullptr, false, caption_wrap);
  dl->AddRectFilled(ImVec2(pos.x + 6, pos.y + 4), ImVec2(pos.x + 14 + cs.x, pos.y + 8 + cs.y),
                    ImGui::GetColorU32(ImGuiCol_WindowBg, 0.85f), 4.0f);
  dl->AddText(ImGui::GetFont(), ImGui::GetFontSize(), ImVec2(pos.x + 10, pos.y + 6), ImGui::GetColorU32(ImGuiCol_Text),
              caption.c_str(), nullptr, caption_wrap);
  float caption_bottom = pos.y + 8 + cs.y;
  if (!note.empty()) {
    const ImVec2 ns = ImGui::CalcTextSize(note.c_str(), nullptr, false, note_wrap);
    const ImVec2 n0(pos.x + 6, caption_bottom + 4);
    dl->AddRectFilled(n0, ImVec2(n0.x + ns.x + 8, n0.y + ns.y + 4), ImGui::GetColorU32(ImGuiCol_WindowBg, 0.85f), 4.0f);
    dl->AddText(ImGui::GetFont(), ImGui::GetFontSize(), ImVec2(n0.x + 4, n0.y + 2), ImGui::GetColorU32(ImGuiCol_Text),
                note.c_str(), nullptr, note_wrap);
    caption_bottom = n0.y + ns.y + 4;
  }
  const auto [legend_lo, legend_hi] = DrawTaskLegend(legend, pos, hi);
  // what a person would find cut off or covered (headless layout checks)
  const Vec2 w0 = camera.WorldToScreen(lo), w1 = camera.WorldToScreen(hi_world);
  const float world_bottom = std::max(w0.y, w1.y), world_left = std::min(w0.x, w1.x), world_right = std::max(w0.x, w1.x);
  if (legend_hi.y > legend_lo.y && legend_lo.y < world_bottom - 1.5f && legend_lo.x < world_right && legend_hi.x > world_left)
    problems_.push_back("the scene's legend covers the world by " + std::to_string(static_cast<int>(world_bottom - legend_lo.y)) + " px");
  if (std::min(world_right - world_left, std::abs(w1.y - w0.y)) < ImGui::GetFontSize() * 3.0f)
    problems_.push_back("the world is squeezed to " + std::to_string(static_cast<int>(world_right - world_left)) + "×" +
                        std::to_string(static_cast<int>(std::abs(w1.y - w0.y))) + " px");
  if (pos.x + 14 + cs.x > hi.x + 1.0f) problems_.push_back("the scene's caption is cut off (a word wider than the scene)");
  if (TaskSceneOverlay overlay = FindTaskSceneOverlay(task.Id())) overlay(ctx, task, canvas.pos, canvas.hi);
  if (!DrawTeachBanner(banner, pos, hi, caption_bottom + 6, &geometry_.banner)) problems_.push_back("Teach's banner is cut off");
  geometry_.scene = {pos.x, pos.y, hi.x - pos.x, hi.y - pos.y};
  geometry_.world = {world_left, std::min(w0.y, w1.y), world_right - world_left, std::abs(w1.y - w0.y)};
  geometry_.caption = {pos.x + 6, pos.y + 4, 8 + cs.x, 4 + cs.y};
  if (legend_hi.y > legend_lo.y) geometry_.legend = {legend_lo.x, legend_lo.y, legend_hi.x - legend_lo.x, legend_hi.y - legend_lo.y};
  if (live) {
    imitation_in.caption_bottom = caption_bottom;
    imitation_in.badge_top = badge_below ? caption_bottom + badge_pad * 0.3f : pos.y + badge_pad * 0.6f;
    DrawImitationOverlay(imitation_in, pos, hi);
  }
  dl->PopClipRect();
  ImGui::SetWindowFontScale(1.0f);
}

void SceneView::Show(ViewContext& ctx) { ShowTask(ctx, ctx.ws.active()); }

void Tooltip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
}

std::string ShortenToWidth(const std::string& text, float width) {
  if (ImGui::CalcTextSize(text.c_str()).x <= width) return text;
  const std::string ellipsis = "…";
  std::string shown = text;
  while (!shown.empty() && ImGui::CalcTextSize((shown + ellipsis).c_str()).x > width) {
    unsigned char last;  // drop one whole UTF-8 character: its continuation bytes, then its lead
    do {
      last = static_cast<unsigned char>(shown.back());
      shown.pop_back();
    } while (!shown.empty() && (last & 0xC0) == 0x80);
  }
  return shown + ellipsis;
}

void Heading(const char* text) {
  ImGui::Spacing();
  ImGui::TextColored(ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive), "%s", text);
  ImGui::Separator();
}

}  // namespace apprentice::gui
