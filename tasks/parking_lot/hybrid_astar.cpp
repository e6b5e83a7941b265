#include "tasks/parking_lot/hybrid_astar.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <queue>

namespace apprentice::tasks::parking {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * std::numbers::pi;
// the largest ratio of the octile to the Euclidean distance: at 22.5°, cos + (√2 − 1) sin = 1/cos 22.5°
const double kOctileRatio = (1.0 + (std::numbers::sqrt2 - 1.0) * std::tan(std::numbers::pi / 8)) *
                            std::cos(std::numbers::pi / 8);

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// a search node: a continuous pose reached by one primitive from its parent
struct Node {
  Pose pose;
  double g = 0.0;
  double h = 0.0;
  int parent = -1;
  int steer = 0;         // index of the primitive's curvature
  bool reverse = false;  // the direction of the edge that reached this node
  bool has_edge = false; // false for the start
  double kappa = 0.0;    // curvature Δθ/s of that edge, as FeatureMap computes it
  bool closed = false;
};

struct OpenEntry {
  double f;
  int node;
  bool operator<(const OpenEntry& o) const {  // std::priority_queue is a max-heap
    if (f != o.f) return f > o.f;
    return node > o.node;
  }
};

// the junction terms the features see between two edges: one cusp if the direction flips, the
// curvature jump |κ − κ_prev| (raw units, like FeatureMap::Raw)
void AddJunction(Eigen::VectorXd& raw, const Node& from, bool reverse, double kappa) {
  if (!from.has_edge) return;
  if (from.reverse != reverse) raw[kCusps] += 1.0;
  raw[kCurvatureChange] += std::abs(kappa - from.kappa);
}

// the first moving step's curvature and direction of a sampled path (as FeatureMap::Raw sees it)
bool FirstStep(const Path& p, bool* reverse, double* kappa, bool last) {
  const size_t n = p.size();
  for (size_t k = 1; k < n; ++k) {
    const size_t i = last ? n - k : k;
    const Pose& a = p[i - 1].pose;
    const Pose& b = p[i].pose;
    const double chord = std::hypot(b.x - a.x, b.y - a.y);
    if (chord < 1e-9) continue;
    const double half = 0.5 * WrapAngle(b.theta - a.theta);
    const double s = std::abs(half) > 1e-9 ? chord * half / std::sin(half) : chord;
    *reverse = p[i].reverse;
    *kappa = 2.0 * half / s;
    return true;
  }
  return false;
}

}  // namespace

// ---- the centre's distance grid ----

