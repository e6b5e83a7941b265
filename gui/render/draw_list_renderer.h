#pragma once
// The one place where an engine DrawList becomes pixels (STYLE.md §1): primitives go to an
// ImDrawList through the camera, cell fields become nearest-filtered GL textures (one quad each,
// re-uploaded only when their version changes).

#include <cstdint>
#include <vector>

#include "engine/draw_list.h"
#include "gui/render/camera.h"

struct ImDrawList;

namespace apprentice::gui {

/// Renders DrawLists into ImDrawLists. Owns GL textures: UI thread only, with the GL context
/// current; destroy it before the context.
class DrawListRenderer {
 public:
  /// `gl_textures` false: cell fields are skipped (no GL context needed; null-backend smoke tests).
  explicit DrawListRenderer(bool gl_textures = true) : gl_textures_(gl_textures) {}
  ~DrawListRenderer();
  DrawListRenderer(const DrawListRenderer&) = delete;
  DrawListRenderer& operator=(const DrawListRenderer&) = delete;

  /// Call once per frame before the first Draw (texture slots are handed out in draw order).
  void BeginFrame() { next_slot_ = 0; }
  /// Appends `list` to `out` as seen through `camera`.
  void Draw(const engine::DrawList& list, const Camera2D& camera, ImDrawList* out);
  /// Number of texture uploads so far (tests and the benchmark read it).
  int64_t Uploads() const { return uploads_; }

 private:
  struct Slot {
    uint32_t texture = 0;
    int width = 0;
    int height = 0;
    uint64_t version = 0;
  };
  uint32_t TextureFor(const engine::CellField& field);

  bool gl_textures_ = true;
  std::vector<Slot> slots_;
  size_t next_slot_ = 0;
  int64_t uploads_ = 0;
};

}  // namespace apprentice::gui
