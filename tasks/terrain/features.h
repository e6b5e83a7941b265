#pragma once
// Terrain features for the quadruped (documented in tasks/terrain/README.md): foothold features ψ
// at every cell of a height map, at several scales, computed for the whole map at once with
// integral images and separable min/max filters; and body-path features as the aggregate of
// foothold features over the body's footprint along a path, plus path length and turning.
//
// One weight vector w of size kNumWeights prices both levels (hierarchical apprenticeship
// learning): a foothold costs w·ψ (the turning weight is unused there), a body path costs
// Σ_edges length · w·φ_b(cell) + w_turn · turning (radians). Every feature is a "badness" in
// [0, 1], so w ≥ 0 (with w_bias > 0) keeps all costs positive.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "tasks/terrain/terrain.h"

namespace apprentice::tasks::terrain {

/// Foothold features (indices into ψ); kBias is always 1 (path length at the body level).
enum FootFeature : int {
  kBias = 0,
  kSlope1, kSlope3, kSlope7,            // slope of the smoothed surface at radius 1, 3, 7 cells
  kRough1, kRough3, kRough7,            // height standard deviation in the window
  kBump1, kBump3, kBump7,               // height above the window mean (on a crest)
  kPit1, kPit3, kPit7,                  // height below the window mean (in a hollow)
  kRange1, kRange3, kRange7,            // max − min height in the window
  kEdge2, kEdge4, kEdge8, kEdge16,      // closeness to an edge (a 3 cm jump between neighbours)
  kDrop5,                               // deepest drop below the cell within 5 cells
  kAboveBody, kBelowBody,               // height above / below the body-scale mean (radius 15)
  kCurvature,                           // |Laplacian| of the radius-1 smoothed surface at scale 3
  kMaxSlope3,                           // the steepest radius-1 slope within 3 cells
  kNumFootFeatures
};
/// The body-only feature: turning, in radians (the foothold level leaves it 0).
constexpr int kTurn = kNumFootFeatures;
constexpr int kNumWeights = kNumFootFeatures + 1;

/// Names of the kNumWeights features ("bias", "slope_r1", …, "turning").
const std::vector<std::string>& FeatureNames();

/// ψ for every cell of a map: rows = features (kNumFootFeatures), columns = cells (i + width·j).
/// Thread contract: a value, immutable once computed.
struct FootholdFeatures {
  int width = 0;
  int height = 0;
  Eigen::MatrixXf psi;  ///< kNumFootFeatures × (width·height)
  std::vector<float> edge_distance;  ///< chamfer distance (cells) to the nearest edge cell, capped at 64

  Eigen::VectorXd At(int i, int j) const { return psi.col(i + width * j).cast<double>(); }
  /// ψ extended to kNumWeights (turning = 0), as the learner's vectors are.
  Eigen::VectorXd Weighted(int i, int j) const;
};

/// Computes every feature for every cell (O(cells · features), no per-cell windows).
FootholdFeatures ComputeFootholdFeatures(const HeightMap& map);

/// Features of a map, recomputed only when the map's revision changes (the editor bumps it on
/// every edit). Thread contract: one thread.
class FeatureCache {
 public:
  const FootholdFeatures& Get(const HeightMap& map, uint64_t revision);

 private:
  bool valid_ = false;
  uint64_t revision_ = 0;
  FootholdFeatures features_;
};

/// The body planner's lattice: cells of `stride` map cells, each with φ_b, the mean ψ over the
/// body's footprint (a square of half-size `footprint` map cells) centred there.
/// Thread contract: a value.
struct BodyGrid {
  int width = 0, height = 0;  ///< lattice cells
  int stride = 4;             ///< map cells per lattice cell
  double spacing = 0.08;      ///< metres per lattice cell
  Eigen::MatrixXd phi;        ///< kNumFootFeatures × (width·height)

  int Index(int a, int b) const { return a + width * b; }
  bool Inside(int a, int b) const { return a >= 0 && b >= 0 && a < width && b < height; }
  /// Lattice cell of a point in metres (clamped to the lattice).
  int CellOf(Point p) const;
  Point CenterOf(int cell) const {
    return {(cell % width + 0.5) * spacing, (cell / width + 0.5) * spacing};
  }
};

/// Builds the lattice from foothold features (integral images over each feature).
BodyGrid ComputeBodyGrid(const HeightMap& map, const FootholdFeatures& features, int stride = 4,
                         int footprint = 10);

/// A body path on the lattice: consecutive cells are 8-neighbours.
using LatticePath = std::vector<int>;

/// The path's features (kNumWeights): Σ over moves of length (m) · φ_b(destination), and the
/// total turning (radians) between consecutive moves in kTurn.
Eigen::VectorXd PathFeatures(const BodyGrid& grid, const LatticePath& path);

/// An 8-connected lattice path through the cells of a polyline (in metres), without repeats.
LatticePath RasterizePath(const BodyGrid& grid, const std::vector<Point>& polyline);

}  // namespace apprentice::tasks::terrain
