#pragma once
// The texture cache (docs/architecture.md): a scene's rarely-changing layers
// (engine/cached_layer.h) drawn once into a GL texture through DrawListRenderer, then shown as one
// quad a frame. A texture is drawn again only when its layer's list or version, the zoom, the
// camera's sub-pixel offset or the visible part of the layer changes, so it shows the pixels a
// direct drawing would (colour is kept premultiplied and blended accordingly). Textures unused for
// a few frames are given back. UI thread only, with the GL context current.

#include <cstddef>
#include <cstdint>

#include "engine/cached_layer.h"
#include "gui/render/camera.h"
#include "gui/render/draw_list_renderer.h"

struct ImDrawList;

namespace apprentice::gui {

/// Appends `layer` to `out` as seen through `camera`: from its texture, drawn now if it is not
/// cached yet. Without a GL renderer (the null backend of smoke tests), or when the layer would
/// need a texture over 4096 pixels a side, it is drawn directly through `renderer`.
void DrawCachedLayer(DrawListRenderer& renderer, const engine::CachedLayer& layer, const Camera2D& camera,
                     ImDrawList* out);

/// How many times a cached layer was drawn into a texture in this process (report.json's
/// renderer.layer_renders: a rebuild count tests compare).
int64_t LayerRenders();
/// The cached layers' textures held now, over all renderers.
size_t CachedLayerTextures();

/// Gives back the textures cached for `renderer` (its destructor calls this; GL context current).
void ReleaseLayerTextures(const DrawListRenderer* renderer);

}  // namespace apprentice::gui
