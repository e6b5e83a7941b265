#include "gui/render/draw_list_renderer.h"

#include <imgui.h>

#include <algorithm>
#include <vector>

#include "gui/platform/gl.h"
#include "gui/render/layer_cache.h"

namespace apprentice::gui {

namespace {
ImVec2 ToIm(Vec2 v) { return ImVec2(v.x, v.y); }
}  // namespace

DrawListRenderer::~DrawListRenderer() {
  if (gl_textures_) ReleaseLayerTextures(this);
  for (Slot& s : slots_)
    if (s.texture) glDeleteTextures(1, &s.texture);
}

uint32_t DrawListRenderer::TextureFor(const engine::CellField& field) {
  if (next_slot_ >= slots_.size()) slots_.emplace_back();
  Slot& slot = slots_[next_slot_++];
  const bool same = slot.texture && slot.width == field.width && slot.height == field.height &&
                    field.version != 0 && slot.version == field.version;
  if (same) return slot.texture;
  if (!slot.texture) glGenTextures(1, &slot.texture);
  GLint previous = 0;
  glGetIntegerv(GL_TEXTURE_BINDING_2D, &previous);
  glBindTexture(GL_TEXTURE_2D, slot.texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  // 0xAABBGGRR little-endian is the byte sequence R, G, B, A
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, field.width, field.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
               field.colors.data());
  glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(previous));
  slot.width = field.width;
  slot.height = field.height;
  slot.version = field.version;
  ++uploads_;
  return slot.texture;
}

void DrawListRenderer::Draw(const engine::DrawList& list, const Camera2D& camera, ImDrawList* out) {
  const float ppu = camera.pixels_per_unit;
  for (const engine::CellField& f : list.fields) {
    if (!gl_textures_ || f.width <= 0 || f.height <= 0 || f.colors.size() != static_cast<size_t>(f.width) * f.height)
      continue;
    const uint32_t tex = TextureFor(f);
    const Vec2 top_left = camera.WorldToScreen({f.origin.x, f.origin.y + f.height});
    const Vec2 bottom_right = camera.WorldToScreen({f.origin.x + f.width, f.origin.y});
    out->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(tex)), ToIm(top_left),
                  ToIm(bottom_right), ImVec2(0, 1), ImVec2(1, 0));
  }
  std::vector<ImVec2> points;
  for (const engine::Polygon& p : list.polygons) {
    points.clear();
    for (Vec2 v : p.points) points.push_back(ToIm(camera.WorldToScreen(v)));
    if (points.size() < 3) continue;
    // ImGui's anti-aliased fill wants clockwise order on the screen (positive area, y down)
    float area = 0.0f;
    for (size_t i = 0; i < points.size(); ++i) {
      const ImVec2& a = points[i];
      const ImVec2& b = points[(i + 1) % points.size()];
      area += a.x * b.y - b.x * a.y;
    }
    if (area < 0.0f) std::reverse(points.begin(), points.end());
    if (p.fill >> 24) {
      const ImDrawListFlags flags = out->Flags;
      if (!p.antialiased) out->Flags &= ~ImDrawListFlags_AntiAliasedFill;
      out->AddConvexPolyFilled(points.data(), static_cast<int>(points.size()), p.fill);
      out->Flags = flags;
    }
    if (p.outline_width > 0 && (p.outline >> 24))
      out->AddPolyline(points.data(), static_cast<int>(points.size()), p.outline, ImDrawFlags_Closed,
                       p.outline_width);
  }
  for (const engine::Disc& d : list.discs) {
    const ImVec2 c = ToIm(camera.WorldToScreen(d.center));
    const float r = d.radius * ppu;
    if (r < 0.5f) continue;
    out->AddCircleFilled(c, r, d.fill);
    if (d.outline_width > 0 && (d.outline >> 24)) out->AddCircle(c, r, d.outline, 0, d.outline_width);
  }
  for (const engine::Segment& s : list.segments)
    out->AddLine(ToIm(camera.WorldToScreen(s.a)), ToIm(camera.WorldToScreen(s.b)), s.color, s.width);
  for (const engine::Polyline& l : list.polylines) {
    points.clear();
    for (Vec2 v : l.points) points.push_back(ToIm(camera.WorldToScreen(v)));
    if (points.size() < 2) continue;
    out->AddPolyline(points.data(), static_cast<int>(points.size()), l.color,
                     l.closed ? ImDrawFlags_Closed : ImDrawFlags_None, l.width);
  }
  ImFont* font = ImGui::GetFont();
  const float base = ImGui::GetFontSize();
  for (const engine::Text& t : list.texts) {
    if (t.min_pixels_per_unit > 0 && ppu < t.min_pixels_per_unit) continue;
    const float size = base * t.size;
    ImVec2 pos = ToIm(camera.WorldToScreen(t.anchor));
    if (t.centered) {
      const ImVec2 extent = font->CalcTextSizeA(size, 1e9f, 0.0f, t.text.c_str());
      pos.x -= extent.x * 0.5f;
      pos.y -= extent.y * 0.5f;
    }
    pos.x = static_cast<float>(static_cast<int>(pos.x + 0.5f));
    pos.y = static_cast<float>(static_cast<int>(pos.y + 0.5f));
    out->AddText(font, size, pos, t.color, t.text.c_str());
  }
}

}  // namespace apprentice::gui
