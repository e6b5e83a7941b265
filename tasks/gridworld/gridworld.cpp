#include "tasks/gridworld/gridworld.h"

#include <cmath>
#include <cstdio>
#include <set>

#include "engine/rng.h"
#include "engine/hash.h"

namespace apprentice::tasks::gridworld {

using engine::Json;
using engine::JsonCursor;
using engine::JsonFormatError;

namespace {
constexpr const char* kScenarioFormat = "apprentice.scenario";
constexpr const char* kDemoFormat = "apprentice.demonstrations";
constexpr int kVersion = 1;
constexpr int kMaxSide = 4096;
// kMaxCells (gridworld.h), 2²⁰ states: the 1024² Abbeel & Ng world solves exactly in ≈ 1 min and
// learns at ≈ 1 min an iteration in 0.8 GB; 4096² (16.8 M states) needed 7 GB and did not finish
// value iteration in 12 min (docs/solvers.md, "Exact solves of large worlds")
static_assert(int64_t{kMaxSquareSide} * kMaxSquareSide == kMaxCells);
// what a demonstrations file may hold (docs/file-formats.md, Limits)
constexpr size_t kMaxDemonstrations = 10000;
constexpr size_t kMaxDemonstrationSteps = 100000;

std::string Hex(uint64_t x) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(x));
  return buf;
}
}  // namespace

const std::vector<std::string>& ActionNames() {
  static const std::vector<std::string> names{"east", "north", "west", "south", "stay"};
  return names;
}

int GridWorld::NumFeatures() const {
  return (terrain_features ? static_cast<int>(terrains.size()) : 0) + MacroColumns() * MacroRows();
}

std::vector<std::string> GridWorld::FeatureNames() const {
  std::vector<std::string> names;
  if (terrain_features)
    for (const TerrainType& t : terrains) names.push_back("terrain:" + t.name);
  for (int my = 0; my < MacroRows(); ++my)
    for (int mx = 0; mx < MacroColumns(); ++mx)
      names.push_back("macro(" + std::to_string(mx) + "," + std::to_string(my) + ")");
  return names;
}

Cell GridWorld::Move(Cell c, int action) const {
  static constexpr int kDx[] = {1, 0, -1, 0, 0};
  static constexpr int kDy[] = {0, 1, 0, -1, 0};
  const Cell next{c.x + kDx[action], c.y + kDy[action]};
  return Contains(next) ? next : c;
}

Status GridWorld::Validate() const {
  if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide)
    return Error{"the grid must be between 1×1 and " + std::to_string(kMaxSide) + "×" +
                 std::to_string(kMaxSide) + " cells"};
  if (int64_t{width} * height > kMaxCells)
    return Error{"the grid has " + std::to_string(width) + " × " + std::to_string(height) +
                 " cells, more than the limit of " + std::to_string(kMaxCells) + " (1024 × 1024)"};
  if (num_actions != 4 && num_actions != 5) return Error{"a gridworld has 4 or 5 actions"};
  if (!(slip >= 0.0 && slip <= 1.0)) return Error{"slip must lie in [0, 1]"};
  if (!(gamma >= 0.0 && gamma < 1.0)) return Error{"gamma must lie in [0, 1)"};
  if (terrains.empty() || terrains.size() > 255) return Error{"a gridworld needs 1 to 255 terrain types"};
  std::set<std::string> names;
  for (const TerrainType& t : terrains)
    if (t.name.empty() || !names.insert(t.name).second)
      return Error{"terrain names must be non-empty and distinct"};
  if (!terrain.empty() && static_cast<int>(terrain.size()) != NumCells())
    return Error{"the terrain map must have one entry per cell"};
  for (uint8_t id : terrain)
    if (id >= terrains.size()) return Error{"a cell uses terrain id " + std::to_string(id) + " of " +
                                            std::to_string(terrains.size())};
  if (macro_cell < 0) return Error{"the macro-cell size must be >= 0"};
  if (NumFeatures() == 0) return Error{"the world has no features (terrain features off, no macro-cells)"};
  if (goal && !Contains(*goal)) return Error{"the goal cell lies off the grid"};
  for (const Cell& c : starts)
    if (!Contains(c)) return Error{"a start cell lies off the grid"};
  if (goal && goal_terminal && starts.size() == 1 && starts[0] == *goal)
    return Error{"the only start cell is the terminal goal"};
  if (true_weights.size() != 0 && true_weights.size() != NumFeatures())
    return Error{"the true weights have " + std::to_string(true_weights.size()) +
                 " entries; expected one per feature (" + std::to_string(NumFeatures()) + ")"};
  if (!true_weights.allFinite()) return Error{"a true weight is NaN or infinite"};
  return Status::Ok();
}

