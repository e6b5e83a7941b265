#include "tasks/routes/path_model.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace apprentice::tasks::routes {

namespace {
constexpr double kNegInf = -std::numeric_limits<double>::infinity();
}

const std::vector<std::string>& FeatureNames() {
  static const std::vector<std::string> kNames = {
      "highway km",       "arterial km",      "street km",    "ramp km",       "free-flow minutes",
      "congestion minutes", "rush-hour minutes", "accidents",   "construction km", "single-lane km",
      "straight",         "left turns",       "right turns",  "U-turns"};
  return kNames;
}

Eigen::VectorXd RoadFeatures(const Road& r) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(kNumFeatures);
  const double km = r.length / 1000.0;
  f[static_cast<int>(r.type)] = km;
  const double minutes = r.length / r.speed / 60.0;
  f[kFreeFlowMinutes] = minutes;
  f[kCongestionMinutes] = minutes * (1.0 / (1.0 - r.congestion) - 1.0);  // the time congestion adds
  f[kRushHourMinutes] = minutes * r.rush_hour;
  f[kAccidents] = r.accidents;
  f[kConstructionKm] = r.construction ? km : 0.0;
  f[kSingleLaneKm] = r.lanes == 1 ? km : 0.0;
  return f;
}

PathModel::PathModel(RoadGraph graph) : graph_(std::move(graph)), edges_(BuildEdgeGraph(graph_)) {
  features_.setZero(edges_.NumTransitions(), kNumFeatures);
  std::vector<Eigen::VectorXd> phi;
  phi.reserve(graph_.roads.size());
  for (const Road& r : graph_.roads) phi.push_back(RoadFeatures(r));
  for (int t = 0; t < edges_.NumTransitions(); ++t) {
    features_.row(t) = phi[static_cast<size_t>(edges_.target[static_cast<size_t>(t)])].transpose();
    features_(t, kStraight + static_cast<int>(edges_.turn[static_cast<size_t>(t)])) += 1.0;
  }
  into_offsets_.assign(graph_.roads.size() + 1, 0);
  for (int b : edges_.target) ++into_offsets_[static_cast<size_t>(b) + 1];
  for (size_t b = 0; b < graph_.roads.size(); ++b) into_offsets_[b + 1] += into_offsets_[b];
  into_.resize(edges_.target.size());
  std::vector<int> fill(into_offsets_.begin(), into_offsets_.end() - 1);
  for (int a = 0; a < edges_.NumRoads(); ++a)
    for (int t = edges_.offsets[static_cast<size_t>(a)]; t < edges_.offsets[static_cast<size_t>(a) + 1]; ++t)
      into_[static_cast<size_t>(fill[static_cast<size_t>(edges_.target[static_cast<size_t>(t)])]++)] = a;
}

int PathModel::TransitionOf(int a, int b) const {
  if (a < 0 || a >= NumRoads()) return -1;
  for (int t = edges_.offsets[static_cast<size_t>(a)]; t < edges_.offsets[static_cast<size_t>(a) + 1]; ++t)
    if (edges_.target[static_cast<size_t>(t)] == b) return t;
  return -1;
}

Eigen::VectorXd PathModel::RouteFeatures(const std::vector<int>& roads) const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(kNumFeatures);
  for (size_t k = 1; k < roads.size(); ++k) {
    const int t = TransitionOf(roads[k - 1], roads[k]);
    if (t >= 0) f += features_.row(t).transpose();
  }
  return f;
}

namespace {

// The roads that reach g within n transitions, n = 0 … horizon, in the order they join (g first):
// the layers of a breadth-first search on the reverse edge graph. Only these have finite values
// in the backward recursions, so the passes below visit nothing else.
void ReachLayers(const PathModel& m, int g, int horizon, Backward* b) {
  const int roads = m.NumRoads();
  b->destination = g, b->horizon = horizon;
  b->first.assign(static_cast<size_t>(roads), horizon + 1);
  b->position.assign(static_cast<size_t>(roads), -1);
  b->order.assign(1, g);
  b->count.assign(static_cast<size_t>(horizon) + 1, 1);
  b->first[static_cast<size_t>(g)] = 0, b->position[static_cast<size_t>(g)] = 0;
  size_t layer_begin = 0;
  for (int n = 1; n <= horizon; ++n) {
    const size_t layer_end = b->order.size();
    for (size_t k = layer_begin; k < layer_end; ++k) {
      const int road = b->order[k];
      if (n > 1 && road == g) continue;  // g is absorbing: nothing passes through it
      for (const int* a = m.PredecessorsBegin(road); a != m.PredecessorsEnd(road); ++a) {
        if (b->first[static_cast<size_t>(*a)] <= horizon) continue;
        b->first[static_cast<size_t>(*a)] = n;
        b->position[static_cast<size_t>(*a)] = static_cast<int>(b->order.size());
        b->order.push_back(*a);
      }
    }
    layer_begin = layer_end;
    b->count[static_cast<size_t>(n)] = static_cast<int>(b->order.size());
  }
  b->row_start.assign(static_cast<size_t>(horizon) + 1, 0);
  for (int n = 1; n <= horizon; ++n)
    b->row_start[static_cast<size_t>(n)] = b->row_start[static_cast<size_t>(n) - 1] + static_cast<size_t>(b->count[static_cast<size_t>(n) - 1]);
}

}  // namespace

