#pragma once
// The shipped terrains (assets/terrain/) and how they are made: a deterministic generator built
// from the editor's own primitives and brushes, so `apprentice terrain-generate` rewrites the
// files byte for byte and a test checks that the shipped files equal its output.

#include <string>
#include <vector>

#include "engine/result.h"
#include "tasks/terrain/demonstration.h"
#include "tasks/terrain/terrain.h"

namespace apprentice::tasks::terrain {

/// "training", "test-rocks", "test-stairs", "test-gaps", "test-mixed", "test-corridor".
const std::vector<std::string>& PresetNames();
/// The test terrains only (every preset but "training").
std::vector<std::string> TestPresetNames();

/// Generates a preset (256 × 256 cells of 2 cm; heights quantised to the file's 0.1 mm).
Result<HeightMap> MakePreset(const std::string& name);

/// The training board's demonstration: the hidden teacher (TeacherDemonstration) walking from
/// (0.3 m, 2.56 m) to (4.82 m, 2.56 m), 20 labels.
Result<Demonstration> MakeTrainingDemonstration(const HeightMap& training);

/// Writes every preset (DIR/<name>.json) and DIR/training-demo.json; returns the paths written.
Result<std::vector<std::string>> WritePresets(const std::string& dir);

}  // namespace apprentice::tasks::terrain
