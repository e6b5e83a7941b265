#include "gui/render/layer_cache.h"

#include <imgui.h>
#include <imgui_impl_opengl3.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include "gui/platform/gl.h"

namespace apprentice::gui {

namespace {

// A box on the screen, pixels; empty while lo > hi.
struct PixelBox {
  float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f;
  void Add(Vec2 p, float pad) {
    x0 = std::min(x0, p.x - pad), y0 = std::min(y0, p.y - pad);
    x1 = std::max(x1, p.x + pad), y1 = std::max(y1, p.y + pad);
  }
};

// What `list` covers on the screen through `camera`: every shape widened by its line width (ImGui
// stretches a polyline's corner normals, hence the generous margin), and every label shown at this
// zoom as DrawListRenderer places it.
PixelBox ScreenBounds(const engine::DrawList& list, const Camera2D& camera) {
  PixelBox b;
  const float ppu = camera.pixels_per_unit;
  const auto pad = [](float width) { return 2.0f + 2.0f * width; };
  for (const engine::CellField& f : list.fields) {
    b.Add(camera.WorldToScreen(f.origin), 1.0f);
    b.Add(camera.WorldToScreen({f.origin.x + f.width, f.origin.y + f.height}), 1.0f);
  }
  for (const engine::Polygon& p : list.polygons)
    for (Vec2 v : p.points) b.Add(camera.WorldToScreen(v), pad(p.outline_width));
  for (const engine::Disc& d : list.discs) b.Add(camera.WorldToScreen(d.center), d.radius * ppu + pad(d.outline_width));
  for (const engine::Segment& s : list.segments) {
    b.Add(camera.WorldToScreen(s.a), pad(s.width));
    b.Add(camera.WorldToScreen(s.b), pad(s.width));
  }
  for (const engine::Polyline& l : list.polylines)
    for (Vec2 v : l.points) b.Add(camera.WorldToScreen(v), pad(l.width));
  ImFont* font = ImGui::GetFont();
  for (const engine::Text& t : list.texts) {
    if (t.min_pixels_per_unit > 0 && ppu < t.min_pixels_per_unit) continue;
    const ImVec2 extent = font->CalcTextSizeA(ImGui::GetFontSize() * t.size, 1e9f, 0.0f, t.text.c_str());
    Vec2 pos = camera.WorldToScreen(t.anchor);
    if (t.centered) pos.x -= extent.x * 0.5f, pos.y -= extent.y * 0.5f;
    b.Add(pos, 2.0f);
    b.Add({pos.x + extent.x, pos.y + extent.y}, 2.0f);
  }
  return b;
}

// One cached layer's texture at one zoom, sub-pixel offset and visible box.
struct LayerTexture {
  const DrawListRenderer* renderer = nullptr;
  // the list drawn: held, so that no other list can take its address while the texture is kept
  std::shared_ptr<const engine::DrawList> list;
  uint64_t version = 0;
  float pixels_per_unit = 0;
  float offset_x = 0, offset_y = 0;  // the texture's top-left corner less the world origin's pixel
  int width = 0, height = 0;
  GLuint texture = 0, framebuffer = 0;
  int used = -1;  // the ImGui frame it was last shown in
};

struct Cache {
  std::vector<LayerTexture> layers;
  int swept = -1;  // the ImGui frame old textures were last given back in
  int64_t renders = 0;
};

Cache& TheCache() {
  static Cache cache;
  return cache;
}

void Free(LayerTexture& t) {
  if (t.framebuffer) glDeleteFramebuffers(1, &t.framebuffer);
  if (t.texture) glDeleteTextures(1, &t.texture);
  t.framebuffer = t.texture = 0;
}

// The texture holds premultiplied colour (ImGui's blending into a transparent target): it goes
// over the scene with ONE, ONE_MINUS_SRC_ALPHA, which gives what drawing directly gives.
void PremultipliedBlend(const ImDrawList*, const ImDrawCmd*) {
  glBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
}

constexpr int kMaxSide = 4096;          // a texture's side; a larger layer is drawn directly
constexpr int kKeepFrames = 3;          // a texture unused this many frames is given back
constexpr float kSamePhase = 1.0f / 64;  // sub-pixel offsets closer than this share a texture

// Draws `list` through `camera` (already shifted to the texture's corner) into t's texture.
void Render(DrawListRenderer& renderer, const engine::DrawList& list, const Camera2D& camera, ImDrawListFlags flags,
            LayerTexture* t) {
  // the same primitives as a direct drawing, into an ImDrawList of their own
  ImDrawList dl(ImGui::GetDrawListSharedData());
  dl._ResetForNewFrame();
  dl.Flags = flags;
  dl.PushTextureID(ImGui::GetIO().Fonts->TexID);
  dl.PushClipRect(ImVec2(0, 0), ImVec2(static_cast<float>(t->width), static_cast<float>(t->height)));
  renderer.Draw(list, camera, &dl);
  dl.PopClipRect();
  dl.PopTextureID();
  ImDrawList* lists[] = {&dl};
  ImDrawData data;
  data.Valid = true;
  data.CmdLists = lists;
  data.CmdListsCount = 1;
  data.TotalVtxCount = dl.VtxBuffer.Size;
  data.TotalIdxCount = dl.IdxBuffer.Size;
  data.DisplayPos = ImVec2(0, 0);
  data.DisplaySize = ImVec2(static_cast<float>(t->width), static_cast<float>(t->height));
  data.FramebufferScale = ImVec2(1, 1);

  GLint previous_fbo = 0, previous_texture = 0, viewport[4];
  GLfloat clear[4];
  glGetIntegerv(GL_FRAMEBUFFER_BINDING, &previous_fbo);
  glGetIntegerv(GL_TEXTURE_BINDING_2D, &previous_texture);
  glGetIntegerv(GL_VIEWPORT, viewport);
  glGetFloatv(GL_COLOR_CLEAR_VALUE, clear);
  if (!t->texture) {
    glGenTextures(1, &t->texture);
    glBindTexture(GL_TEXTURE_2D, t->texture);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, t->width, t->height, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
    glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(previous_texture));
  }
  if (!t->framebuffer) {
    glGenFramebuffers(1, &t->framebuffer);
    glBindFramebuffer(GL_FRAMEBUFFER, t->framebuffer);
    glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t->texture, 0);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, t->framebuffer);
  glViewport(0, 0, t->width, t->height);
  glClearColor(0, 0, 0, 0);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(&data);  // restores the GL state it changes, except the framebuffer
  glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(previous_fbo));
  glViewport(viewport[0], viewport[1], viewport[2], viewport[3]);
  glClearColor(clear[0], clear[1], clear[2], clear[3]);
  ++TheCache().renders;
}

}  // namespace

