// The road-network task's scene and pointer (session.h): the map coloured by the cost per km
// under the current weights, the trip being demonstrated with its predicted rest and the
// posterior over destinations, and the predicted routes from a shift-clicked intersection.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <queue>

#include "tasks/routes/learning.h"
#include "tasks/routes/session.h"
#include "engine/palette.h"
#include "engine/plural.h"

namespace apprentice::tasks::routes {

namespace {

using engine::Vec2;

constexpr uint32_t kTripColor = engine::palette::kDemonstration;
// the last trip: a demonstration, on a dark casing so that it stands out on any cost colour (the
// cost ramp's yellow end included)
constexpr uint32_t kLastTripColor = engine::palette::kDemonstration;
constexpr uint32_t kCasingColor = engine::palette::kInk;
constexpr uint32_t kPredictedColor = engine::palette::kLearner;
constexpr uint32_t kDestinationColor = (engine::palette::kLearnerReverse & 0x00ffffffu) | 0xd0000000u;  // predicted: the learner's family
constexpr double kOffset = 9.0;  // metres: a road's direction drawn to its right
// World units of the scene: 10 m each (the camera's zoom range fits a city of ~20 km across)
constexpr double kUnit = 10.0;

Vec2 W(double x, double y) { return {static_cast<float>(x / kUnit), static_cast<float>(y / kUnit)}; }
float R(double metres) { return static_cast<float>(metres / kUnit); }

// green (low) → yellow → red (high), u in [0, 1]
uint32_t CostColor(double u) {
  u = std::clamp(u, 0.0, 1.0);
  const double r = u < 0.5 ? 2 * u : 1.0, g = u < 0.5 ? 1.0 : 2 * (1 - u);
  return engine::PackRgba(static_cast<uint8_t>(40 + 200 * r), static_cast<uint8_t>(40 + 160 * g), 40, 255);
}

float Width(RoadType t) {
  switch (t) {
    case RoadType::kHighway: return 6.0f;
    case RoadType::kArterial: return 4.0f;
    case RoadType::kRamp: return 3.0f;
    default: return 2.5f;
  }
}

// road r's course (its ends and its shape between them), moved kOffset to its right: each point
// along the normal of the pieces on either side of it
std::vector<Vec2> Course(const RoadGraph& g, int road) {
  const Road& r = g.roads[static_cast<size_t>(road)];
  std::vector<Intersection> p;
  p.reserve(r.shape.size() + 2);
  p.push_back(g.nodes[static_cast<size_t>(r.from)]);
  p.insert(p.end(), r.shape.begin(), r.shape.end());
  p.push_back(g.nodes[static_cast<size_t>(r.to)]);
  auto normal = [&](size_t k) {  // of the piece p[k] → p[k+1], to its right
    const double dx = p[k + 1].x - p[k].x, dy = p[k + 1].y - p[k].y, n = std::max(1e-9, std::hypot(dx, dy));
    return std::pair{dy / n, -dx / n};
  };
  std::vector<Vec2> out;
  out.reserve(p.size());
  for (size_t k = 0; k < p.size(); ++k) {
    auto [nx, ny] = normal(std::min(k, p.size() - 2));
    if (k > 0 && k + 1 < p.size()) {
      const auto [mx, my] = normal(k - 1);
      const double l = std::max(1e-9, std::hypot(nx + mx, ny + my));
      nx = (nx + mx) / l, ny = (ny + my) / l;
    }
    out.push_back(W(p[k].x + nx * kOffset, p[k].y + ny * kOffset));
  }
  return out;
}

// the point halfway along road r's course
Vec2 Middle(const RoadGraph& g, int road) {
  const std::vector<Vec2> c = Course(g, road);
  double total = 0.0;
  for (size_t k = 1; k < c.size(); ++k) total += std::hypot(c[k].x - c[k - 1].x, c[k].y - c[k - 1].y);
  double left = total / 2;
  for (size_t k = 1; k < c.size(); ++k) {
    const double piece = std::hypot(c[k].x - c[k - 1].x, c[k].y - c[k - 1].y);
    if (piece >= left && piece > 0) {
      const float u = static_cast<float>(left / piece);
      return {c[k - 1].x + u * (c[k].x - c[k - 1].x), c[k - 1].y + u * (c[k].y - c[k - 1].y)};
    }
    left -= piece;
  }
  return c.back();
}

engine::Polyline RouteLine(const RoadGraph& g, const std::vector<int>& roads, uint32_t color, float width) {
  engine::Polyline p;
  p.color = color, p.width = width;
  for (size_t k = 0; k < roads.size(); ++k) {
    const std::vector<Vec2> c = Course(g, roads[k]);
    p.points.insert(p.points.end(), c.begin() + (k == 0 ? 0 : 1), c.end());
  }
  return p;
}

}  // namespace

std::array<Vec2, 2> RoutesTask::Bounds() const {
  double lo_x = 0, lo_y = 0, hi_x = 1, hi_y = 1;
  if (!doc_.graph.nodes.empty()) {
    lo_x = lo_y = std::numeric_limits<double>::infinity();
    hi_x = hi_y = -lo_x;
    for (const Intersection& n : doc_.graph.nodes)
      lo_x = std::min(lo_x, n.x), lo_y = std::min(lo_y, n.y), hi_x = std::max(hi_x, n.x), hi_y = std::max(hi_y, n.y);
  }
  const double m = std::max({50.0, 0.05 * (hi_x - lo_x), 0.05 * (hi_y - lo_y)});
  return {W(lo_x - m, lo_y - m), W(hi_x + m, hi_y + m)};
}

void RoutesTask::Draw(engine::DrawList* out) {
  const RoadGraph& g = doc_.graph;
  if (roads_layer_.Empty() || roads_layer_graph_ != doc_.graph_id || roads_layer_theta_ != theta_) {
    roads_layer_.Clear();
    // cost per km of entering each road (turns left out), its colour scaled between the 5th
    // and the 95th percentile
    std::vector<double> cost(g.roads.size());
    for (size_t r = 0; r < g.roads.size(); ++r)
      cost[r] = -theta_.dot(RoadFeatures(g.roads[r])) / std::max(1e-6, g.roads[r].length / 1000.0);
    std::vector<double> sorted = cost;
    std::sort(sorted.begin(), sorted.end());
    cost_lo_ = sorted.empty() ? 0.0 : sorted[sorted.size() / 20];
    cost_hi_ = sorted.empty() ? 1.0 : sorted[sorted.size() - 1 - sorted.size() / 20];
    if (!(cost_hi_ > cost_lo_)) cost_hi_ = cost_lo_ + 1.0;
    for (size_t r = 0; r < g.roads.size(); ++r) {
      const std::vector<Vec2> c = Course(g, static_cast<int>(r));
      const uint32_t color = CostColor((cost[r] - cost_lo_) / (cost_hi_ - cost_lo_));
      for (size_t k = 1; k < c.size(); ++k) roads_layer_.segments.push_back({c[k - 1], c[k], color, Width(g.roads[r].type)});
      if (g.roads[r].construction)
        roads_layer_.discs.push_back({Middle(g, static_cast<int>(r)), R(12.0), 0xff303030, 0xff000000, 1.0f});
    }
    for (const Intersection& n : g.nodes)
      roads_layer_.discs.push_back({W(n.x, n.y), R(6.0), 0xff606060, 0, 0.0f});
    roads_layer_graph_ = doc_.graph_id;
    roads_layer_theta_ = theta_;
  }
  *out = roads_layer_;
  if (!doc_.trips.empty() && demo_.empty() && predicted_.empty()) {
    // the last trip on its casing, so that it stands out on any cost colour; its ends marked
    const std::vector<int>& last = doc_.trips.back().roads;
    out->polylines.push_back(RouteLine(g, last, kCasingColor, 10.0f));
    out->polylines.push_back(RouteLine(g, last, kLastTripColor, 5.0f));
    const engine::Polyline line = RouteLine(g, last, 0, 0.0f);
    out->discs.push_back({line.points.front(), R(14.0), kCasingColor, kLastTripColor, 3.0f});
    out->discs.push_back({line.points.back(), R(14.0), kLastTripColor, kCasingColor, 2.0f});
  }
  // the predicted routes from a shift-clicked intersection, wider where likelier
  for (size_t k = 0; k < predicted_.size(); ++k) {
    out->polylines.push_back(RouteLine(g, predicted_[k], kPredictedColor, 2.0f + 8.0f * static_cast<float>(predicted_p_[k])));
    char label[32];
    std::snprintf(label, sizeof label, "%.0f%%", 100 * predicted_p_[k]);
    out->texts.push_back({Middle(g, predicted_[k].back()), label, 0xff000000, 1.0f, true});
  }
  if (predict_node_ >= 0) {
    const Intersection& n = g.nodes[static_cast<size_t>(predict_node_)];
    out->discs.push_back({W(n.x, n.y), R(22.0), kPredictedColor, 0xff000000, 2.0f});
  }
  // the destination posterior of the trip being demonstrated: a disc per candidate
  for (size_t c = 0; c < candidates_.size() && c < posterior_.size(); ++c) {
    if (posterior_[c] < 0.005) continue;
    const Vec2 at = Middle(g, candidates_[c]);
    const float radius = R(15.0 + 90.0 * std::sqrt(posterior_[c]));
    out->discs.push_back({at, radius, kDestinationColor, 0xff000000, 1.5f});
    char label[32];
    std::snprintf(label, sizeof label, "%.0f%%", 100 * posterior_[c]);
    // beside the disc, its top-left corner at the disc's lower right (a label centred on a small
    // disc covered its outline and could not be read)
    out->texts.push_back({{at.x + 0.8f * radius, at.y - 0.8f * radius}, label, 0xff000000, 1.1f, false});
  }
  if (!continuation_.empty()) out->polylines.push_back(RouteLine(g, continuation_, kPredictedColor, 3.0f));
  if (!demo_.empty()) out->polylines.push_back(RouteLine(g, demo_, kTripColor, 6.0f));
  if (demo_start_ >= 0) {
    const Intersection& n = g.nodes[static_cast<size_t>(demo_start_)];
    out->discs.push_back({W(n.x, n.y), R(20.0), kTripColor, 0xff000000, 2.0f});
  }
  if (drawing_) DrawEditing(out);
}

std::string RoutesTask::Caption() const {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%s · %zu intersections, %zu roads · %s · cost colours: %s", doc_.graph.name.c_str(),
                doc_.graph.nodes.size(), doc_.graph.roads.size(), engine::Count(static_cast<long long>(doc_.trips.size()), "trip").c_str(),
                weights_label_.c_str());
  return buf;
}

