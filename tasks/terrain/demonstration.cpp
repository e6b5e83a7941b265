#include "tasks/terrain/demonstration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/assert.h"
#include "engine/json_io.h"
#include "engine/rng.h"
#include "tasks/terrain/planner.h"

namespace apprentice::tasks::terrain {

using engine::Json;
using engine::JsonCursor;

namespace {
constexpr const char* kFormat = "apprentice.terrain-demo";

std::string CellText(CellIndex c) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "(%d, %d)", c.i, c.j);
  return buf;
}

// the label's problem, or "" when it is fine
std::string LabelProblem(const FootstepLabel& l, int radius, const HeightMap& map) {
  if (l.leg < 0 || l.leg > 3) return "leg " + std::to_string(l.leg) + " is not 0..3 (LF, RF, LH, RH)";
  if (!map.Inside(l.nominal.i, l.nominal.j)) return "nominal cell " + CellText(l.nominal) + " is off the map";
  if (!map.Inside(l.chosen.i, l.chosen.j)) return "chosen cell " + CellText(l.chosen) + " is off the map";
  if (std::abs(l.chosen.i - l.nominal.i) > radius || std::abs(l.chosen.j - l.nominal.j) > radius)
    return "chosen cell " + CellText(l.chosen) + " is outside its search area (nominal " + CellText(l.nominal) + " ± " +
           std::to_string(radius) + " cells)";
  return "";
}

std::string PointProblem(Point p, const HeightMap& map) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) return "is not a finite point";
  if (!map.Contains(p)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "(%.3f, %.3f) m is off the map (0...%.3f x 0...%.3f m)", p.x, p.y, map.WidthMetres(),
                  map.HeightMetres());
    return buf;
  }
  return "";
}

std::vector<Point> ReadWaypoints(const JsonCursor& path, const HeightMap& map) {
  std::vector<Point> out;
  for (size_t k = 0; k < path.ArraySize(); ++k) {
    const JsonCursor p = path.At(k);
    if (p.ArraySize() != 2) p.Fail("a waypoint [x, y] in metres");
    const Point pt{p.At(0).Number(), p.At(1).Number()};
    if (const std::string why = PointProblem(pt, map); !why.empty()) p.Fail("a waypoint on the map; " + why);
    out.push_back(pt);
  }
  return out;
}

void ReadDemo(const JsonCursor& root, const HeightMap& map, Demonstration* d) {
  engine::CheckHeader(root, kFormat, 1);
  if (auto t = root.Find("terrain")) d->terrain = t->String();
  d->search_radius = static_cast<int>(root["search_radius"].Int(1, 32));
  const JsonCursor path = root["body_path"];
  // counts bounded before anything is read: labelling and the features grow with them
  if (path.ArraySizeAtMost(kMaxWaypoints, "waypoints") < 2) path.Fail("at least 2 waypoints [x, y] in metres");
  d->body_path = ReadWaypoints(path, map);
  if (auto walk = root.Find("label_path")) {
    walk->ArraySizeAtMost(kMaxWaypoints, "waypoints");
    if (walk->ArraySize() == 1) walk->Fail("no waypoint (the body path) or at least 2 waypoints [x, y] in metres");
    d->label_path = ReadWaypoints(*walk, map);
  }
  const JsonCursor labels = root["labels"];
  labels.ArraySizeAtMost(kMaxLabels, "labels");
  for (size_t k = 0; k < labels.ArraySize(); ++k) {
    const JsonCursor l = labels.At(k);
    FootstepLabel fl;
    fl.step = static_cast<int>(l["step"].Int(0, 1000000));
    fl.leg = static_cast<int>(l["leg"].Int(0, 3));
    auto cell = [](const JsonCursor& c) {
      if (c.ArraySize() != 2) c.Fail("a cell [i, j]");
      return CellIndex{static_cast<int>(c.At(0).Int(-1000000, 1000000)), static_cast<int>(c.At(1).Int(-1000000, 1000000))};
    };
    fl.nominal = cell(l["nominal"]);
    fl.chosen = cell(l["chosen"]);
    if (const std::string why = LabelProblem(fl, d->search_radius, map); !why.empty()) l.Fail("a label inside its area; " + why);
    d->labels.push_back(fl);
  }
}
}  // namespace

Status ValidateDemonstration(const Demonstration& demo, const HeightMap& map) {
  if (demo.body_path.size() < 2) return Error{"demonstration: the body path needs at least 2 waypoints"};
  for (size_t k = 0; k < demo.body_path.size(); ++k)
    if (const std::string why = PointProblem(demo.body_path[k], map); !why.empty())
      return Error{"demonstration: body path waypoint " + std::to_string(k) + " " + why};
  if (demo.label_path.size() == 1) return Error{"demonstration: the label path needs no waypoint or at least 2"};
  for (size_t k = 0; k < demo.label_path.size(); ++k)
    if (const std::string why = PointProblem(demo.label_path[k], map); !why.empty())
      return Error{"demonstration: label path waypoint " + std::to_string(k) + " " + why};
  if (demo.search_radius < 1 || demo.search_radius > 32) return Error{"demonstration: search radius must be 1..32 cells"};
  for (size_t k = 0; k < demo.labels.size(); ++k)
    if (const std::string why = LabelProblem(demo.labels[k], demo.search_radius, map); !why.empty())
      return Error{"demonstration: label " + std::to_string(k) + ": " + why};
  return Status::Ok();
}

