#pragma once
// The style experiment's numbers and its one picture: for each driving style × lot, what the
// planned path does (length, reverse share, against-lane share, minimum clearance, cusps), and a
// grid of the planned paths rendered headless into a PNG (a small software rasteriser of the
// lot's engine::DrawList: convex polygons, discs, thick polylines, labels; no GL).

#include <string>
#include <vector>

#include "engine/result.h"
#include "tasks/parking_lot/features.h"
#include "tasks/parking_lot/lot.h"

namespace apprentice::tasks::parking {

/// What a path does, in the units a reader checks at a glance. Thread contract: a value.
struct PathSummary {
  double length = 0.0;          ///< m
  double reverse_share = 0.0;   ///< reverse length / length
  double against_share = 0.0;   ///< against-lane integral / length (0: always with the lanes)
  double min_clearance = 0.0;   ///< min over the samples of FeatureMap::Clearance (m)
  int cusps = 0;
  bool rear_first = false;      ///< the car ends facing away from the goal pose: parked rear first
};

/// The summary of one path in `map`'s lot, parking at `goal` (the spot's nose-first pose).
PathSummary Summarise(const FeatureMap& map, const Path& path, const Pose& goal);

/// One tile of the grid: a lot, the paths planned in it (one per goal) and a caption.
struct StyleGridTile {
  const Lot* lot = nullptr;
  std::vector<Path> paths;
  std::string caption;
};

/// Writes `rows` × `columns` tiles (row-major in `tiles`, each tile `tile_width` px wide, its
/// height from the lot's aspect) with a row label on the left, a column label on top and a title,
/// as a PNG at `path` (atomically). Fails on a size mismatch or when the file cannot be written.
Status WriteStyleGridPng(const std::string& path, const std::string& title, const std::vector<std::string>& row_labels,
                         const std::vector<std::string>& column_labels, const std::vector<StyleGridTile>& tiles,
                         int tile_width = 400);

}  // namespace apprentice::tasks::parking
