#pragma once
// The shipped terrains (assets/terrain/) and how they are made: a deterministic generator built
// from the editor's own primitives and brushes, so `apprentice terrain-generate` rewrites the
// files byte for byte and a test checks that the shipped files equal its output.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/result.h"
#include "tasks/terrain/demonstration.h"
#include "tasks/terrain/terrain.h"

namespace apprentice::tasks::terrain {

/// "training-lecture", "training", "test-rocks", "test-stairs", "test-gaps", "test-mixed",
/// "test-corridor".
const std::vector<std::string>& PresetNames();
/// The two training boards: "training-lecture" (the lecture's protocol) and "training" (the
/// worst-labels protocol). Each ships with its demonstration, DemonstrationFileOf(board).
std::vector<std::string> TrainingPresetNames();
/// The test terrains only (never seen while learning).
std::vector<std::string> TestPresetNames();
/// "<board>-demo.json".
std::string DemonstrationFileOf(const std::string& board);

/// Generates a preset (256 × 256 cells of 2 cm; heights quantised to the file's 0.1 mm).
Result<HeightMap> MakePreset(const std::string& name);

/// The two training protocols of the evaluation (docs/terrain.md):
/// - kLecture (the default): the lecture's — a fairly simple board; the teacher's best body path,
///   and footstep labels at 20 fixed-spaced foot placements of a straight walk across the board;
/// - kWorstLabels: a busier board (a boulder cluster, a trench); labels at the 20 steps of the
///   teacher's body path whose nominal foothold is worst.
enum class Protocol { kLecture, kWorstLabels };
const char* ProtocolName(Protocol p);  ///< "lecture", "worst-labels"
std::optional<Protocol> ParseProtocol(const std::string& name);
/// The protocol's training board's preset name ("training-lecture", "training").
std::string TrainingBoardOf(Protocol p);

/// The protocol's training board. Seed 1 is the shipped preset; another seed draws every random
/// part (undulation, rocks) anew, for runs over several boards.
Result<HeightMap> MakeTrainingBoard(Protocol p, uint64_t seed);
/// The protocol's demonstration on `board`: the hidden teacher (TeacherDemonstration) walking from
/// (0.3 m, 2.56 m) to (4.82 m, 2.56 m), 20 labels placed as the protocol says, its noise drawn
/// from `seed` (1: the shipped demonstration, whose teacher seed is 7).
Result<Demonstration> MakeTrainingDemonstration(Protocol p, const HeightMap& board, uint64_t seed);

/// Writes every preset (DIR/<name>.json) and each training board's demonstration; returns the
/// paths written.
Result<std::vector<std::string>> WritePresets(const std::string& dir);

}  // namespace apprentice::tasks::terrain