Result<Demonstration> ParseDemonstration(const std::string& text, const std::string& name, const HeightMap& map) {
  Demonstration d;
  Status st = engine::LoadJsonText(text, name, [&](const JsonCursor& root) { ReadDemo(root, map, &d); });
  if (!st) return st.error();
  return d;
}

Result<Demonstration> LoadDemonstration(const std::string& path, const HeightMap& map) {
  Demonstration d;
  Status st = engine::LoadJsonDocument(path, [&](const JsonCursor& root) { ReadDemo(root, map, &d); });
  if (!st) return st.error();
  return d;
}

const std::vector<Point>& LabelWalk(const Demonstration& demo) {
  return demo.label_path.empty() ? demo.body_path : demo.label_path;
}

std::string SerializeDemonstration(const Demonstration& d) {
  auto waypoints = [](const std::vector<Point>& points) {
    Json path = Json::array();
    for (const Point& p : points) path.push_back({std::round(p.x * 1e4) / 1e4, std::round(p.y * 1e4) / 1e4});
    return path;
  };
  Json labels = Json::array();
  for (const FootstepLabel& l : d.labels)
    labels.push_back(Json{{"step", l.step},
                          {"leg", l.leg},
                          {"leg_name", LegName(l.leg)},
                          {"nominal", {l.nominal.i, l.nominal.j}},
                          {"chosen", {l.chosen.i, l.chosen.j}}});
  Json doc{{"format", kFormat}, {"version", 1}, {"terrain", d.terrain}, {"search_radius", d.search_radius},
           {"body_path", waypoints(d.body_path)}};
  if (!d.label_path.empty()) doc["label_path"] = waypoints(d.label_path);
  doc["labels"] = labels;
  return engine::FormatJson(doc);
}

Status SaveDemonstration(const std::string& path, const Demonstration& demo, const HeightMap& map) {
  if (Status st = ValidateDemonstration(demo, map); !st) return Error{path + ": not saved: " + st.error().message};
  return engine::WriteFileAtomic(path, SerializeDemonstration(demo));
}

LabelSession::LabelSession(const QuadrupedParams& q, const HeightMap& map, std::vector<Point> body_path)
    : q_(q), map_(&map), body_path_(std::move(body_path)) {
  steps_ = SteppingSequence(q_, map, BodyPath(body_path_));
  chosen_.resize(steps_.size());
}

const NominalStep& LabelSession::Current() const {
  APPRENTICE_ASSERT(!Finished());
  return steps_[index_];
}

Status LabelSession::Label(CellIndex cell) {
  if (Finished()) return Error{"labelling: every step has been visited"};
  FootstepLabel l{steps_[index_].index, steps_[index_].leg, steps_[index_].nominal, cell};
  if (const std::string why = LabelProblem(l, q_.search_radius, *map_); !why.empty()) return Error{"labelling: " + why};
  chosen_[index_++] = cell;
  return Status::Ok();
}

bool LabelSession::Skip() {
  if (Finished()) return false;
  chosen_[index_++].reset();
  return true;
}

bool LabelSession::Undo() {
  if (index_ == 0) return false;
  chosen_[--index_].reset();
  return true;
}

size_t LabelSession::NumLabels() const {
  return static_cast<size_t>(std::count_if(chosen_.begin(), chosen_.end(), [](const auto& c) { return c.has_value(); }));
}

Demonstration LabelSession::ToDemonstration(const std::string& terrain) const {
  Demonstration d;
  d.terrain = terrain;
  d.body_path = body_path_;
  d.search_radius = q_.search_radius;
  for (size_t k = 0; k < steps_.size(); ++k)
    if (chosen_[k]) d.labels.push_back({steps_[k].index, steps_[k].leg, steps_[k].nominal, *chosen_[k]});
  return d;
}

std::vector<double> JudgeScoreMap(const QuadrupedParams& q, const HeightMap& map) {
  // the ground under a level body: the mean over a 31 × 31 window (summed-area table)
  const int w = map.width, h = map.height;
  std::vector<double> s(static_cast<size_t>(w + 1) * (h + 1), 0.0);
  auto idx = [&](int i, int j) { return static_cast<size_t>(i + (w + 1) * j); };
  for (int j = 0; j < h; ++j) {
    double row = 0;
    for (int i = 0; i < w; ++i) {
      row += map.At(i, j);
      s[idx(i + 1, j + 1)] = s[idx(i + 1, j)] + row;
    }
  }
  std::vector<double> out(static_cast<size_t>(w) * h);
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const int i0 = std::max(0, i - 15), j0 = std::max(0, j - 15), i1 = std::min(w, i + 16), j1 = std::min(h, j + 16);
      const double ground = (s[idx(i1, j1)] - s[idx(i0, j1)] - s[idx(i1, j0)] + s[idx(i0, j0)]) / ((i1 - i0) * (j1 - j0));
      out[static_cast<size_t>(i + w * j)] = JudgeSurface(q, map, {i, j}, ground, 0.0).score;
    }
  return out;
}

