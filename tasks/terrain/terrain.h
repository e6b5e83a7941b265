#pragma once
// The terrain of the quadruped task: a W × H height map in metres on square cells, the editing
// operations the workbench's editor offers (brushes and primitives, each undoable), files
// (versioned JSON; 16-bit grayscale PNG with the height range in a text chunk) and drawing
// (hill-shaded height colours with contour lines; an elevation profile along a polyline).
//
// Coordinates: cell (i, j) is column i (x, east) and row j (y, north); its centre is at
// ((i + 0.5)·cell_size, (j + 0.5)·cell_size) metres. Drawing uses one world unit per cell
// (engine::CellField draws unit cells), so a point (x, y) in metres is drawn at (x, y)/cell_size.

#include <cstdint>
#include <string>
#include <vector>

#include "engine/draw_list.h"
#include "engine/result.h"

namespace apprentice::tasks::terrain {

/// A cell index.
struct CellIndex {
  int i = 0;
  int j = 0;
  bool operator==(const CellIndex&) const = default;
};

/// A point in metres.
struct Point {
  double x = 0.0;
  double y = 0.0;
};

/// Heights in metres, row-major (index i + width·j). Thread contract: a value.
struct HeightMap {
  std::string name;
  int width = 0;
  int height = 0;
  double cell_size = 0.02;  ///< metres per cell
  std::vector<float> heights;

  /// A flat map of `w × h` cells at height `z`.
  static HeightMap Flat(int w, int h, double cell_size, float z = 0.0f);

  bool Inside(int i, int j) const { return i >= 0 && j >= 0 && i < width && j < height; }
  float At(int i, int j) const { return heights[static_cast<size_t>(i + width * j)]; }
  float& At(int i, int j) { return heights[static_cast<size_t>(i + width * j)]; }
  /// The height at clamped indices (the border repeats outward).
  float Clamped(int i, int j) const;
  /// Bilinear height at a point in metres (clamped at the border).
  double Sample(Point p) const;
  /// The cell that contains `p` (may be outside the map).
  CellIndex CellOf(Point p) const;
  /// The centre of a cell in metres.
  Point CenterOf(CellIndex c) const { return {(c.i + 0.5) * cell_size, (c.j + 0.5) * cell_size}; }
  double WidthMetres() const { return width * cell_size; }
  double HeightMetres() const { return height * cell_size; }
  /// True when `p` lies on the map.
  bool Contains(Point p) const {
    return p.x >= 0 && p.y >= 0 && p.x < WidthMetres() && p.y < HeightMetres();
  }
  /// Lowest and highest height.
  std::pair<float, float> Range() const;
};

/// Checks sizes, cell size and finiteness; the message names the first bad cell.
Status Validate(const HeightMap& map);

// ---- editing: brushes (a disc of `radius` metres with a smooth falloff) ----

/// What a brush does inside its disc.
enum class BrushKind { kRaise, kLower, kFlatten, kSmooth, kNoise };

/// One brush dab. `strength` is metres at the centre for raise/lower/noise and the blend fraction
/// (0..1) for flatten (towards `target`) and smooth (towards the 3 × 3 mean). Noise is seeded.
struct Brush {
  BrushKind kind = BrushKind::kRaise;
  Point center;
  double radius = 0.1;
  double strength = 0.01;
  double target = 0.0;  ///< flatten only
  uint64_t seed = 1;    ///< noise only
};

/// A primitive shape stamped into the map.
enum class PrimitiveKind { kStep, kStairs, kRamp, kRocks, kGap };

/// A primitive over the rectangle [x0, x1] × [y0, y1] metres. Step: raises by `height`. Stairs:
/// `count` steps of `height` each rising along +x (direction 0) or +y (direction 1). Ramp: rises
/// linearly by `height` along the same direction. Rocks: `count` seeded boulders of height up to
/// `height` and radius up to `radius`. Gap: sets the rectangle to `height` below its lowest cell
/// (a trench or hole).
struct Primitive {
  PrimitiveKind kind = PrimitiveKind::kStep;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  double height = 0.05;
  int count = 4;
  int direction = 0;
  double radius = 0.1;
  uint64_t seed = 1;
};

/// The changed rectangle of an edit (cells [i0, i1) × [j0, j1)); empty when nothing changed.
struct Region {
  int i0 = 0, j0 = 0, i1 = 0, j1 = 0;
  bool Empty() const { return i1 <= i0 || j1 <= j0; }
};

/// Applies a brush dab; returns the changed region.
Region ApplyBrush(HeightMap* map, const Brush& brush);
/// Stamps a primitive; returns the changed region. Rectangles are clipped to the map.
Region ApplyPrimitive(HeightMap* map, const Primitive& primitive);

/// One undoable edit: the heights of a region before and after. Thread contract: a value.
struct TerrainEdit {
  std::string label;
  Region region;
  std::vector<float> before, after;
};

/// Undo/redo of terrain edits by region snapshots (like the gridworld's EditHistory). Usage:
/// `auto snap = history.Begin(map)` … edit … `history.Commit(map, snap, region, "raise")`.
/// Thread contract: main (editor) thread only.
class TerrainHistory {
 public:
  /// Applies a brush and records it; returns false when nothing changed.
  bool Brush(HeightMap* map, const tasks::terrain::Brush& brush, const std::string& label);
  /// Applies a primitive and records it; returns false when nothing changed.
  bool Stamp(HeightMap* map, const Primitive& primitive, const std::string& label);
  /// A mouse drag: every Brush between BeginStroke and EndStroke becomes one undo step (the union of
  /// their regions). EndStroke returns false when the stroke changed nothing.
  void BeginStroke(const HeightMap& map, const std::string& label);
  bool EndStroke(const HeightMap& map);
  bool InStroke() const { return in_stroke_; }
  bool CanUndo() const { return !undo_.empty(); }
  bool CanRedo() const { return !redo_.empty(); }
  std::string UndoLabel() const { return CanUndo() ? undo_.back().label : ""; }
  std::string RedoLabel() const { return CanRedo() ? redo_.back().label : ""; }
  bool Undo(HeightMap* map);
  bool Redo(HeightMap* map);
  size_t UndoDepth() const { return undo_.size(); }
  static constexpr size_t kMaxUndo = 200;

