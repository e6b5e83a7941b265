#pragma once
// The 2-D camera of a scene view: world units ↔ screen pixels, y up in the world and down on the
// screen. Thread contract: a value (UI thread).

#include <algorithm>
#include <cmath>

#include "engine/draw_list.h"

namespace apprentice::gui {

using engine::Vec2;

/// A rectangle on the screen, in pixels.
struct ScreenRect {
  float x = 0, y = 0, w = 0, h = 0;
  bool Contains(Vec2 p) const { return p.x >= x && p.y >= y && p.x < x + w && p.y < y + h; }
};

/// Maps world coordinates to a screen viewport; `center` is the world point at the viewport's centre.
struct Camera2D {
  Vec2 center{0, 0};
  float pixels_per_unit = 32.0f;
  ScreenRect viewport;

  /// World point → screen pixel.
  Vec2 WorldToScreen(Vec2 w) const {
    return {viewport.x + viewport.w * 0.5f + (w.x - center.x) * pixels_per_unit,
            viewport.y + viewport.h * 0.5f - (w.y - center.y) * pixels_per_unit};
  }
  /// Screen pixel → world point.
  Vec2 ScreenToWorld(Vec2 s) const {
    return {center.x + (s.x - viewport.x - viewport.w * 0.5f) / pixels_per_unit,
            center.y - (s.y - viewport.y - viewport.h * 0.5f) / pixels_per_unit};
  }
  /// Shows the world box [lo, hi] whole, with `margin` pixels to spare on each side.
  void Fit(Vec2 lo, Vec2 hi, float margin) {
    center = {(lo.x + hi.x) * 0.5f, (lo.y + hi.y) * 0.5f};
    const float sx = (viewport.w - 2 * margin) / std::max(1e-3f, hi.x - lo.x);
    const float sy = (viewport.h - 2 * margin) / std::max(1e-3f, hi.y - lo.y);
    pixels_per_unit = std::clamp(std::min(sx, sy), kMinZoom, kMaxZoom);
  }
  /// Shows [lo, hi] whole inside the viewport less the given margins (pixels), centred there.
  void FitWithMargins(Vec2 lo, Vec2 hi, float left, float top, float right, float bottom) {
    const float w = std::max(1.0f, viewport.w - left - right), h = std::max(1.0f, viewport.h - top - bottom);
    pixels_per_unit = std::clamp(std::min(w / std::max(1e-3f, hi.x - lo.x), h / std::max(1e-3f, hi.y - lo.y)),
                                 kMinZoom, kMaxZoom);
    // the centre of the free area, expressed back in world units
    const float cx = viewport.x + left + w * 0.5f, cy = viewport.y + top + h * 0.5f;
    center = {(lo.x + hi.x) * 0.5f - (cx - viewport.x - viewport.w * 0.5f) / pixels_per_unit,
              (lo.y + hi.y) * 0.5f + (cy - viewport.y - viewport.h * 0.5f) / pixels_per_unit};
  }
  /// Zooms by `factor`, keeping the world point under `screen` fixed.
  void ZoomAt(Vec2 screen, float factor) {
    const Vec2 before = ScreenToWorld(screen);
    pixels_per_unit = std::clamp(pixels_per_unit * factor, kMinZoom, kMaxZoom);
    const Vec2 after = ScreenToWorld(screen);
    center.x += before.x - after.x;
    center.y += before.y - after.y;
  }
  /// Moves the view by a screen-space drag of (dx, dy) pixels.
  void Pan(float dx, float dy) {
    center.x -= dx / pixels_per_unit;
    center.y += dy / pixels_per_unit;
  }

  static constexpr float kMinZoom = 0.5f;
  static constexpr float kMaxZoom = 400.0f;
};

}  // namespace apprentice::gui
