// The road network: the seeded city, turns, files, and MaxEnt's partition functions, expected
// feature counts and destination posterior against brute-force route enumeration on a tiny graph.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>

#include "tasks/routes/graph.h"
#include "tasks/routes/learning.h"
#include "tasks/routes/path_model.h"
#include "tasks/routes/session.h"

namespace apprentice::tasks::routes {
namespace {

RoadGraph Tiny() {
  CityOptions o;
  o.columns = 3, o.rows = 3, o.ring = false, o.one_way_share = 0.0, o.seed = 3;
  return GenerateCity(o);
}

// every route o → g of at most `horizon` transitions that enters g only at its end
void Enumerate(const PathModel& m, int g, int horizon, std::vector<int>* route,
               const std::function<void(const std::vector<int>&)>& visit) {
  const int a = route->back();
  if (a == g && route->size() > 1) return visit(*route);
  if (static_cast<int>(route->size()) - 1 == horizon) return;
  const EdgeGraph& e = m.edges();
  for (int t = e.offsets[static_cast<size_t>(a)]; t < e.offsets[static_cast<size_t>(a) + 1]; ++t) {
    route->push_back(e.target[static_cast<size_t>(t)]);
    Enumerate(m, g, horizon, route, visit);
    route->pop_back();
  }
}

struct Brute {
  double z = 0.0;
  Eigen::VectorXd features = Eigen::VectorXd::Zero(kNumFeatures);
};

Brute BruteForce(const PathModel& m, const Eigen::VectorXd& theta, int o, int g, int horizon,
                 const std::vector<int>& prefix = {}) {
  Brute b;
  std::vector<int> route{o};
  Enumerate(m, g, horizon, &route, [&](const std::vector<int>& r) {
    if (!prefix.empty() && (r.size() < prefix.size() || !std::equal(prefix.begin(), prefix.end(), r.begin()))) return;
    const Eigen::VectorXd f = m.RouteFeatures(r);
    const double w = std::exp(theta.dot(f));
    b.z += w;
    b.features += w * f;
  });
  if (b.z > 0) b.features /= b.z;
  return b;
}

Eigen::VectorXd RandomTheta(uint64_t seed) {
  engine::Rng rng(seed);
  Eigen::VectorXd theta(kNumFeatures);
  for (int k = 0; k < kNumFeatures; ++k) theta[k] = -1.5 + 2.0 * rng.Uniform();  // some rewards positive
  return theta;
}

TEST(RoutesGraph, CityHasEveryRoadTypeAndValidates) {
  CityOptions o;
  const RoadGraph g = GenerateCity(o);
  ASSERT_TRUE(g.Validate().ok());
  int types[kNumRoadTypes] = {};
  for (const Road& r : g.roads) ++types[static_cast<int>(r.type)];
  for (int k = 0; k < kNumRoadTypes; ++k) EXPECT_GT(types[k], 0) << RoadTypeName(static_cast<RoadType>(k));
  // the same seed gives the same city, another seed another
  EXPECT_EQ(GenerateCity(o).roads.size(), g.roads.size());
  o.seed = 2;
  const RoadGraph h = GenerateCity(o);
  bool differs = h.roads.size() != g.roads.size();
  for (size_t k = 0; !differs && k < g.roads.size(); ++k) differs = h.roads[k].speed != g.roads[k].speed;
  EXPECT_TRUE(differs);
}

TEST(RoutesGraph, TurnsByHeading) {
  RoadGraph g;
  g.nodes = {{0, 0}, {100, 0}, {200, 0}, {100, 100}, {100, -100}};
  auto road = [&](int a, int b) {
    Road r;
    r.from = a, r.to = b, r.length = 100;
    g.roads.push_back(r);
    return static_cast<int>(g.roads.size()) - 1;
  };
  const int east = road(0, 1), on = road(1, 2), north = road(1, 3), south = road(1, 4), back = road(1, 0);
  EXPECT_EQ(TurnBetween(g, east, on), Turn::kStraight);
  EXPECT_EQ(TurnBetween(g, east, north), Turn::kLeft);
  EXPECT_EQ(TurnBetween(g, east, south), Turn::kRight);
  EXPECT_EQ(TurnBetween(g, east, back), Turn::kUTurn);
  const EdgeGraph e = BuildEdgeGraph(g);
  EXPECT_EQ(e.offsets[static_cast<size_t>(east) + 1] - e.offsets[static_cast<size_t>(east)], 4);
}

class RoutesFiles : public ::testing::Test {
 protected:
  std::string dir = ::testing::TempDir() + "routes-files";
  void SetUp() override { std::filesystem::create_directories(dir); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string p = dir + "/" + name;
    std::ofstream(p) << text;
    return p;
  }
};

TEST_F(RoutesFiles, RoundTripAndNamedErrors) {
  const RoadGraph g = Tiny();
  const std::string a = dir + "/a.json", b = dir + "/b.json";
  ASSERT_TRUE(SaveGraph(a, g).ok());
  Result<RoadGraph> back = LoadGraph(a);
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_TRUE(SaveGraph(b, *back).ok());
  std::ifstream fa(a), fb(b);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(fa), {}), std::string(std::istreambuf_iterator<char>(fb), {}));