Result<engine::TabularMdp> BuildMdp(const GridWorld& world) {
  if (Status st = world.Validate(); !st) return st.error();
  const int S = world.NumCells();
  const int A = world.num_actions;
  engine::TransitionsBuilder builder(S, A);
  for (StateId s = 0; s < S; ++s) {
    const Cell c = world.CellOf(s);
    for (int a = 0; a < A; ++a) {
      for (int d = 0; d < A; ++d) {
        const double p = world.slip / A + (d == a ? 1.0 - world.slip : 0.0);
        if (p > 0.0) builder.Add(s, a, world.StateOf(world.Move(c, d)), p);
      }
    }
  }
  Result<engine::Transitions> transitions = std::move(builder).Build();
  if (!transitions) return transitions.error();

  engine::TabularMdp mdp;
  mdp.transitions = std::move(*transitions);
  mdp.gamma = world.gamma;
  mdp.feature_names = world.FeatureNames();
  const int k = world.NumFeatures();
  const int terrain_count = world.terrain_features ? static_cast<int>(world.terrains.size()) : 0;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<size_t>(S) * 2);
  for (StateId s = 0; s < S; ++s) {
    const Cell c = world.CellOf(s);
    if (terrain_count) triplets.emplace_back(s, world.TerrainAt(c), 1.0);
    if (world.macro_cell > 0)
      triplets.emplace_back(s, terrain_count + (c.y / world.macro_cell) * world.MacroColumns() +
                                   c.x / world.macro_cell, 1.0);
  }
  mdp.state_features.resize(S, k);
  mdp.state_features.setFromTriplets(triplets.begin(), triplets.end());
  mdp.state_features.makeCompressed();

  mdp.initial = Eigen::VectorXd::Zero(S);
  if (world.starts.empty()) {
    int count = 0;
    for (StateId s = 0; s < S; ++s) {
      const bool excluded = world.goal && world.goal_terminal && world.StateOf(*world.goal) == s && S > 1;
      if (!excluded) ++count;
    }
    for (StateId s = 0; s < S; ++s) {
      const bool excluded = world.goal && world.goal_terminal && world.StateOf(*world.goal) == s && S > 1;
      if (!excluded) mdp.initial[s] = 1.0 / count;
    }
  } else {
    for (const Cell& c : world.starts) mdp.initial[world.StateOf(c)] += 1.0 / world.starts.size();
  }
  if (world.goal && world.goal_terminal) {
    mdp.terminal.assign(S, 0);
    mdp.terminal[world.StateOf(*world.goal)] = 1;
  }
  if (Status st = mdp.Validate(); !st) return st.error();
  return mdp;
}

GridWorld AbbeelNgWorld(uint64_t seed, int size, int macro, double slip, double gamma) {
  GridWorld w;
  w.name = "abbeel-ng-" + std::to_string(size) + "-seed" + std::to_string(seed);
  w.description = "Abbeel & Ng 2004 gridworld: " + std::to_string(size) + "x" + std::to_string(size) +
                  " cells, macro-cells of " + std::to_string(macro) + "x" + std::to_string(macro) +
                  ", sparse true reward over macro-cells";
  w.width = w.height = size;
  w.num_actions = 4;
  w.slip = slip;
  w.gamma = gamma;
  w.terrain_features = false;
  w.macro_cell = macro;
  engine::Rng rng(seed);
  const int k = w.NumFeatures();
  Eigen::VectorXd weights = Eigen::VectorXd::Zero(k);
  while (weights.sum() <= 0.0) {  // all zero has probability 0.9^k: redraw
    for (int i = 0; i < k; ++i) {
      const bool nonzero = rng.Uniform() >= 0.9;
      const double value = rng.Uniform();
      weights[i] = nonzero ? value : 0.0;
    }
  }
  w.true_weights = weights / weights.sum();
  return w;
}