Backward BackwardPass(const PathModel& m, const Eigen::VectorXd& rewards, int g, int horizon) {
  const EdgeGraph& e = m.edges();
  Backward b;
  ReachLayers(m, g, horizon, &b);
  b.values.assign(b.row_start.back() + static_cast<size_t>(b.count.back()), kNegInf);
  // two dense rows (n − 1 and n); a road outside row n − 1's reach stays −∞ in them
  std::vector<double> prev(static_cast<size_t>(m.NumRoads()), kNegInf), cur = prev;
  prev[static_cast<size_t>(g)] = 0.0, cur[static_cast<size_t>(g)] = 0.0;
  b.values[0] = 0.0;
  for (int n = 1; n <= horizon; ++n) {
    double* row = b.values.data() + b.row_start[static_cast<size_t>(n)];
    for (int k = 0; k < b.count[static_cast<size_t>(n)]; ++k) {
      const int a = b.order[static_cast<size_t>(k)];
      if (a == g) {
        row[k] = 0.0;
        continue;
      }
      const int t0 = e.offsets[static_cast<size_t>(a)], t1 = e.offsets[static_cast<size_t>(a) + 1];
      double hi = kNegInf;
      for (int t = t0; t < t1; ++t) hi = std::max(hi, rewards[t] + prev[static_cast<size_t>(e.target[static_cast<size_t>(t)])]);
      double s = 0.0;
      for (int t = t0; t < t1; ++t) s += std::exp(rewards[t] + prev[static_cast<size_t>(e.target[static_cast<size_t>(t)])] - hi);
      row[k] = cur[static_cast<size_t>(a)] = hi + std::log(s);
    }
    // cur now holds row n − 1: row n + 1 writes all of its finite entries (the reach only grows)
    // and leaves −∞ outside it
    std::swap(prev, cur);
  }
  return b;
}

Forward ForwardPass(const PathModel& m, const Eigen::VectorXd& rewards, const Backward& back,
                    const std::vector<std::pair<int, double>>& origins) {
  const EdgeGraph& e = m.edges();
  const int roads = m.NumRoads(), g = back.destination, N = back.horizon;
  Forward f;
  f.transition_visits = Eigen::VectorXd::Zero(e.NumTransitions());
  f.road_visits = Eigen::VectorXd::Zero(roads);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(roads), next = Eigen::VectorXd::Zero(roads);
  for (const auto& [o, count] : origins)
    if (back.LogZ(o, N) > kNegInf) d[o] += count;  // an origin out of reach gets no mass
  f.road_visits += d;
  for (int k = 0; k < N; ++k) {
    const int n = N - k;  // steps to go
    // the mass at step k lies on the roads reaching g within n transitions (next: within n − 1)
    bool any = false;
    for (int j = 0; j < back.count[static_cast<size_t>(n)]; ++j) {
      const int a = back.order[static_cast<size_t>(j)];
      if (a == g || d[a] == 0.0) continue;
      const double to_go = back.LogZ(a, n);
      for (int t = e.offsets[static_cast<size_t>(a)]; t < e.offsets[static_cast<size_t>(a) + 1]; ++t) {
        const int b = e.target[static_cast<size_t>(t)];
        const double lp = rewards[t] + back.LogZ(b, n - 1) - to_go;
        if (lp == kNegInf) continue;
        const double x = d[a] * std::exp(lp);
        f.transition_visits[t] += x;
        next[b] += x;
        any = true;
      }
    }
    // d's support (row n's reach) is cleared before it is filled again as `next`
    for (int j = 0; j < back.count[static_cast<size_t>(n)]; ++j) d[back.order[static_cast<size_t>(j)]] = 0.0;
    d.swap(next);
    for (int j = 0; j < back.count[static_cast<size_t>(n) - 1]; ++j) f.road_visits[back.order[static_cast<size_t>(j)]] += d[back.order[static_cast<size_t>(j)]];
    if (!any) break;
  }
  f.expected_features = Eigen::VectorXd::Zero(kNumFeatures);
  for (int t = 0; t < e.NumTransitions(); ++t)
    if (f.transition_visits[t] != 0.0) f.expected_features += f.transition_visits[t] * m.TransitionFeatures(t).transpose();
  return f;
}

std::vector<int> SampleRoute(const PathModel& m, const Eigen::VectorXd& rewards, const Backward& back, int origin,
                             engine::Rng& rng) {
  const EdgeGraph& e = m.edges();
  if (back.LogZ(origin, back.horizon) == kNegInf || origin == back.destination) return {};
  std::vector<int> route{origin};
  std::vector<double> p;
  int a = origin;
  for (int n = back.horizon; n > 0 && a != back.destination; --n) {
    const int t0 = e.offsets[static_cast<size_t>(a)], t1 = e.offsets[static_cast<size_t>(a) + 1];
    p.assign(static_cast<size_t>(t1 - t0), 0.0);
    for (int t = t0; t < t1; ++t)
      p[static_cast<size_t>(t - t0)] = std::exp(rewards[t] + back.LogZ(e.target[static_cast<size_t>(t)], n - 1) - back.LogZ(a, n));
    a = e.target[static_cast<size_t>(t0 + rng.Categorical(p))];
    route.push_back(a);
  }
  return route;
}

