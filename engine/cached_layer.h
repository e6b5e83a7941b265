#pragma once
// Layers of a scene that change rarely (a parking lot's ground, obstacles and lanes), which a host
// may keep as textures: the texture cache (docs/architecture.md). The engine and the tasks know
// no GL; the GUI draws each layer once into a texture at the camera's zoom (gui/render/layer_cache.h)
// and shows that texture, one quad a frame, until the layer's version or the view changes.

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/draw_list.h"

namespace apprentice::engine {

/// One cached layer: `list` is shared and never modified once handed out (a new version comes
/// with a new list), so a host may keep it and the texture drawn from it.
struct CachedLayer {
  uint64_t version = 0;
  std::shared_ptr<const DrawList> list;
};

/// What a scene (a tasks::Task) offers a host that caches layers, besides its Draw.
class CachedScene {
 public:
  virtual ~CachedScene() = default;
  /// What Draw draws, less the layers put in `cached` (bottom first), which the host paints under
  /// `out`. Draw itself still draws everything, for hosts that do not cache.
  virtual void DrawWithCache(std::vector<CachedLayer>* cached, DrawList* out) = 0;
};

}  // namespace apprentice::engine