std::vector<LegendEntry> RoutesTask::Legend(bool learned) const {
  (void)learned;
  char lo[64], mid[64], hi[64];
  std::snprintf(lo, sizeof lo, "cost %.1f / km", cost_lo_);
  std::snprintf(mid, sizeof mid, "%.1f", (cost_lo_ + cost_hi_) / 2);
  std::snprintf(hi, sizeof hi, "%.1f", cost_hi_);
  std::vector<LegendEntry> out = {{CostColor(0.0), lo}, {CostColor(0.5), mid}, {CostColor(1.0), hi},
                                  {0xff303030, "construction", true}};
  if (!demo_.empty()) out.push_back({kTripColor, "demonstrated trip"});
  else if (!doc_.trips.empty() && predicted_.empty()) out.push_back({kLastTripColor, "last trip"});
  if (!predicted_.empty() || !continuation_.empty()) out.push_back({kPredictedColor, "predicted route"});
  if (!posterior_.empty()) out.push_back({kDestinationColor, "P(destination | trip so far)", true});
  return out;
}

std::string RoutesTask::StatusText() const {
  // short enough to leave room at 1024 px for the host's message beside it (the keys are in F1)
  std::string s = drawing_ ? "drawing · click: intersection · drag: road · E: demonstrate"
                 : demo_start_ < 0 ? "click: start a trip · shift-click: predict from there"
                                   : "click: waypoint · Enter: keep · Esc: discard";
  if (hover_) {
    const int n = NearestNode({static_cast<float>(hover_->x * kUnit), static_cast<float>(hover_->y * kUnit)});
    if (n >= 0) s += " · node " + std::to_string(n);
  }
  // a host shows the task's messages itself, beside this text
  if (!message_.empty() && !host().say) s += " · " + message_;
  return s;
}