 private:
  template <typename Fn>
  bool Record(HeightMap* map, const std::string& label, Fn&& edit);
  void Push(TerrainEdit edit);
  std::vector<TerrainEdit> undo_, redo_;
  bool in_stroke_ = false;
  std::string stroke_label_;
  std::vector<float> stroke_before_;
  Region stroke_region_;
};

// ---- files ----

/// "apprentice.terrain" version 1: {name, width, height, cell_size, height_quantum, heights}, the
/// heights as rows (south to north) of integers in units of height_quantum metres (1e-4: 0.1 mm),
/// so files are compact and round trips exact to the quantum.
Result<HeightMap> LoadTerrain(const std::string& path);
Result<HeightMap> ParseTerrain(const std::string& text, const std::string& name);
std::string SerializeTerrain(const HeightMap& map);
/// Atomic save; refuses invalid maps (NaN heights) without touching the file.
Status SaveTerrain(const std::string& path, const HeightMap& map);

/// A 16-bit grayscale PNG: 0 is the lowest height, 65535 the highest; the range and the cell size
/// are stored in a tEXt chunk ("apprentice.terrain" = "lo hi cell_size"). Import fails clearly on
/// an 8-bit, colour or non-square image, or a missing or malformed range.
Status ExportPng(const std::string& path, const HeightMap& map);
Result<HeightMap> ImportPng(const std::string& path);

// ---- drawing ----

/// Hill-shaded height colours (a terrain colour ramp from the map's range, lit from the
/// north-west) as one CellField, one unit per cell. `version` tags it for the renderer's cache.
void DrawHeightField(const HeightMap& map, uint64_t version, engine::DrawList* out);
/// Contour lines every `interval` metres (marching squares), as segments in cell units.
void DrawContours(const HeightMap& map, double interval, engine::DrawList* out);

/// One sample of an elevation profile.
struct ProfileSample {
  double distance = 0.0;  ///< metres along the polyline from its first point
  Point point;
  double height = 0.0;
};
/// Samples heights every `spacing` metres along the polyline (and at its end).
std::vector<ProfileSample> ElevationProfile(const HeightMap& map, const std::vector<Point>& polyline,
                                            double spacing);

}  // namespace apprentice::tasks::terrain