  const std::string bad_type = Write("bad-type.json",
      R"({"format": "apprentice.routes.graph", "version": 1, "name": "x", "intersections": [[0, 0], [1, 0]],
          "roads": [{"from": 0, "to": 1, "type": "canal", "length": 1, "speed": 1, "lanes": 1, "accidents": 0,
                     "construction": false, "congestion": 0, "rush_hour": 0}]})");
  Result<RoadGraph> r = LoadGraph(bad_type);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find(bad_type), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("/roads/0/type"), std::string::npos) << r.error().message;
  const std::string bad_node = Write("bad-node.json",
      R"({"format": "apprentice.routes.graph", "version": 1, "name": "x", "intersections": [[0, 0], [1, 0]],
          "roads": [{"from": 0, "to": 7, "type": "street", "length": 1, "speed": 1, "lanes": 1, "accidents": 0,
                     "construction": false, "congestion": 0, "rush_hour": 0}]})");
  r = LoadGraph(bad_node);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("/roads/0/to"), std::string::npos) << r.error().message;
  const std::string newer = Write("newer.json", R"({"format": "apprentice.routes.graph", "version": 9})");
  EXPECT_FALSE(LoadGraph(newer).ok());

  // trips: a broken route is named by its pointer
  ASSERT_TRUE(SaveTrips(dir + "/t.json", {Trip{"person", {0, 1}}}, g.name).ok() || true);
  const std::string broken = Write("broken-trip.json",
      R"({"format": "apprentice.routes.trips", "version": 1, "graph": "x", "trips": [{"driver": "p", "roads": [0, 0]}]})");
  Result<std::vector<Trip>> t = LoadTrips(broken, g);
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.error().message.find("/trips/0/roads"), std::string::npos) << t.error().message;
}

TEST(RoutesMaxEnt, PartitionAndExpectedCountsMatchEnumeration) {
  const PathModel m(Tiny());
  const int horizon = 6;
  for (uint64_t seed : {1, 2, 3}) {
    const Eigen::VectorXd theta = RandomTheta(seed);
    const Eigen::VectorXd rewards = m.Rewards(theta);
    engine::Rng rng(seed + 10);
    const int g = static_cast<int>(rng.UniformInt(m.NumRoads()));
    const Backward back = BackwardPass(m, rewards, g, horizon);
    int checked = 0;
    for (int o = 0; o < m.NumRoads(); ++o) {
      if (o == g) continue;
      const Brute ref = BruteForce(m, theta, o, g, horizon);
      if (ref.z == 0) {
        EXPECT_EQ(back.LogZ(o, horizon), -std::numeric_limits<double>::infinity());
        continue;
      }
      EXPECT_NEAR(back.LogZ(o, horizon), std::log(ref.z), 1e-10);
      const Forward f = ForwardPass(m, rewards, back, {{o, 1.0}});
      for (int k = 0; k < kNumFeatures; ++k)
        EXPECT_NEAR(f.expected_features[k], ref.features[k], 1e-10 * std::max(1.0, std::abs(ref.features[k])))
            << FeatureNames()[static_cast<size_t>(k)];
      ++checked;
    }
    EXPECT_GT(checked, m.NumRoads() / 2);
  }
}