void DrawCachedLayer(DrawListRenderer& renderer, const engine::CachedLayer& layer, const Camera2D& camera, ImDrawList* out) {
  if (!layer.list) return;
  const char* backend = ImGui::GetIO().BackendRendererName;
  if (!backend || std::strcmp(backend, "imgui_impl_opengl3") != 0) return renderer.Draw(*layer.list, camera, out);
  Cache& cache = TheCache();
  const int frame = ImGui::GetFrameCount();
  if (cache.swept != frame) {
    cache.swept = frame;
    std::erase_if(cache.layers, [&](LayerTexture& t) {
      if (frame - t.used <= kKeepFrames) return false;
      Free(t);
      return true;
    });
  }
  const PixelBox b = ScreenBounds(*layer.list, camera);
  const ImVec2 clip_lo = out->GetClipRectMin(), clip_hi = out->GetClipRectMax();
  const float x0 = std::floor(std::max(b.x0, clip_lo.x)), y0 = std::floor(std::max(b.y0, clip_lo.y));
  const float x1 = std::ceil(std::min(b.x1, clip_hi.x)), y1 = std::ceil(std::min(b.y1, clip_hi.y));
  if (x1 <= x0 || y1 <= y0) return;  // nothing of it in sight
  const int w = static_cast<int>(x1 - x0), h = static_cast<int>(y1 - y0);
  if (w > kMaxSide || h > kMaxSide) return renderer.Draw(*layer.list, camera, out);
  // the key besides the list: the texture's box relative to the world origin's pixel, whose
  // fraction is the sub-pixel phase every vertex is drawn at (a pan by whole pixels keeps it)
  const Vec2 origin = camera.WorldToScreen({0, 0});
  const float ox = x0 - origin.x, oy = y0 - origin.y;
  auto it = std::find_if(cache.layers.begin(), cache.layers.end(), [&](const LayerTexture& t) {
    return t.renderer == &renderer && t.list == layer.list && t.version == layer.version &&
           t.pixels_per_unit == camera.pixels_per_unit && t.width == w && t.height == h &&
           std::abs(t.offset_x - ox) < kSamePhase && std::abs(t.offset_y - oy) < kSamePhase;
  });
  if (it == cache.layers.end()) {
    it = cache.layers.insert(cache.layers.end(), LayerTexture{});
    it->renderer = &renderer, it->list = layer.list, it->version = layer.version;
    it->pixels_per_unit = camera.pixels_per_unit, it->offset_x = ox, it->offset_y = oy, it->width = w, it->height = h;
    Camera2D shifted = camera;
    shifted.viewport.x -= x0;
    shifted.viewport.y -= y0;
    Render(renderer, *layer.list, shifted, out->Flags, &*it);
  }
  it->used = frame;
  const ImVec2 lo(std::round(origin.x + it->offset_x), std::round(origin.y + it->offset_y));
  out->AddCallback(PremultipliedBlend, nullptr);
  // the texture's first row is the bottom one (GL), as a cell field's
  out->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(it->texture)), lo,
                ImVec2(lo.x + static_cast<float>(w), lo.y + static_cast<float>(h)), ImVec2(0, 1), ImVec2(1, 0));
  out->AddCallback(ImDrawCallback_ResetRenderState, nullptr);
}

int64_t LayerRenders() { return TheCache().renders; }

size_t CachedLayerTextures() { return TheCache().layers.size(); }

void ReleaseLayerTextures(const DrawListRenderer* renderer) {
  std::erase_if(TheCache().layers, [&](LayerTexture& t) {
    if (t.renderer != renderer) return false;
    Free(t);
    return true;
  });
}

}  // namespace apprentice::gui
