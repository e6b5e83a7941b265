#include "tasks/terrain/presets.h"

#include <cmath>
#include <numbers>

#include "engine/rng.h"
#include "tasks/terrain/features.h"

namespace apprentice::tasks::terrain {
namespace {

constexpr int kSize = 256;
constexpr double kCell = 0.02;
constexpr double kSide = kSize * kCell;  // 5.12 m

// gentle, smooth undulation: a few seeded sinusoids, about ± amplitude metres
void Undulate(HeightMap* m, uint64_t seed, double amplitude) {
  engine::Rng rng(seed);
  struct Wave {
    double kx, ky, phase;
  };
  std::vector<Wave> waves;
  for (int k = 0; k < 4; ++k) {
    const double angle = rng.Uniform() * 2 * std::numbers::pi, wavelength = 1.0 + 2.0 * rng.Uniform();
    waves.push_back({std::cos(angle) * 2 * std::numbers::pi / wavelength, std::sin(angle) * 2 * std::numbers::pi / wavelength,
                     rng.Uniform() * 2 * std::numbers::pi});
  }
  for (int j = 0; j < m->height; ++j)
    for (int i = 0; i < m->width; ++i) {
      const Point p = m->CenterOf({i, j});
      double h = 0;
      for (const Wave& w : waves) h += std::sin(w.kx * p.x + w.ky * p.y + w.phase);
      m->At(i, j) += static_cast<float>(amplitude * h / 4.0);
    }
}

void Quantise(HeightMap* m) {
  for (float& h : m->heights) h = static_cast<float>(std::llround(h / 1e-4) * 1e-4);
}

Primitive Rect(PrimitiveKind kind, double x0, double y0, double x1, double y1, double height) {
  Primitive p;
  p.kind = kind;
  p.x0 = x0;
  p.y0 = y0;
  p.x1 = x1;
  p.y1 = y1;
  p.height = height;
  return p;
}

Primitive Rocks(double x0, double y0, double x1, double y1, int count, double height, double radius, uint64_t seed) {
  Primitive p = Rect(PrimitiveKind::kRocks, x0, y0, x1, y1, height);
  p.count = count;
  p.radius = radius;
  p.seed = seed;
  return p;
}

Primitive Stairs(double x0, double y0, double x1, double y1, int count, double height) {
  Primitive p = Rect(PrimitiveKind::kStairs, x0, y0, x1, y1, height);
  p.count = count;
  return p;
}

}  // namespace

const std::vector<std::string>& PresetNames() {
  static const std::vector<std::string> kNames = {"training-lecture", "training",   "test-rocks",   "test-stairs",
                                                    "test-gaps",        "test-mixed", "test-corridor"};
  return kNames;
}

std::vector<std::string> TrainingPresetNames() { return {PresetNames().begin(), PresetNames().begin() + 2}; }
std::vector<std::string> TestPresetNames() { return {PresetNames().begin() + 2, PresetNames().end()}; }

std::string DemonstrationFileOf(const std::string& board) { return board + "-demo.json"; }

const char* ProtocolName(Protocol p) { return p == Protocol::kLecture ? "lecture" : "worst-labels"; }

std::optional<Protocol> ParseProtocol(const std::string& name) {
  for (Protocol p : {Protocol::kLecture, Protocol::kWorstLabels})
    if (name == ProtocolName(p)) return p;
  return std::nullopt;
}

std::string TrainingBoardOf(Protocol p) { return p == Protocol::kLecture ? "training-lecture" : "training"; }

Result<HeightMap> MakeTrainingBoard(Protocol p, uint64_t seed) {
  if (seed < 1) return Error{"a training board's seed is 1 or more (1: the shipped board)"};
  HeightMap m = HeightMap::Flat(kSize, kSize, kCell);
  m.name = TrainingBoardOf(p);
  // seed 1 is the shipped board; seed k moves every random part (undulation, rocks) to new draws
  const uint64_t s = 1000 * (seed - 1);
  if (p == Protocol::kLecture) {
    // the lecture's "fairly simple board": gentle undulation, a scattering of small rocks, a few
    // fist-sized ones, one 5 cm step across the eastern part and one narrow trench across the board
    Undulate(&m, 61 + s, 0.008);
    ApplyPrimitive(&m, Rocks(0.7, 0.0, 4.5, kSide, 40, 0.05, 0.07, 62 + s));
    ApplyPrimitive(&m, Rocks(0.7, 0.0, 4.5, kSide, 8, 0.10, 0.10, 63 + s));
    ApplyPrimitive(&m, Rect(PrimitiveKind::kStep, 3.4, 0.0, kSide, kSide, 0.05));
    ApplyPrimitive(&m, Rect(PrimitiveKind::kGap, 1.8, 0.0, 1.86, kSide, 0.25));
  } else {
    // a busier board: gentle undulation, a cluster of boulders in the middle, small rocks
    // scattered over the board, a 5 cm step over its southern half and one narrow trench across it
    Undulate(&m, 11 + s, 0.008);
    ApplyPrimitive(&m, Rocks(2.1, 2.0, 3.0, 3.2, 14, 0.16, 0.16, 21 + s));
    ApplyPrimitive(&m, Rocks(0.7, 0.0, 4.5, kSide, 60, 0.06, 0.07, 22 + s));
    ApplyPrimitive(&m, Rect(PrimitiveKind::kStep, 3.6, 0.0, kSide, 2.45, 0.05));
    ApplyPrimitive(&m, Rect(PrimitiveKind::kGap, 1.4, 0.0, 1.46, kSide, 0.25));
  }
  Quantise(&m);
  return m;
}

Result<Demonstration> MakeTrainingDemonstration(Protocol p, const HeightMap& board, uint64_t seed) {
  if (seed < 1) return Error{"a demonstration's seed is 1 or more (1: the shipped demonstration)"};
  const QuadrupedParams q;
  const FootholdFeatures f = ComputeFootholdFeatures(board);
  const BodyGrid g = ComputeBodyGrid(board, f);
  TeacherOptions o;
  o.seed = 6 + seed;  // the shipped demonstrations' teacher noise is seed 7
  o.placement = p == Protocol::kLecture ? LabelPlacement::kFixedSpacing : LabelPlacement::kWorstNominal;
  return TeacherDemonstration(q, board, g, {0.3, kSide / 2}, {kSide - 0.3, kSide / 2}, o);
}

Result<HeightMap> MakePreset(const std::string& name) {
  HeightMap m = HeightMap::Flat(kSize, kSize, kCell);
  m.name = name;
  for (Protocol p : {Protocol::kLecture, Protocol::kWorstLabels})
    if (name == TrainingBoardOf(p)) return MakeTrainingBoard(p, 1);
  if (name == "test-rocks") {
    // a boulder field across the whole board, big and small rocks
    Undulate(&m, 12, 0.008);
    ApplyPrimitive(&m, Rocks(0.9, 0.0, 4.3, kSide, 60, 0.14, 0.14, 31));
    ApplyPrimitive(&m, Rocks(0.9, 0.0, 4.3, kSide, 140, 0.06, 0.07, 32));
  } else if (name == "test-stairs") {
    // five 6 cm steps up (30 cm treads), a platform, five down
    Undulate(&m, 13, 0.005);
    ApplyPrimitive(&m, Rect(PrimitiveKind::kStep, 2.5, 0.0, 3.0, kSide, 0.30));
    ApplyPrimitive(&m, Stairs(1.0, 0.0, 2.5, kSide, 5, 0.06));
    ApplyPrimitive(&m, Stairs(3.0, 0.0, 4.5, kSide, 5, -0.06));
    ApplyPrimitive(&m, Rect(PrimitiveKind::kStep, 3.0, 0.0, 4.5, kSide, 0.30));
  } else if (name == "test-gaps") {
    // four trenches across the board (6 cm wide, 30 cm deep)
    Undulate(&m, 14, 0.008);
    for (double x : {1.2, 2.0, 2.9, 3.8}) ApplyPrimitive(&m, Rect(PrimitiveKind::kGap, x, 0.0, x + 0.06, kSide, 0.30));
  } else if (name == "test-mixed") {
    // a ramp, a step, rocks, a trench and stairs in sequence
    Undulate(&m, 15, 0.008);
    Primitive ramp = Rect(PrimitiveKind::kRamp, 0.7, 0.0, 1.5, kSide, 0.12);
    ApplyPrimitive(&m, ramp);
    ApplyPrimitive(&m, Rect(PrimitiveKind::kStep, 1.5, 0.0, kSide, kSide, 0.12));
    ApplyPrimitive(&m, Rocks(1.7, 0.0, 2.6, kSide, 40, 0.10, 0.10, 41));
    ApplyPrimitive(&m, Rect(PrimitiveKind::kGap, 2.9, 0.0, 2.96, kSide, 0.30));
    ApplyPrimitive(&m, Stairs(3.3, 0.0, 4.5, kSide, 4, -0.03));
    ApplyPrimitive(&m, Rect(PrimitiveKind::kStep, 4.5, 0.0, kSide, kSide, -0.12));
  } else if (name == "test-corridor") {
    // a dense field of big boulders across the middle, with one clear corridor near the north edge:
    // a board where the body path matters
    Undulate(&m, 16, 0.008);
    ApplyPrimitive(&m, Rocks(1.4, 0.0, 3.7, 3.7, 220, 0.20, 0.16, 51));
    ApplyPrimitive(&m, Rocks(1.4, 4.5, 3.7, kSide, 40, 0.20, 0.16, 52));
  } else {
    std::string all;
    for (const std::string& n : PresetNames()) all += (all.empty() ? "" : ", ") + n;
    return Error{"unknown terrain preset '" + name + "' (" + all + ")"};
  }
  Quantise(&m);
  return m;
}

Result<std::vector<std::string>> WritePresets(const std::string& dir) {
  std::vector<std::string> written;
  for (const std::string& name : PresetNames()) {
    Result<HeightMap> m = MakePreset(name);
    if (!m) return m.error();
    const std::string path = dir + "/" + name + ".json";
    if (Status st = SaveTerrain(path, *m); !st) return st.error();
    written.push_back(path);
    for (Protocol p : {Protocol::kLecture, Protocol::kWorstLabels}) {
      if (name != TrainingBoardOf(p)) continue;
      Result<Demonstration> d = MakeTrainingDemonstration(p, *m, 1);
      if (!d) return d.error();
      const std::string dpath = dir + "/" + DemonstrationFileOf(name);
      if (Status st = SaveDemonstration(dpath, *d, *m); !st) return st.error();
      written.push_back(dpath);
    }
  }
  return written;
}

}  // namespace apprentice::tasks::terrain