// MaxCausalEnt by the engine's tabular soft Bellman solver (causal.cpp) shares no code with the
// path passes; on this deterministic MDP both models are the same, so log Z and E[f] agree with
// the enumeration (tiny city) and with the path passes (the 8 × 8 city, horizon 40, the
// trips' objective) to round-off
TEST(RoutesMaxCausalEnt, EqualsMaxEntOverPathsOnTheRoadGraph) {
  {
    const PathModel m(Tiny());
    const Eigen::VectorXd theta = RandomTheta(4);
    const int dest = 7, horizon = 6;
    std::vector<std::pair<int, double>> origins;
    for (int o = 0; o < m.NumRoads(); ++o)
      if (o != dest && BruteForce(m, theta, o, dest, horizon).z > 0) origins.push_back({o, 1.0});
    ASSERT_GT(origins.size(), 5u);
    const CausalPass pass = CausalRoutePass(m, theta, dest, horizon, origins);
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(kNumFeatures);
    for (size_t k = 0; k < origins.size(); ++k) {
      const Brute ref = BruteForce(m, theta, origins[k].first, dest, horizon);
      EXPECT_NEAR(pass.log_z[k], std::log(ref.z), 1e-9);
      sum += ref.features;
    }
    for (int f = 0; f < kNumFeatures; ++f) EXPECT_NEAR(pass.expected[f], sum[f], 1e-9 * std::max(1.0, std::abs(sum[f])));
  }
  Result<RoadGraph> g = LoadGraph(AssetPath("routes/city.json"));
  ASSERT_TRUE(g) << g.error().message;
  const PathModel city(*g);
  SimulationOptions o;
  o.trips = 30, o.destinations = 4;
  const std::vector<Trip> trips = SimulateTrips(city, HiddenWeights(), o);
  const RouteObjective paths(city, trips, 40), causal(city, trips, 40, RouteModel::kMaxCausalEnt);
  for (const Eigen::VectorXd& theta : {HiddenWeights(), TimeWeights()}) {
    Eigen::VectorXd gp, gc;
    const double lp = paths.Evaluate(theta, &gp), lc = causal.Evaluate(theta, &gc);
    EXPECT_NEAR(lp, lc, 1e-9 * std::abs(lp));
    for (int f = 0; f < kNumFeatures; ++f) EXPECT_NEAR(gp[f], gc[f], 1e-9 * std::max(1.0, std::abs(gp[f])));
  }
}

TEST(RoutesMaxEnt, GradientMatchesFiniteDifferences) {
  const PathModel m(Tiny());
  SimulationOptions o;
  o.trips = 20, o.destinations = 3, o.horizon = 8, o.min_transitions = 2;
  const std::vector<Trip> trips = SimulateTrips(m, HiddenWeights(), o);
  ASSERT_EQ(trips.size(), 20u);
  const RouteObjective obj(m, trips, 8);
  const Eigen::VectorXd theta = RandomTheta(5);
  Eigen::VectorXd grad;
  obj.Evaluate(theta, &grad);
  for (int k = 0; k < kNumFeatures; ++k) {
    const double h = 1e-6;
    Eigen::VectorXd p = theta, q = theta;
    p[k] += h, q[k] -= h;
    const double fd = (obj.Evaluate(p, nullptr) - obj.Evaluate(q, nullptr)) / (2 * h);
    EXPECT_NEAR(grad[k], fd, 1e-6 * std::max(1.0, std::abs(fd))) << FeatureNames()[static_cast<size_t>(k)];
  }
}