GridWorld ToyNavigationWorld() {
  GridWorld w;
  w.name = "toy-navigation";
  w.description = "Lecture toy: reach the goal (+10); path and grass cost -1, rocks cost -10";
  w.width = 10;
  w.height = 7;
  w.num_actions = 4;
  w.slip = 0.0;
  w.gamma = 0.95;
  w.terrains = {{"path", 0xff7fb3d9}, {"grass", 0xff5fae6a}, {"rocks", 0xff50586b}, {"goal", 0xff3cc8f0}};
  w.terrain.assign(w.NumCells(), 1);
  auto paint = [&](int x, int y, int id) { w.terrain[w.StateOf({x, y})] = static_cast<uint8_t>(id); };
  for (int x = 0; x < 10; ++x) paint(x, 0, 0);            // a path along the bottom
  for (int y = 0; y < 7; ++y) paint(9, y, 0);             // and up the east side
  for (int x = 3; x < 7; ++x)
    for (int y = 2; y < 6; ++y) paint(x, y, 2);           // a rock field in the middle
  paint(9, 6, 3);
  w.goal = Cell{9, 6};
  w.starts = {Cell{0, 3}};
  w.true_weights = Eigen::VectorXd(4);
  w.true_weights << -1.0, -1.0, -10.0, 10.0;
  return w;
}

uint64_t Digest(const GridWorld& world) {
  Json j = ScenarioToJson(world);
  j.erase("name");
  j.erase("description");
  j["world"].erase("true_weights");
  const std::string text = engine::DumpJson(j["world"]);
  engine::Fnv1a hash;
  hash.AddBytes(text);
  return hash.Value();
}

// ---------------------------------------------------------------------------------------------
// files

namespace {
Json CellJson(Cell c) { return Json::array({c.x, c.y}); }

Cell CellFrom(const JsonCursor& j, const GridWorld& world) {
  if (!j.raw().is_array() || j.raw().size() != 2) j.Fail("a cell [x, y]");
  const int x = static_cast<int>(j.At(0).Int(INT32_MIN, INT32_MAX));
  const int y = static_cast<int>(j.At(1).Int(INT32_MIN, INT32_MAX));
  if (!world.Contains({x, y}))
    j.Fail("a cell on the " + std::to_string(world.width) + "×" + std::to_string(world.height) + " grid");
  return {x, y};
}

std::string ColorHex(uint32_t abgr) {
  char buf[10];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", abgr & 0xff, (abgr >> 8) & 0xff, (abgr >> 16) & 0xff);
  return buf;
}

uint32_t ColorFrom(const JsonCursor& j) {
  const std::string s = j.String();
  unsigned r, g, b;
  if (s.size() != 7 || s[0] != '#' || std::sscanf(s.c_str() + 1, "%2x%2x%2x", &r, &g, &b) != 3)
    j.Fail("a colour \"#rrggbb\"");
  return 0xff000000u | (b << 16) | (g << 8) | r;
}
}  // namespace

Json ScenarioToJson(const GridWorld& world) {
  Json terrains = Json::array();
  for (const TerrainType& t : world.terrains)
    terrains.push_back({{"name", t.name}, {"color", ColorHex(t.color)}});
  // terrain map as rows of characters, north row first, so a file reads like the picture
  Json rows = Json::array();
  for (int y = world.height - 1; y >= 0; --y) {
    Json row = Json::array();
    for (int x = 0; x < world.width; ++x) row.push_back(world.TerrainAt({x, y}));
    rows.push_back(std::move(row));
  }
  Json w{{"width", world.width},
         {"height", world.height},
         {"actions", world.num_actions},
         {"slip", world.slip},
         {"gamma", world.gamma},
         {"terrains", terrains},
         {"terrain", rows},
         {"features", {{"terrain", world.terrain_features}, {"macro_cell", world.macro_cell}}},
         {"goal", world.goal ? CellJson(*world.goal) : Json(nullptr)},
         {"goal_terminal", world.goal_terminal}};
  Json starts = Json::array();
  for (const Cell& c : world.starts) starts.push_back(CellJson(c));
  w["starts"] = starts;
  if (world.true_weights.size())
    w["true_weights"] = std::vector<double>(world.true_weights.data(),
                                            world.true_weights.data() + world.true_weights.size());
  return Json{{"format", kScenarioFormat},
              {"version", kVersion},
              {"task", "gridworld"},
              {"name", world.name},
              {"description", world.description},
              {"world", w}};
}