Backward MaxBackwardPass(const PathModel& m, const Eigen::VectorXd& rewards, int g, int horizon, std::vector<int>* choice,
                         const Eigen::VectorXd& extra) {
  const EdgeGraph& e = m.edges();
  Backward v;
  ReachLayers(m, g, horizon, &v);
  v.values.assign(v.row_start.back() + static_cast<size_t>(v.count.back()), kNegInf);
  if (choice) choice->assign(v.values.size(), -1);
  std::vector<double> prev(static_cast<size_t>(m.NumRoads()), kNegInf), cur = prev;
  prev[static_cast<size_t>(g)] = cur[static_cast<size_t>(g)] = 0.0;
  v.values[0] = 0.0;
  for (int n = 1; n <= horizon; ++n) {
    const size_t row = v.row_start[static_cast<size_t>(n)];
    for (int k = 0; k < v.count[static_cast<size_t>(n)]; ++k) {
      const int a = v.order[static_cast<size_t>(k)];
      if (a == g) {
        v.values[row + static_cast<size_t>(k)] = 0.0;
        continue;
      }
      double best = kNegInf;
      int arg = -1;
      for (int t = e.offsets[static_cast<size_t>(a)]; t < e.offsets[static_cast<size_t>(a) + 1]; ++t) {
        const int b = e.target[static_cast<size_t>(t)];
        const double q = rewards[t] + (extra.size() ? extra[b] : 0.0) + prev[static_cast<size_t>(b)];
        if (q > best) best = q, arg = t;
      }
      v.values[row + static_cast<size_t>(k)] = cur[static_cast<size_t>(a)] = best;
      if (choice) (*choice)[row + static_cast<size_t>(k)] = arg;
    }
    std::swap(prev, cur);  // as in BackwardPass
  }
  return v;
}

std::vector<int> BestRoute(const PathModel& m, const Eigen::VectorXd& rewards, int origin, int g, int horizon,
                           const Eigen::VectorXd& extra) {
  const EdgeGraph& e = m.edges();
  if (origin == g) return {};
  std::vector<int> choice;
  const Backward v = MaxBackwardPass(m, rewards, g, horizon, &choice, extra);
  if (v.LogZ(origin, horizon) == kNegInf) return {};
  std::vector<int> route{origin};
  int a = origin;
  for (int n = horizon; n > 0 && a != g; --n) {
    a = e.target[static_cast<size_t>(choice[v.row_start[static_cast<size_t>(n)] + static_cast<size_t>(v.position[static_cast<size_t>(a)])])];
    route.push_back(a);
  }
  return route;
}

double RouteLogLikelihood(const PathModel& m, const Eigen::VectorXd& theta, const Backward& back,
                          const std::vector<int>& roads) {
  return theta.dot(m.RouteFeatures(roads)) - back.LogZ(roads.front(), back.horizon);
}

std::vector<double> DestinationPosterior(const std::vector<Backward>& backs, const std::vector<int>& prefix,
                                         const std::vector<double>& prior) {
  std::vector<double> log_post(backs.size(), kNegInf);
  const int steps = static_cast<int>(prefix.size()) - 1;
  for (size_t c = 0; c < backs.size(); ++c) {
    const int g = backs[c].destination, horizon = backs[c].horizon;
    if (prefix.empty() || steps > horizon || g == prefix.front() || !(prior[c] > 0.0)) continue;
    // a trip that passed through g would have ended there
    if (prefix.size() > 2 && std::find(prefix.begin() + 1, prefix.end() - 1, g) != prefix.end() - 1) continue;
    const double num = backs[c].LogZ(prefix.back(), horizon - steps), den = backs[c].LogZ(prefix.front(), horizon);
    if (num == kNegInf || den == kNegInf) continue;
    log_post[c] = std::log(prior[c]) + num - den;
  }
  std::vector<double> post(backs.size(), 0.0);
  if (backs.empty()) return post;
  const double hi = *std::max_element(log_post.begin(), log_post.end());
  if (hi == kNegInf) return post;
  double s = 0.0;
  for (size_t c = 0; c < backs.size(); ++c) s += post[c] = std::exp(log_post[c] - hi);
  for (double& p : post) p /= s;
  return post;
}

std::vector<double> DestinationPosterior(const PathModel& m, const Eigen::VectorXd& theta, const std::vector<int>& prefix,
                                         const std::vector<int>& candidates, const std::vector<double>& prior,
                                         int horizon) {
  const Eigen::VectorXd rewards = m.Rewards(theta);
  std::vector<Backward> backs;
  backs.reserve(candidates.size());
  for (int g : candidates) backs.push_back(BackwardPass(m, rewards, g, horizon));
  return DestinationPosterior(backs, prefix, prior);
}

}  // namespace apprentice::tasks::routes
