#pragma once
// Abstract 2-D drawing data that tasks and learners hand out and the GUI renders (STYLE.md §1:
// the engine never draws). Coordinates are world units (a task chooses them; the gridworld uses
// one unit per cell, x east, y north). Colours are RGBA8 packed as 0xAABBGGRR, the way Dear ImGui
// packs them, so a renderer passes them through unchanged.

#include <cstdint>
#include <string>
#include <vector>

namespace apprentice::engine {

/// A point in world units.
struct Vec2 {
  float x = 0.0f;
  float y = 0.0f;
};

/// Packs r, g, b, a (0..255 each) as 0xAABBGGRR.
constexpr uint32_t PackRgba(uint32_t r, uint32_t g, uint32_t b, uint32_t a = 255) {
  return (a << 24) | (b << 16) | (g << 8) | r;
}

/// A straight line; `width` is in screen pixels so lines stay visible at every zoom.
struct Segment {
  Vec2 a, b;
  uint32_t color = 0xff000000;
  float width = 1.0f;
};

/// An open or closed chain of segments (width in screen pixels).
struct Polyline {
  std::vector<Vec2> points;
  uint32_t color = 0xff000000;
  float width = 1.0f;
  bool closed = false;
};

/// A convex polygon, filled and/or outlined (outline_width 0: no outline).
struct Polygon {
  std::vector<Vec2> points;  ///< counter-clockwise in world coordinates
  uint32_t fill = 0xffffffff;
  uint32_t outline = 0;
  float outline_width = 0.0f;
  /// Off for the pieces of a triangulated shape: anti-aliased fringes of neighbouring pieces
  /// would show their shared edges as light seams (an outline drawn over the shape hides its
  /// aliased border).
  bool antialiased = true;
};

/// A filled disc; radius in world units, outline in screen pixels.
struct Disc {
  Vec2 center;
  float radius = 0.5f;
  uint32_t fill = 0xffffffff;
  uint32_t outline = 0;
  float outline_width = 0.0f;
};

/// A label anchored at a world point. `size` is a multiple of the UI font size (screen space), so
/// labels stay readable at every zoom; `min_pixels_per_unit` hides it when the view is zoomed out
/// so far that labels would overlap (0: always shown).
struct Text {
  Vec2 anchor;
  std::string text;
  uint32_t color = 0xff000000;
  float size = 1.0f;
  bool centered = true;  ///< centred on the anchor; else the anchor is the top-left corner
  float min_pixels_per_unit = 0.0f;
};

/// A width × height field of coloured unit cells whose lower-left corner is `origin`; cell (i, j)
/// covers [origin.x + i, origin.x + i + 1] × [origin.y + j, origin.y + j + 1] and is
/// colors[i + width·j]. Renderers draw it as one texture, so a 128 × 128 field costs one quad.
/// `version` changes whenever the colours change (renderers cache on it); 0 means "always upload".
struct CellField {
  Vec2 origin;
  int width = 0;
  int height = 0;
  std::vector<uint32_t> colors;
  uint64_t version = 0;
};

/// Everything one layer draws, in painter's order: fields, polygons, discs, segments, polylines,
/// text. Thread contract: a value; a published DrawList is never modified again.
struct DrawList {
  std::vector<CellField> fields;
  std::vector<Polygon> polygons;
  std::vector<Disc> discs;
  std::vector<Segment> segments;
  std::vector<Polyline> polylines;
  std::vector<Text> texts;

  bool Empty() const {
    return fields.empty() && polygons.empty() && discs.empty() && segments.empty() &&
           polylines.empty() && texts.empty();
  }
  void Clear() { *this = DrawList{}; }
};

}  // namespace apprentice::engine