GridWorld ScenarioFromJson(const JsonCursor& root) {
  engine::CheckHeader(root, kScenarioFormat, kVersion);
  const JsonCursor task = root["task"];
  if (task.String() != "gridworld") task.Fail("a known task (\"gridworld\")");
  GridWorld world;
  if (auto n = root.Find("name")) world.name = n->String();
  if (auto d = root.Find("description")) world.description = d->String();
  const JsonCursor w = root["world"];
  world.width = static_cast<int>(w["width"].Int(1, kMaxSide));
  world.height = static_cast<int>(w["height"].Int(1, kMaxSide));
  if (int64_t{world.width} * world.height > kMaxCells)
    throw engine::JsonFormatError{w.pointer(), std::to_string(world.width) + " × " + std::to_string(world.height) +
                                                   " cells, more than the limit of " + std::to_string(kMaxCells) +
                                                   " (1024 × 1024; docs/file-formats.md, Limits)"};
  world.num_actions = static_cast<int>(w["actions"].Int(4, 5));
  world.slip = w["slip"].Number(0.0, 1.0);
  world.gamma = w["gamma"].Number(0.0, 0.999999999);

  const JsonCursor terrains = w["terrains"];
  const size_t nt = terrains.ArraySize();
  if (nt == 0 || nt > 255) terrains.Fail("1 to 255 terrain types");
  world.terrains.clear();
  std::set<std::string> seen;
  for (size_t i = 0; i < nt; ++i) {
    const JsonCursor t = terrains.At(i);
    TerrainType type{t["name"].String(), 0xff808080};
    if (type.name.empty() || !seen.insert(type.name).second) t["name"].Fail("a non-empty, unique terrain name");
    if (auto c = t.Find("color")) type.color = ColorFrom(*c);
    world.terrains.push_back(type);
  }

  const JsonCursor rows = w["terrain"];
  if (rows.ArraySize() != static_cast<size_t>(world.height))
    rows.Fail(std::to_string(world.height) + " rows (the world's height)");
  world.terrain.assign(world.NumCells(), 0);
  for (int r = 0; r < world.height; ++r) {
    const JsonCursor row = rows.At(r);
    if (row.ArraySize() != static_cast<size_t>(world.width))
      row.Fail(std::to_string(world.width) + " cells (the world's width)");
    const int y = world.height - 1 - r;
    for (int x = 0; x < world.width; ++x) {
      const JsonCursor cell = row.At(x);
      if (!cell.raw().is_number_integer() || cell.raw().get<int64_t>() < 0 ||
          cell.raw().get<int64_t>() >= static_cast<int64_t>(nt))
        cell.Fail("a terrain id in [0, " + std::to_string(nt) + ")");
      world.terrain[world.StateOf({x, y})] = static_cast<uint8_t>(cell.raw().get<int64_t>());
    }
  }
  const JsonCursor features = w["features"];
  world.terrain_features = features["terrain"].Bool();
  world.macro_cell = static_cast<int>(features["macro_cell"].Int(0, kMaxSide));
  if (world.NumFeatures() == 0) features.Fail("terrain features or macro-cells (the world has no features)");
  if (auto g = w.Find("goal")) world.goal = CellFrom(*g, world);
  if (auto gt = w.Find("goal_terminal")) world.goal_terminal = gt->Bool();
  if (auto starts = w.Find("starts")) {
    for (size_t i = 0; i < starts->ArraySize(); ++i) world.starts.push_back(CellFrom(starts->At(i), world));
  }
  if (auto tw = w.Find("true_weights")) {
    const size_t k = tw->ArraySize();
    if (k != static_cast<size_t>(world.NumFeatures()))
      tw->Fail(std::to_string(world.NumFeatures()) + " weights, one per feature");
    world.true_weights.resize(static_cast<Eigen::Index>(k));
    for (size_t i = 0; i < k; ++i) world.true_weights[static_cast<Eigen::Index>(i)] = tw->At(i).Number();
  }
  if (Status st = world.Validate(); !st) throw JsonFormatError{w.pointer(), st.error().message};
  return world;
}

Status SaveScenario(const std::string& path, const GridWorld& world) {
  if (Status st = world.Validate(); !st) return Error{path + ": not saved: " + st.error().message};
  return engine::SaveJson(path, ScenarioToJson(world));
}

Result<GridWorld> LoadScenario(const std::string& path) {
  GridWorld world;
  Status st = engine::LoadJsonDocument(path, [&](const JsonCursor& root) { world = ScenarioFromJson(root); });
  if (!st) return st.error();
  return world;
}