std::vector<std::pair<std::string, std::string>> RoutesTask::KeyHelp() const {
  return {{"click", "origin, then waypoints of a trip"}, {"shift-click", "predicted routes from an intersection"},
          {"Enter", "keep the demonstrated trip"}, {"Escape", "discard it"}, {"E", "draw the map / demonstrate trips"},
          {"drawing: click · drag", "place an intersection · join two by a road"},
          {"drawing: T ↑↓ ←→ O Del", "the selected road's type, speed, lanes, one-way; delete it"}};
}

int RoutesTask::NearestNode(Vec2 p) const {
  int best = -1;
  double d = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < doc_.graph.nodes.size(); ++k) {
    const double e = std::hypot(doc_.graph.nodes[k].x - p.x, doc_.graph.nodes[k].y - p.y);  // metres
    if (e < d) d = e, best = static_cast<int>(k);
  }
  return best;
}

void RoutesTask::PointerDown(Vec2 p, const KeyInput& keys) {
  if (drawing_) return EditPointerDown(p);
  const int n = NearestNode({static_cast<float>(p.x * kUnit), static_cast<float>(p.y * kUnit)});
  if (n < 0) return;
  const Status s = keys.shift ? PredictFrom(n) : AddWaypoint(n);
  if (!s) Say(s.error().message, true);
}