Result<Demonstration> TeacherDemonstration(const QuadrupedParams& q, const HeightMap& map, const BodyGrid& grid,
                                           Point start, Point goal, const TeacherOptions& options) {
  if (!map.Contains(start) || !map.Contains(goal)) return Error{"teacher: start or goal off the map"};
  // body level: mean judge score over the footprint of each lattice cell
  const std::vector<double> score = JudgeScoreMap(q, map);
  std::vector<double> cost(static_cast<size_t>(grid.width * grid.height));
  constexpr int kFootprint = 10;
  for (int b = 0; b < grid.height; ++b)
    for (int a = 0; a < grid.width; ++a) {
      const int ci = a * grid.stride + grid.stride / 2, cj = b * grid.stride + grid.stride / 2;
      double sum = 0;
      int n = 0;
      for (int j = std::max(0, cj - kFootprint); j <= std::min(map.height - 1, cj + kFootprint); ++j)
        for (int i = std::max(0, ci - kFootprint); i <= std::min(map.width - 1, ci + kFootprint); ++i) {
          sum += score[static_cast<size_t>(i + map.width * j)];
          ++n;
        }
      cost[static_cast<size_t>(grid.Index(a, b))] = 1.0 + 4.0 * sum / n;
    }
  Result<BodyPlan> plan = PlanBodyPath(grid, cost, 0.05, grid.CellOf(start), grid.CellOf(goal));
  if (!plan) return Error{"teacher: " + plan.error().message};
  Demonstration d;
  d.terrain = map.name;
  d.search_radius = q.search_radius;
  for (size_t k = 0; k < plan->path.size(); k += 4) d.body_path.push_back(grid.CenterOf(plan->path[k]));
  if ((plan->path.size() - 1) % 4 != 0) d.body_path.push_back(grid.CenterOf(plan->path.back()));
  // footstep level: the steps to label, then the best foothold of each area (judge score + noise)
  const size_t num_labels = static_cast<size_t>(std::max(0, options.num_labels));
  std::vector<size_t> chosen_steps;
  std::vector<NominalStep> steps;
  if (options.placement == LabelPlacement::kFixedSpacing) {
    // a straight walk with fixed-spaced foot placements: every `spacing`-th step, centred on the
    // walk (the last four steps, the feet closing up at the goal, left out); a spacing that is not
    // a multiple of the gait's 4 steps, so the labels go round all four legs
    d.label_path = {start, goal};
    steps = SteppingSequence(q, map, BodyPath(d.label_path));
    const size_t walking = steps.size() > 4 ? steps.size() - 4 : steps.size();
    const size_t n = std::min(num_labels, walking);
    size_t spacing = n > 1 ? (walking - 1) / (n - 1) : 1;
    if (spacing % 4 == 0) --spacing;
    spacing = std::max<size_t>(spacing, 1);
    const size_t first = n > 0 ? (walking - 1 - spacing * (n - 1)) / 2 : 0;
    for (size_t m = 0; m < n; ++m) chosen_steps.push_back(first + m * spacing);
  } else {
    // the steps of the body path whose nominal foothold the judge scores worst; the others are skipped
    steps = SteppingSequence(q, map, BodyPath(d.body_path));
    std::vector<std::pair<double, size_t>> worst;
    for (size_t k = 0; k < steps.size(); ++k)
      worst.push_back({-JudgeFoothold(q, map, steps[k].pose, steps[k].leg, steps[k].nominal).score, k});
    std::stable_sort(worst.begin(), worst.end());
    worst.resize(std::min(worst.size(), num_labels));
    for (const auto& [score, k] : worst) chosen_steps.push_back(k);
    std::sort(chosen_steps.begin(), chosen_steps.end());
  }
  engine::Rng rng(options.seed);
  for (size_t k : chosen_steps) {
    const NominalStep& st = steps[k];
    FootstepLabel l;
    l.step = st.index;
    l.leg = st.leg;
    l.nominal = st.nominal;
    double best = 1e300;
    for (int dj = -q.search_radius; dj <= q.search_radius; ++dj)
      for (int di = -q.search_radius; di <= q.search_radius; ++di) {
        const CellIndex c{st.nominal.i + di, st.nominal.j + dj};
        const double noise = rng.Uniform() * options.noise;
        if (!map.Inside(c.i, c.j)) continue;
        const FootholdVerdict v = JudgeFoothold(q, map, st.pose, st.leg, c);
        if (v.reach > q.max_reach) continue;
        if (v.score + noise < best) {
          best = v.score + noise;
          l.chosen = c;
        }
      }
    if (best < 1e300) d.labels.push_back(l);
  }
  return d;
}

}  // namespace apprentice::tasks::terrain
