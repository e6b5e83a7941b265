#pragma once
// A kinematic quadruped on a height map: body pose (x, y, yaw, height above the terrain), four
// feet, leg reach limits, a fixed gait order (LF, RH, RF, LH) and nominal foot offsets; the
// stepping sequence along a body path (where each foot should land nominally, and the small
// search area around it); the ground-truth judge of a foothold; and drawing.
//
// The judge is the task's hidden notion of a good foothold. It scores executions only; learners
// never see it (they see the features of features.h). Documented in tasks/terrain/README.md.

#include <array>
#include <string>
#include <vector>

#include "engine/draw_list.h"
#include "tasks/terrain/terrain.h"

namespace apprentice::tasks::terrain {

/// The legs, in the gait order's names.
enum Leg : int { kLF = 0, kRF = 1, kLH = 2, kRH = 3 };
/// The fixed gait order: LF, RH, RF, LH (a crawl gait).
constexpr std::array<int, 4> kGaitOrder = {kLF, kRH, kRF, kLH};
const char* LegName(int leg);

/// The robot's dimensions and gait. Thread contract: a value.
struct QuadrupedParams {
  double body_length = 0.60;  ///< m (drawn); hips sit at ± hip_x, ± hip_y
  double body_width = 0.30;
  double hip_x = 0.25;
  double hip_y = 0.15;
  double standing_height = 0.35;  ///< body above the mean terrain under it
  double stride = 0.24;           ///< body travel per gait cycle (each foot moves about this far)
  double max_reach = 0.28;        ///< horizontal hip-to-foot distance limit
  double max_vertical = 0.18;     ///< |foot height − ground under the body| limit
  int search_radius = 4;          ///< a foothold search area is ± this many cells around the nominal
};

/// A body pose: position and yaw in the plane, and the body's height above the terrain.
struct BodyPose {
  Point position;
  double yaw = 0.0;
  double height = 0.35;
};

/// The hip of `leg` (the nominal foot position) in the world for a pose.
Point HipPosition(const QuadrupedParams& q, const BodyPose& pose, int leg);

/// One nominal foot placement of a stepping sequence.
struct NominalStep {
  int index = 0;       ///< step number along the path
  int leg = kLF;
  double s = 0.0;      ///< arc length of the body when this foot lands (m)
  BodyPose pose;       ///< body pose when the foot lands
  CellIndex nominal;   ///< the cell under the nominal foot position
};

/// A polyline in metres with arc-length lookup (body poses along a path).
class BodyPath {
 public:
  explicit BodyPath(std::vector<Point> points);
  double Length() const { return s_.empty() ? 0.0 : s_.back(); }
  /// Pose at arc length s (clamped); yaw from the direction over ± `smoothing` metres.
  BodyPose PoseAt(double s, double smoothing = 0.15) const;
  Point PointAt(double s) const;
  const std::vector<Point>& points() const { return points_; }

 private:
  std::vector<Point> points_;
  std::vector<double> s_;
};

/// The crawl-gait stepping sequence: step k moves leg kGaitOrder[k % 4] while the body is at
/// s_k = k · stride / 4 (clamped to the path's end), to its hip's position at s_k + stride / 2
/// (clamped too); it ends after four steps with the body at the end (every foot at the end pose).
std::vector<NominalStep> SteppingSequence(const QuadrupedParams& q, const HeightMap& map, const BodyPath& path);

/// The ground under a body pose: the mean height over the hips' rectangle (sampled).
double GroundUnderBody(const QuadrupedParams& q, const HeightMap& map, const BodyPose& pose);

/// The judge's verdict on one foothold. Thread contract: a value.
struct FootholdVerdict {
  double slope_deg = 0.0;     ///< plane fit over the 3 × 3 cells under the foot
  double roughness = 0.0;     ///< RMS residual of that fit (m)
  double edge_distance = 0.0; ///< cells to the nearest cell ≥ 4 cm above or below the foot (≤ 4 searched)
  double reach = 0.0;         ///< hip-to-foot horizontal distance (m)
  double vertical = 0.0;      ///< foot height − ground under the body (m)
  bool bad = false;           ///< any threshold exceeded
  bool fall = false;          ///< a foot into a hole (vertical < −max_vertical)
  double score = 0.0;         ///< continuous badness (the teacher's judgement, before noise)
  std::string reason;         ///< "" or the first failed check
};

/// Judges foot `leg` on cell `c` with the body at `pose`. Thresholds (README): slope > 20°,
/// roughness > 8 mm (5 × 5 fit), an edge within 2.5 cells (5 cm at 2 cm cells), reach > max_reach,
/// |vertical| > max_vertical make a bad foothold; vertical < −max_vertical (a foot in a hole) is a
/// fall.
FootholdVerdict JudgeFoothold(const QuadrupedParams& q, const HeightMap& map, const BodyPose& pose, int leg,
                              CellIndex c);

/// The same checks for a foot on `c` with the ground under the body at `ground` and the given hip
/// distance (the teacher's level-body score map uses it).
FootholdVerdict JudgeSurface(const QuadrupedParams& q, const HeightMap& map, CellIndex c, double ground, double reach);

/// Draws the robot (body, legs to `feet`, feet coloured by `bad`) in cell units.
void DrawQuadruped(const QuadrupedParams& q, const HeightMap& map, const BodyPose& pose,
                   const std::array<Point, 4>& feet, const std::array<bool, 4>& bad, engine::DrawList* out);
/// Draws a body path (polyline) in cell units.
void DrawBodyPath(const HeightMap& map, const std::vector<Point>& path, uint32_t color, engine::DrawList* out);
/// Outlines the search area of a nominal step, its nominal cell and (if set) a chosen cell.
void DrawSearchArea(const QuadrupedParams& q, const NominalStep& step, const CellIndex* chosen, engine::DrawList* out);

}  // namespace apprentice::tasks::terrain