void RoutesTask::Keys(const KeyInput& keys, double dt) {
  (void)dt;
  if (keys.Pressed('E')) return SetDrawing(!drawing_);
  if (drawing_) return EditKeys(keys);
  if (demo_start_ < 0) return;
  if (keys.Pressed(engine::keys::kEnter)) {
    if (Status s = FinishTrip(true); !s) Say(s.error().message, true);
  } else if (keys.Pressed(engine::keys::kEscape)) {
    (void)FinishTrip(false);
  }
}

std::vector<int> RoutesTask::FastestRoute(int from, int to) const {
  // Dijkstra over intersections by free-flow time
  const RoadGraph& g = doc_.graph;
  if (from == to) return {};
  if (auto model = Model(); out_model_ != model) {
    out_offsets_.assign(g.nodes.size() + 1, 0);
    for (const Road& r : g.roads) ++out_offsets_[static_cast<size_t>(r.from) + 1];
    for (size_t n = 0; n < g.nodes.size(); ++n) out_offsets_[n + 1] += out_offsets_[n];
    out_roads_.resize(g.roads.size());
    std::vector<int> fill(out_offsets_.begin(), out_offsets_.end() - 1);
    for (size_t r = 0; r < g.roads.size(); ++r) out_roads_[static_cast<size_t>(fill[static_cast<size_t>(g.roads[r].from)]++)] = static_cast<int>(r);
    out_model_ = std::move(model);
  }
  std::vector<double> t(g.nodes.size(), std::numeric_limits<double>::infinity());
  std::vector<int> via(g.nodes.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  t[static_cast<size_t>(from)] = 0, q.push({0.0, from});
  while (!q.empty()) {
    const auto [d, a] = q.top();
    q.pop();
    if (d > t[static_cast<size_t>(a)]) continue;
    if (a == to) break;
    for (int k = out_offsets_[static_cast<size_t>(a)]; k < out_offsets_[static_cast<size_t>(a) + 1]; ++k) {
      const int r = out_roads_[static_cast<size_t>(k)];
      const Road& road = g.roads[static_cast<size_t>(r)];
      const double e = d + road.length / road.speed;
      if (e < t[static_cast<size_t>(road.to)]) t[static_cast<size_t>(road.to)] = e, via[static_cast<size_t>(road.to)] = r, q.push({e, road.to});
    }
  }
  std::vector<int> route;
  for (int a = to; a != from; a = g.roads[static_cast<size_t>(via[static_cast<size_t>(a)])].from) {
    if (via[static_cast<size_t>(a)] < 0) return {};
    route.push_back(via[static_cast<size_t>(a)]);
  }
  std::reverse(route.begin(), route.end());
  return route;
}

Status RoutesTask::AddWaypoint(int node) {
  if (node < 0 || node >= static_cast<int>(doc_.graph.nodes.size())) return Error{"no intersection " + std::to_string(node)};
  predicted_.clear(), predicted_p_.clear(), predict_node_ = -1;
  if (demo_start_ < 0) {
    demo_start_ = node;
    Say("origin: intersection " + std::to_string(node) + "; click the next waypoint");
    return Status::Ok();
  }
  const int from = demo_.empty() ? demo_start_ : doc_.graph.roads[static_cast<size_t>(demo_.back())].to;
  const std::vector<int> leg = FastestRoute(from, node);
  if (leg.empty()) return Error{"intersection " + std::to_string(node) + " cannot be reached from " + std::to_string(from)};
  if (demo_.size() + leg.size() > kMaxTripRoads) return Error{"the trip would be longer than " + std::to_string(kMaxTripRoads) + " roads"};
  demo_.insert(demo_.end(), leg.begin(), leg.end());
  UpdatePosterior();
  Say("trip of " + std::to_string(demo_.size()) + " roads");
  return Status::Ok();
}

Status RoutesTask::FinishTrip(bool keep) {
  std::vector<int> roads = std::move(demo_);
  ClearScene();
  continuation_.clear(), candidates_.clear();
  if (!keep) return Say("discarded the trip"), Status::Ok();
  Trip t{"person", std::move(roads)};
  if (Status s = ValidateTrip(doc_.graph, t); !s) return Error{"the trip is not kept: " + s.error().message};
  Doc before = doc_;
  doc_.trips.push_back(std::move(t));
  Commit(std::move(before), "demonstrate a trip of " + std::to_string(doc_.trips.back().roads.size()) + " roads", false, true);
  return Status::Ok();
}

void RoutesTask::SetWeights(Eigen::VectorXd theta, std::string label) {
  theta_ = std::move(theta), weights_label_ = std::move(label);
  if (!demo_.empty()) UpdatePosterior();
  if (predict_node_ >= 0) (void)PredictFrom(predict_node_);
}

namespace {

// the trips' distinct destinations and how often each is one (the prior of destination prediction)
void Destinations(const std::vector<Trip>& trips, std::vector<int>* roads, std::vector<double>* prior) {
  std::map<int, double> count;
  for (const Trip& t : trips) count[t.roads.back()] += 1.0;
  roads->clear(), prior->clear();
  for (const auto& [r, c] : count) roads->push_back(r), prior->push_back(c / static_cast<double>(trips.size()));
}

}  // namespace

void RoutesTask::UpdatePosterior() {
  continuation_.clear();
  Destinations(doc_.trips, &candidates_, &prior_);
  if (demo_.empty() || candidates_.empty() || static_cast<int>(demo_.size()) > kHorizon) {
    posterior_.clear();
    return;
  }
  auto model = Model();
  if (backs_model_ != model || backs_candidates_ != candidates_ || backs_theta_.size() != theta_.size() || backs_theta_ != theta_) {
    backs_.assign(candidates_.size(), Backward{});
    for (size_t c = 0; c < candidates_.size(); ++c) backs_[c].destination = candidates_[c], backs_[c].horizon = kHorizon;
    backs_model_ = model, backs_theta_ = theta_, backs_candidates_ = candidates_;
  }
  // a candidate the trip's origin cannot reach within the horizon has posterior 0 (Z(o → g) = 0):
  // its pass is not needed. The roads within reach of the origin, breadth first:
  const EdgeGraph& e = model->edges();
  std::vector<char> reached(static_cast<size_t>(model->NumRoads()), 0);
  std::vector<int> layer{demo_.front()}, next;
  reached[static_cast<size_t>(demo_.front())] = 1;
  for (int n = 0; n < kHorizon && !layer.empty(); ++n, layer.swap(next)) {
    next.clear();
    for (int a : layer)
      for (int t = e.offsets[static_cast<size_t>(a)]; t < e.offsets[static_cast<size_t>(a) + 1]; ++t)
        if (const int b = e.target[static_cast<size_t>(t)]; !reached[static_cast<size_t>(b)]) reached[static_cast<size_t>(b)] = 1, next.push_back(b);
  }
  Eigen::VectorXd rewards;
  for (size_t c = 0; c < candidates_.size(); ++c) {
    if (!backs_[c].first.empty() || !reached[static_cast<size_t>(candidates_[c])]) continue;
    if (rewards.size() == 0) rewards = model->Rewards(theta_);
    backs_[c] = BackwardPass(*model, rewards, candidates_[c], kHorizon);
  }
  posterior_ = DestinationPosterior(backs_, demo_, prior_);
  const size_t best = static_cast<size_t>(std::max_element(posterior_.begin(), posterior_.end()) - posterior_.begin());
  if (posterior_[best] > 0 && demo_.back() != candidates_[best]) {
    const int left = kHorizon - (static_cast<int>(demo_.size()) - 1);
    continuation_ = BestRoute(*model, model->Rewards(theta_), demo_.back(), candidates_[best], std::max(1, left));
  }
}

Status RoutesTask::PredictFrom(int node) {
  if (node < 0 || node >= static_cast<int>(doc_.graph.nodes.size())) return Error{"no intersection " + std::to_string(node)};
  if (doc_.trips.empty()) return Error{"no trips: the destinations to predict are the trips' (open the city preset)"};
  // the car arrives at the intersection on one of its roads, free to turn any way
  int origin = -1;
  for (size_t r = 0; r < doc_.graph.roads.size() && origin < 0; ++r)
    if (doc_.graph.roads[r].to == node) origin = static_cast<int>(r);
  if (origin < 0) return Error{"no road leads to intersection " + std::to_string(node)};
  predict_node_ = node;
  predicted_.clear(), predicted_p_.clear();
  std::vector<int> roads;
  std::vector<double> prior;
  Destinations(doc_.trips, &roads, &prior);
  // with nothing of the trip seen the posterior is the prior (Z(o → g) cancels): the likeliest
  // destinations' most likely routes
  std::vector<size_t> order(roads.size());
  for (size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return prior[a] > prior[b]; });
  auto model = Model();
  const Eigen::VectorXd rewards = model->Rewards(theta_);
  for (size_t k = 0; k < order.size() && predicted_.size() < 3; ++k) {
    std::vector<int> route = BestRoute(*model, rewards, origin, roads[order[k]], kHorizon);
    if (route.empty()) continue;
    predicted_.push_back(std::move(route));
    predicted_p_.push_back(prior[order[k]]);
  }
  Say("predicted routes from intersection " + std::to_string(node));
  return Status::Ok();
}

}  // namespace apprentice::tasks::routes