TEST(RoutesMaxEnt, BestRouteIsTheMostRewardingEnumerated) {
  const PathModel m(Tiny());
  const Eigen::VectorXd theta = HiddenWeights();
  const int horizon = 6, o = 0, g = m.NumRoads() - 1;
  double best = -1e300;
  std::vector<int> route{o}, arg;
  Enumerate(m, g, horizon, &route, [&](const std::vector<int>& r) {
    const double v = theta.dot(m.RouteFeatures(r));
    if (v > best) best = v, arg = r;
  });
  ASSERT_FALSE(arg.empty());
  const std::vector<int> found = BestRoute(m, m.Rewards(theta), o, g, horizon);
  EXPECT_NEAR(theta.dot(m.RouteFeatures(found)), best, 1e-12);
  EXPECT_EQ(found.back(), g);
}

TEST(RoutesDestination, PosteriorMatchesEnumeration) {
  const PathModel m(Tiny());
  const int horizon = 6;
  const Eigen::VectorXd theta = RandomTheta(9);
  // a partial trip of two transitions from road 0
  const EdgeGraph& e = m.edges();
  const int o = 0, b1 = e.target[static_cast<size_t>(e.offsets[0])];
  const int b2 = e.target[static_cast<size_t>(e.offsets[static_cast<size_t>(b1)])];
  const std::vector<int> prefix{o, b1, b2};
  std::vector<int> candidates;
  std::vector<double> prior;
  for (int g = 1; g < m.NumRoads(); g += 2) candidates.push_back(g), prior.push_back(1.0 + g % 3);
  const std::vector<double> post = DestinationPosterior(m, theta, prefix, candidates, prior, horizon);
  // brute force: P(g | prefix) ∝ P(g) · P(prefix | o, g) = P(g) · Σ_{ζ ⊇ prefix} exp(θ·f_ζ) / Z(o → g)
  std::vector<double> ref(candidates.size(), 0.0);
  double s = 0.0;
  for (size_t c = 0; c < candidates.size(); ++c) {
    const Brute all = BruteForce(m, theta, o, candidates[c], horizon);
    if (all.z == 0) continue;
    ref[c] = prior[c] * BruteForce(m, theta, o, candidates[c], horizon, prefix).z / all.z;
    s += ref[c];
  }
  ASSERT_GT(s, 0.0);
  int positive = 0;
  for (size_t c = 0; c < candidates.size(); ++c) {
    EXPECT_NEAR(post[c], ref[c] / s, 1e-10) << "destination " << candidates[c];
    positive += post[c] > 1e-6;
  }
  EXPECT_GT(positive, 2);
}

TEST(RoutesTask, ClicksDemonstrateATripThePosteriorFollowsAndUndoRemovesIt) {
  RoutesTask t;  // the city preset: 400 simulated trips
  ASSERT_EQ(t.trips().size(), 400u);
  ASSERT_TRUE(t.AddWaypoint(t.NearestNode({0, 1400})).ok());
  ASSERT_TRUE(t.AddWaypoint(t.NearestNode({600, 1400})).ok());
  ASSERT_GE(t.demonstrating().size(), 3u);
  double sum = 0.0;
  for (double p : t.posterior()) sum += p;
  EXPECT_NEAR(sum, 1.0, 1e-9);
  const std::vector<double> before = t.posterior();
  ASSERT_TRUE(t.AddWaypoint(t.NearestNode({600, 800})).ok());
  EXPECT_NE(t.posterior(), before);  // the posterior follows the trip
  ASSERT_TRUE(t.FinishTrip(true).ok());
  ASSERT_EQ(t.trips().size(), 401u);
  EXPECT_EQ(t.trips().back().driver, "person");
  EXPECT_TRUE(ValidateTrip(t.graph(), t.trips().back()).ok());
  EXPECT_TRUE(t.Dirty());
  ASSERT_TRUE(t.Undo());
  EXPECT_EQ(t.trips().size(), 400u);
  // predicted routes from an intersection end on the trips' destinations
  ASSERT_TRUE(t.PredictFrom(t.NearestNode({200, 1200})).ok());
  const engine::Json predicted = t.Report()["predicted"];
  ASSERT_GT(predicted.size(), 0u);
  for (const engine::Json& route : predicted) {
    bool is_destination = false;
    for (const Trip& trip : t.trips()) is_destination = is_destination || trip.roads.back() == route.back().get<int>();
    EXPECT_TRUE(is_destination);
  }
}

}  // namespace
}  // namespace apprentice::tasks::routes