CentreDistanceGrid::CentreDistanceGrid(const LotPlanner& planner, const Pose& goal) {
  const DistanceField& field = planner.checker().field();
  origin_ = field.origin();
  resolution_ = field.resolution();
  columns_ = field.columns();
  rows_ = field.rows();
  dist_.assign(static_cast<size_t>(columns_) * rows_, kInf);
  const double need = 0.5 * planner.lot().car.width - resolution_ / std::numbers::sqrt2 - 1e-9;
  std::vector<char> open(dist_.size());
  for (int j = 0; j < rows_; ++j)
    for (int i = 0; i < columns_; ++i) open[static_cast<size_t>(j) * columns_ + i] = field.Sample(i, j) >= need;
  const int source = Nearest(goal.Position());
  if (source < 0 || !open[static_cast<size_t>(source)]) return;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  dist_[static_cast<size_t>(source)] = 0.0;
  queue.push({0.0, source});
  const int di[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  const int dj[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (!queue.empty()) {
    const auto [d, n] = queue.top();
    queue.pop();
    if (d > dist_[static_cast<size_t>(n)]) continue;
    const int i = n % columns_, j = n / columns_;
    for (int k = 0; k < 8; ++k) {
      const int a = i + di[k], b = j + dj[k];
      if (a < 0 || b < 0 || a >= columns_ || b >= rows_) continue;
      const int m = b * columns_ + a;
      if (!open[static_cast<size_t>(m)]) continue;
      const double nd = d + resolution_ * (k < 4 ? 1.0 : std::numbers::sqrt2);
      if (nd < dist_[static_cast<size_t>(m)]) {
        dist_[static_cast<size_t>(m)] = nd;
        queue.push({nd, m});
      }
    }
  }
}

int CentreDistanceGrid::Nearest(const Vec2& p) const {
  const int i = static_cast<int>(std::lround((p.x() - origin_.x()) / resolution_));
  const int j = static_cast<int>(std::lround((p.y() - origin_.y()) / resolution_));
  if (i < 0 || j < 0 || i >= columns_ || j >= rows_) return -1;
  return j * columns_ + i;
}

double CentreDistanceGrid::LowerBound(const Vec2& p) const {
  const int n = Nearest(p);
  if (n < 0) return kInf;
  const double d = dist_[static_cast<size_t>(n)];
  if (d == kInf) return kInf;
  return std::max(0.0, d / kOctileRatio - 2.0 * std::numbers::sqrt2 * resolution_);
}

bool CentreDistanceGrid::Unreachable(const Vec2& p) const {
  const int n = Nearest(p);
  return n < 0 || dist_[static_cast<size_t>(n)] == kInf;
}

// ---- hybrid A* ----

Result<PlanResult> PlanHybridAStar(const LotPlanner& planner, const Eigen::VectorXd& c,
                                   const PlannerOptions& options) {
  const auto started = std::chrono::steady_clock::now();
  const HybridAStarOptions& opt = options.lattice;
  const Lot& lot = planner.lot();
  const FeatureMap& features = planner.features();
  const double rho = lot.car.min_turn_radius;
  const DemonstrationLoss* loss = options.loss;
  const double loss_weight = loss ? options.loss_weight : 0.0;
  // a metre costs at least c_length − loss_weight (normalised by L_ref)
  const double length_weight = (c[kLength] - loss_weight) / features.scales().length;
  const Pose start = lot.start;
  const Pose goal = lot.goals[static_cast<size_t>(options.goal)].pose;
  // the poses that park in the spot: nose first, and (either_end) rear first
  std::vector<Pose> goal_poses{goal};
  if (options.either_end) goal_poses.push_back({goal.x, goal.y, WrapAngle(goal.theta + std::numbers::pi)});
  const CentreDistanceGrid& grid = planner.GoalDistance(options.goal);
  const ReedsSheppCurves curves(rho);
  const double step = options.sample_step;

  // the closed set: cells of opt.cell × opt.cell × 2π/heading_bins, and the direction
  const auto [lo, hi] = lot.Bounds();
  const int cols = static_cast<int>(std::ceil((hi.x() - lo.x()) / opt.cell)) + 1;
  const int rows = static_cast<int>(std::ceil((hi.y() - lo.y()) / opt.cell)) + 1;
  const int bins = opt.heading_bins;
  auto key = [&](const Pose& p, bool reverse) -> int64_t {
    const int i = std::clamp(static_cast<int>(std::floor((p.x - lo.x()) / opt.cell)), 0, cols - 1);
    const int j = std::clamp(static_cast<int>(std::floor((p.y - lo.y()) / opt.cell)), 0, rows - 1);
    double t = std::fmod(p.theta, kTwoPi);
    if (t < 0) t += kTwoPi;
    const int k = std::min(bins - 1, static_cast<int>(t / kTwoPi * bins));
    return ((static_cast<int64_t>(j) * cols + i) * bins + k) * 2 + (reverse ? 1 : 0);
  };
  std::vector<int32_t> slot(static_cast<size_t>(cols) * rows * bins * 2, -1);

  // the Reeds–Shepp term can be skipped far from the goal (a max of fewer lower bounds is still a
  // lower bound; OMPL's Reeds–Shepp length is trigonometry-heavy)
  const double rs_radius = opt.rs_heuristic_radius;
  auto heuristic = [&](const Pose& p) {
    double bound = grid.LowerBound(p.Position());
    if (bound < rs_radius) {
      double rs = kInf;  // the nearer of the parking poses
      for (const Pose& g : goal_poses) rs = std::min(rs, curves.Length(p, g));
      bound = std::max(bound, rs);
    }
    return length_weight * bound;
  };

  // the primitives in the body frame: arc length opt.step at curvature index s, forward and
  // reverse, sampled every ≤ step (offsets dx, dy along and across the heading, and dθ)
  const int half_steers = opt.steers / 2;
  const int samples = std::max(1, static_cast<int>(std::ceil(opt.step / step)));
  std::vector<std::array<double, 3>> offsets(static_cast<size_t>(2 * opt.steers * samples));
  for (int dir = 0; dir < 2; ++dir)
    for (int s = 0; s < opt.steers; ++s) {
      const double kappa = static_cast<double>(s - half_steers) / half_steers / rho;
      const double sigma = dir == 1 ? -1.0 : 1.0;
      for (int k = 1; k <= samples; ++k) {
        const double u = opt.step * k / samples;
        const double dt = sigma * kappa * u;
        auto& o = offsets[static_cast<size_t>((dir * opt.steers + s) * samples + k - 1)];
        if (std::abs(kappa) < 1e-12) {
          o = {sigma * u, 0.0, 0.0};
        } else {
          o = {std::sin(dt) / kappa, (1.0 - std::cos(dt)) / kappa, dt};
        }
      }
    }
  auto primitive = [&](const Pose& from, int s, bool reverse) {
    const double cs = std::cos(from.theta), sn = std::sin(from.theta);
    Path p;
    p.reserve(static_cast<size_t>(samples) + 1);
    p.push_back({from, false});
    const size_t base = static_cast<size_t>(((reverse ? 1 : 0) * opt.steers + s) * samples);
    for (int k = 0; k < samples; ++k) {
      const auto& o = offsets[base + static_cast<size_t>(k)];
      p.push_back({{from.x + cs * o[0] - sn * o[1], from.y + sn * o[0] + cs * o[1], from.theta + o[2]}, reverse});
    }
    return p;
  };
  // c · φ of an edge from node `from` (its samples and the junction terms)
  auto edge_cost = [&](const Node& from, const Path& edge, double* kappa_out, bool* reverse_out) {
    Eigen::VectorXd raw = features.Raw(edge);
    bool rev = false;
    double kappa = 0.0;
    if (FirstStep(edge, &rev, &kappa, false)) AddJunction(raw, from, rev, kappa);
    if (kappa_out && FirstStep(edge, &rev, &kappa, true)) {
      *kappa_out = kappa;
      *reverse_out = rev;
    }
    return c.dot(features.Normalise(raw)) - (loss ? loss_weight * loss->Compute(edge) : 0.0);
  };

  std::vector<Node> nodes;
  nodes.reserve(4096);
  std::priority_queue<OpenEntry> open;
  Node root;
  root.pose = start;
  root.h = heuristic(start);
  nodes.push_back(root);
  slot[static_cast<size_t>(key(start, false))] = 0;
  open.push({root.h, 0});

  double best = kInf;      // the incumbent: a node and its analytic shot to the goal
  int best_node = -1;
  Path best_shot;
  int expansions = 0;
  bool exhausted = false, timed_out = false;
  auto try_shot = [&](int n) {
    const Node& node = nodes[static_cast<size_t>(n)];
    if (node.g + node.h >= best) return;
    for (const Pose& g : goal_poses) {
      Path shot = curves.Sample(node.pose, g, step);
      const double cost = node.g + edge_cost(node, shot, nullptr, nullptr);
      if (cost >= best || !planner.PathIsFree(shot)) continue;
      best = cost;
      best_node = n;
      best_shot = std::move(shot);
    }
  };

  while (true) {
    if (open.empty()) {
      exhausted = true;
      break;
    }
    if (open.top().f >= best - 1e-12 * std::abs(best)) break;  // nothing left can beat the incumbent
    // one budget; without any path yet, up to extra_budgets more (the search goes on)
    if (expansions >= opt.expansions * (best_node >= 0 ? 1 : 1 + std::max(0, options.extra_budgets))) break;
    if (options.time_limit > 0 && Seconds(started) >= options.time_limit) {
      timed_out = true;
      break;
    }
    const OpenEntry top = open.top();
    open.pop();
    Node& cur = nodes[static_cast<size_t>(top.node)];
    if (cur.closed || top.f > cur.g + cur.h) continue;  // stale entry
    cur.closed = true;
    ++expansions;
    const double to_goal = std::hypot(cur.pose.x - goal.x, cur.pose.y - goal.y);
    if (to_goal <= opt.analytic_radius || (expansions - 1) % opt.analytic_every == 0) try_shot(top.node);
    const Node parent = nodes[static_cast<size_t>(top.node)];  // copy: nodes may reallocate
    for (int dir = 0; dir < 2; ++dir) {
      const bool reverse = dir == 1;
      for (int s = 0; s < opt.steers; ++s) {
        const Path edge = primitive(parent.pose, s, reverse);
        const Pose& end = edge.back().pose;
        const int64_t k = key(end, reverse);
        const int32_t existing = slot[static_cast<size_t>(k)];
        if (existing >= 0 && nodes[static_cast<size_t>(existing)].closed) continue;
        double kappa = 0.0;
        bool rev = reverse;
        const double g = parent.g + edge_cost(parent, edge, &kappa, &rev);
        if (existing >= 0 && g >= nodes[static_cast<size_t>(existing)].g) continue;
        if (!planner.PathIsFree(edge)) continue;
        Node child;
        child.pose = end;
        child.g = g;
        child.parent = top.node;
        child.steer = s;
        child.reverse = reverse;
        child.has_edge = true;
        child.kappa = kappa;
        if (existing >= 0) {
          child.h = heuristic(end);  // the cell's new pose
          nodes[static_cast<size_t>(existing)] = child;
          open.push({child.g + child.h, existing});
        } else {
          child.h = heuristic(end);
          if (child.h == kInf) continue;
          const int idx = static_cast<int>(nodes.size());
          nodes.push_back(child);
          slot[static_cast<size_t>(k)] = idx;
          open.push({child.g + child.h, idx});
        }
      }
    }
  }

  PlanResult out;
  out.iterations = expansions;
  out.search_cost = best;
  if (best_node < 0) {
    out.status = PlanStatus::kNoPath;
    const std::string goal_name = "goal " + std::to_string(options.goal);
    if (exhausted)
      out.message = "no collision-free path from the start to " + goal_name + ": the goal is unreachable (hybrid A* searched all " +
                    std::to_string(nodes.size()) + " reachable lattice states; is the spot too tight for the car's turning radius?)";
    else
      out.message = "no collision-free path from the start to " + goal_name + " within " + std::to_string(expansions) +
                    " hybrid-A* expansions" +
                    (timed_out ? " (the " + std::to_string(options.time_limit) + " s time limit)" : std::string()) +
                    " (the goal may be unreachable or need a larger budget)";
    return out;
  }

  // the pieces: one per edge from the start, then the analytic shot
  std::vector<int> chain;
  for (int n = best_node; n >= 0; n = nodes[static_cast<size_t>(n)].parent) chain.push_back(n);
  std::reverse(chain.begin(), chain.end());
  std::vector<Path> pieces;
  for (size_t i = 1; i < chain.size(); ++i) {
    const Node& n = nodes[static_cast<size_t>(chain[i])];
    pieces.push_back(primitive(nodes[static_cast<size_t>(n.parent)].pose, n.steer, n.reverse));
  }
  if (best_shot.size() > 1) pieces.push_back(best_shot);

  auto assemble = [](const std::vector<Path>& ps) {
    Path p;
    for (const Path& e : ps) p.insert(p.end(), p.empty() ? e.begin() : e.begin() + 1, e.end());
    return p;
  };

  // shortcut pass: replace pieces i..j−1 by the Reeds–Shepp curve between their ends when it is
  // collision-free and lowers the whole-path cost; the cost difference is evaluated on the window
  // plus one step on each side, which is exact (every feature is a sum over steps, and cusps and
  // curvature jumps involve only adjacent steps)
  if (options.shortcut && pieces.size() > 1) {
    auto window = [&](const std::vector<Path>& ps, size_t i, size_t j, const Path* replacement) {
      Path w;
      if (i > 0) {
        const Path& prev = ps[i - 1];
        w.push_back(prev[prev.size() - 2]);
      }
      auto append = [&w](const Path& e) {
        if (w.empty()) {
          w.insert(w.end(), e.begin(), e.end());
        } else {
          w.insert(w.end(), e.begin() + 1, e.end());
        }
      };
      if (i > 0) w.push_back(ps[i].front());
      if (replacement) {
        append(*replacement);
      } else {
        for (size_t k = i; k < j; ++k) append(ps[k]);
      }
      if (j < ps.size()) w.push_back(ps[j][1]);
      return c.dot(features.Compute(w)) - (loss ? loss_weight * loss->Compute(w) : 0.0);
    };
    for (int pass = 0; pass < 4; ++pass) {
      bool improved = false;
      for (size_t i = 0; i + 1 < pieces.size(); ++i) {
        if (options.time_limit > 0 && Seconds(started) >= options.time_limit) break;
        const size_t far = std::min(pieces.size(), i + static_cast<size_t>(opt.smooth_window));
        for (size_t j = far; j >= i + 2; --j) {
          const Pose& a = pieces[i].front().pose;
          const Pose& b = pieces[j - 1].back().pose;
          const Path direct = curves.Sample(a, b, step);
          if (direct.size() < 2) continue;
          const double before = window(pieces, i, j, nullptr);
          const double after = window(pieces, i, j, &direct);
          if (!(after < before - 1e-12) || !planner.PathIsFree(direct)) continue;
          pieces.erase(pieces.begin() + static_cast<long>(i) + 1, pieces.begin() + static_cast<long>(j));
          pieces[i] = direct;
          out.shortcuts += static_cast<int>(j - i - 1);
          improved = true;
          break;
        }
      }
      if (!improved) break;
    }
  }

  out.status = PlanStatus::kOk;
  out.path = assemble(pieces);
  out.path.front().reverse = false;
  out.features = features.Compute(out.path);
  out.loss = loss ? loss->Compute(out.path) : 0.0;
  out.cost = c.dot(out.features) - loss_weight * out.loss;
  return out;
}

}  // namespace apprentice::tasks::parking
