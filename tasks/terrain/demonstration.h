#pragma once
// Hierarchical demonstrations on a terrain (Kolter, Abbeel & Ng): a body path (waypoints across
// the board) and footstep labels — for some nominal foot placements along it, the foothold the
// teacher chose inside the small search area around the nominal cell. Versioned JSON files, and
// the deterministic "teacher" that produced the shipped labels for the training board.

#include <optional>
#include <string>
#include <vector>

#include "engine/result.h"
#include "tasks/terrain/features.h"
#include "tasks/terrain/quadruped.h"
#include "tasks/terrain/terrain.h"

namespace apprentice::tasks::terrain {

/// One footstep label. Thread contract: a value.
struct FootstepLabel {
  int step = 0;        ///< index into the path's stepping sequence
  int leg = kLF;
  CellIndex nominal;   ///< centre of the search area
  CellIndex chosen;    ///< the teacher's foothold, within ± search_radius of nominal
};

/// What a demonstration file may hold (docs/file-formats.md, Limits); the shipped one has 18
/// waypoints and 20 labels.
constexpr size_t kMaxWaypoints = 10000;
constexpr size_t kMaxLabels = 10000;

/// A body path and its footstep labels on one terrain. Thread contract: a value.
struct Demonstration {
  std::string terrain;            ///< the terrain's name (informational)
  std::vector<Point> body_path;   ///< waypoints in metres, start to goal
  /// The walk the labels were made along when it is not the body path (the lecture's protocol:
  /// labels at fixed spacing along a straight walk across the board); empty: the body path.
  std::vector<Point> label_path;
  int search_radius = 4;          ///< cells
  std::vector<FootstepLabel> labels;
};

/// The walk whose stepping sequence the labels' `step` indexes: label_path, else the body path.
const std::vector<Point>& LabelWalk(const Demonstration& demo);

/// Checks the path (≥ 2 points, all on the map) and the labels (nominal on the map, chosen within
/// its area, leg 0..3); the message names the first bad entry.
Status ValidateDemonstration(const Demonstration& demo, const HeightMap& map);

/// "apprentice.terrain-demo" version 1. Loading validates against `map`.
Result<Demonstration> LoadDemonstration(const std::string& path, const HeightMap& map);
Result<Demonstration> ParseDemonstration(const std::string& text, const std::string& name, const HeightMap& map);
std::string SerializeDemonstration(const Demonstration& demo);
Status SaveDemonstration(const std::string& path, const Demonstration& demo, const HeightMap& map);

/// The labelling workflow the workbench drives (the GUI is not here): it walks the nominal steps of
/// a body path; at each the teacher labels a cell of the highlighted search area or skips it; Undo
/// steps back and drops that step's label. Thread contract: main (editor) thread only.
class LabelSession {
 public:
  LabelSession(const QuadrupedParams& q, const HeightMap& map, std::vector<Point> body_path);
  const std::vector<NominalStep>& Steps() const { return steps_; }
  bool Finished() const { return index_ >= steps_.size(); }
  /// The step being labelled (requires !Finished()).
  const NominalStep& Current() const;
  size_t Index() const { return index_; }
  /// Labels the current step with `cell` and moves on; fails (and stays) when the cell is outside
  /// the search area or the map, or the session is finished.
  Status Label(CellIndex cell);
  /// Leaves the current step unlabelled and moves on (false when finished).
  bool Skip();
  /// Goes back one step, dropping its label; false at the first step.
  bool Undo();
  size_t NumLabels() const;
  /// The body path and the labels so far.
  Demonstration ToDemonstration(const std::string& terrain) const;

 private:
  QuadrupedParams q_;
  const HeightMap* map_;
  std::vector<Point> body_path_;
  std::vector<NominalStep> steps_;
  std::vector<std::optional<CellIndex>> chosen_;
  size_t index_ = 0;
};

/// Where the teacher puts its footstep labels.
enum class LabelPlacement {
  /// the `num_labels` steps of the body path's stepping sequence whose nominal foothold the judge
  /// scores worst (the others are skipped)
  kWorstNominal,
  /// the lecture's protocol: the robot walks straight from start to goal with fixed-spaced foot
  /// placements, and `num_labels` of its steps, evenly spaced along the walk, are labelled whatever
  /// their nominal foothold is (the demonstration's label_path is that straight walk)
  kFixedSpacing,
};

/// The hidden teacher that labels a training board (documented in the README):
/// - body path: A* on the body lattice under cost per metre 1 + 4 · (mean judge score over the
///   body footprint), the judge score taken with the ground under a level body (a 31-cell window
///   mean); then thinned to waypoints every 4 lattice cells;
/// - labels: at the steps `placement` picks; for each, the cell of the search area minimising
///   judge score + uniform noise in [0, noise) (seeded), among cells in reach.
/// The learner never sees the judge, only this output.
struct TeacherOptions {
  int num_labels = 20;
  double noise = 0.3;
  uint64_t seed = 7;
  LabelPlacement placement = LabelPlacement::kWorstNominal;
};
Result<Demonstration> TeacherDemonstration(const QuadrupedParams& q, const HeightMap& map, const BodyGrid& grid,
                                           Point start, Point goal, const TeacherOptions& options);

/// The judge's score at every cell for a level body (used by the teacher's body path).
std::vector<double> JudgeScoreMap(const QuadrupedParams& q, const HeightMap& map);

}  // namespace apprentice::tasks::terrain