Json DemonstrationsToJson(const GridWorld& world, const DemonstrationSet& demos) {
  Json list = Json::array();
  for (const engine::Trajectory& tr : demos.trajectories) {
    Json cells = Json::array();
    for (StateId s : tr.states) cells.push_back(CellJson(world.CellOf(s)));
    Json actions = Json::array();
    for (engine::ActionId a : tr.actions) actions.push_back(ActionNames()[a]);
    list.push_back({{"cells", cells}, {"actions", actions}});
  }
  return Json{{"format", kDemoFormat},
              {"version", kVersion},
              {"task", "gridworld"},
              {"scenario", world.name},
              {"scenario_digest", Hex(Digest(world))},
              {"source", demos.source},
              {"demonstrations", list}};
}

Status SaveDemonstrations(const std::string& path, const GridWorld& world,
                          const DemonstrationSet& demos) {
  return engine::SaveJson(path, DemonstrationsToJson(world, demos));
}

Result<DemonstrationSet> LoadDemonstrations(const std::string& path, const GridWorld& world,
                                            std::string* warning) {
  DemonstrationSet demos;
  std::string digest;
  Status st = engine::LoadJsonDocument(path, [&](const JsonCursor& root) {
    engine::CheckHeader(root, kDemoFormat, kVersion);
    const JsonCursor task = root["task"];
    if (task.String() != "gridworld") task.Fail("\"gridworld\" (the scenario's task)");
    if (auto s = root.Find("source")) demos.source = s->String();
    if (auto d = root.Find("scenario_digest")) digest = d->String();
    const JsonCursor list = root["demonstrations"];
    // bounded before any step is read (docs/file-formats.md, Limits)
    const size_t m = list.ArraySizeAtMost(kMaxDemonstrations, "demonstrations");
    for (size_t i = 0; i < m; ++i) {
      const JsonCursor item = list.At(i);
      const JsonCursor cells = item["cells"];
      const size_t n = cells.ArraySizeAtMost(kMaxDemonstrationSteps, "steps");
      if (n == 0) cells.Fail("at least one cell (the demonstration is empty)");
      engine::Trajectory tr;
      for (size_t t = 0; t < n; ++t) {
        const JsonCursor cj = cells.At(t);
        const Cell c = CellFrom(cj, world);
        if (t > 0) {
          const Cell prev = world.CellOf(tr.states.back());
          if (world.goal && world.goal_terminal && prev == *world.goal)
            cj.Fail("no step after the terminal goal");
          bool reachable = false;
          for (int a = 0; a < world.num_actions; ++a) reachable |= world.Move(prev, a) == c;
          if (!reachable) cj.Fail("a cell one move from [" + std::to_string(prev.x) + ", " +
                                  std::to_string(prev.y) + "]");
        }
        tr.states.push_back(world.StateOf(c));
      }
      if (auto actions = item.Find("actions")) {
        const size_t na = actions->ArraySize();
        if (na != 0 && na != n && na + 1 != n)
          actions->Fail(std::to_string(n) + " or " + std::to_string(n - 1) + " actions (one per step)");
        for (size_t t = 0; t < na; ++t) {
          const JsonCursor aj = actions->At(t);
          const std::string name = aj.String();
          int a = -1;
          for (int k = 0; k < world.num_actions; ++k)
            if (ActionNames()[k] == name) a = k;
          if (a < 0) aj.Fail("an action of this world (east, north, west, south" +
                             std::string(world.num_actions == 5 ? ", stay)" : ")"));
          if (world.slip == 0.0 && t + 1 < n &&
              world.Move(world.CellOf(tr.states[t]), a) != world.CellOf(tr.states[t + 1]))
            aj.Fail("the action that leads to the next cell (the world has no slip)");
          tr.actions.push_back(a);
        }
      }
      demos.trajectories.push_back(std::move(tr));
    }
  });
  if (!st) return st.error();
  if (!digest.empty()) {
    demos.scenario_digest = std::strtoull(digest.c_str(), nullptr, 16);
    if (warning && digest != Hex(Digest(world)))
      *warning = path + ": recorded in a different version of the scenario (digest " + digest +
                 ", scenario " + Hex(Digest(world)) + ")";
  }
  return demos;
}

}  // namespace apprentice::tasks::gridworld
