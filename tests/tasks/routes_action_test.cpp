// The action-based baseline of Ziebart et al. 2008 (P(next road) ∝ exp Q*): its label bias
// against MaxEnt on a hand-built graph (ALGORITHMS.md §5, values derived by hand), its gradient
// against finite differences, and its learning; the sparse backward passes against a dense
// reference on a graph whose roads lie mostly out of the horizon's reach; the workbench's posterior
// after a change of weights (the backward passes it keeps are made again).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include "tasks/routes/learning.h"
#include "tasks/routes/session.h"

namespace apprentice::tasks::routes {
namespace {

// o → x1 → y → g, o → x2 → z1 → w1 → g and o → x2 → z2 → w2 → g: three routes, all one-way
RoadGraph LabelBiasGraph() {
  RoadGraph g;
  g.nodes = {{0, 0}, {100, 0}, {200, 100}, {200, -100}, {400, 0}, {500, 0}, {300, -50}, {300, -150}};
  auto road = [&](int a, int b) {
    Road r;
    r.from = a, r.to = b;
    r.length = std::hypot(g.nodes[static_cast<size_t>(b)].x - g.nodes[static_cast<size_t>(a)].x,
                          g.nodes[static_cast<size_t>(b)].y - g.nodes[static_cast<size_t>(a)].y);
    g.roads.push_back(r);
  };
  road(0, 1);  // 0 o
  road(1, 2);  // 1 x1
  road(2, 4);  // 2 y
  road(1, 3);  // 3 x2
  road(3, 6);  // 4 z1
  road(6, 4);  // 5 w1
  road(3, 7);  // 6 z2
  road(7, 4);  // 7 w2
  road(4, 5);  // 8 g
  return g;
}

TEST(RoutesActionBased, LabelBiasAgainstMaxEnt) {
  const PathModel m(LabelBiasGraph());
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(kNumFeatures);  // every route equally good
  const std::vector<std::vector<int>> routes = {{0, 1, 2, 8}, {0, 3, 4, 5, 8}, {0, 3, 6, 7, 8}};
  const double action[] = {0.5, 0.25, 0.25};  // by hand: ½ at o, then ½ · ½ at x2
  const Backward back = BackwardPass(m, m.Rewards(zero), 8, 10);
  for (size_t k = 0; k < routes.size(); ++k) {
    const std::vector<Trip> one = {Trip{"person", routes[k]}};
    EXPECT_NEAR(std::exp(ActionLogLikelihood(m, zero, one, 10, nullptr)), action[k], 1e-12) << "route " << k;
    EXPECT_NEAR(std::exp(RouteLogLikelihood(m, zero, back, routes[k])), 1.0 / 3.0, 1e-12) << "route " << k;
  }
  // the action model's most likely route is the one behind the single branch
  const RouteMetrics metrics = EvaluateActionRoutes(m, zero, {Trip{"person", routes[0]}}, 10);
  EXPECT_EQ(metrics.exact, 1.0);
  EXPECT_NEAR(metrics.log_likelihood, std::log(0.5), 1e-12);
}

const PathModel& Town() {
  static const PathModel m = [] {
    CityOptions c;
    c.columns = c.rows = 4, c.seed = 2;
    return PathModel(GenerateCity(c));
  }();
  return m;
}

TEST(RoutesActionBased, GradientMatchesFiniteDifferences) {
  const PathModel& m = Town();
  SimulationOptions o;
  o.trips = 30, o.destinations = 4, o.horizon = 12, o.min_transitions = 2;
  const std::vector<Trip> trips = SimulateTrips(m, HiddenWeights(), o);
  ASSERT_EQ(trips.size(), 30u);
  const Eigen::VectorXd theta = 0.8 * HiddenWeights() + 0.1 * Eigen::VectorXd::LinSpaced(kNumFeatures, -1.0, 1.0);
  Eigen::VectorXd grad;
  const double ll = ActionLogLikelihood(m, theta, trips, 12, &grad);
  ASSERT_TRUE(std::isfinite(ll));
  ASSERT_GT(grad.norm(), 1e-3);
  for (int k = 0; k < kNumFeatures; ++k) {
    const double h = 1e-6;
    Eigen::VectorXd p = theta, q = theta;
    p[k] += h, q[k] -= h;
    const double fd = (ActionLogLikelihood(m, p, trips, 12, nullptr) - ActionLogLikelihood(m, q, trips, 12, nullptr)) / (2 * h);
    EXPECT_NEAR(grad[k], fd, 1e-6 * std::max(1.0, std::abs(fd))) << FeatureNames()[static_cast<size_t>(k)];
  }
}

TEST(RoutesActionBased, LearningRaisesHeldOutLikelihoodAndMatching) {
  const PathModel& m = Town();
  auto shared = std::make_shared<const PathModel>(m.graph());
  SimulationOptions o;
  o.trips = 160, o.destinations = 6, o.horizon = 20, o.seed = 5;
  const std::vector<Trip> all = SimulateTrips(*shared, HiddenWeights(), o);
  const std::vector<Trip> train(all.begin(), all.begin() + 120), test(all.begin() + 120, all.end());
  auto learner = MakeRouteLearner("routes-action", {{"iterations", 25}}, shared, train, 20);
  ASSERT_TRUE(learner.ok());
  ASSERT_TRUE(learners::RunToCompletion(**learner, std::stop_token()).ok());
  const Eigen::VectorXd theta = (*learner)->Learned().weights;
  const RouteMetrics start = EvaluateActionRoutes(*shared, TimeWeights(), test, 20);
  const RouteMetrics learned = EvaluateActionRoutes(*shared, theta, test, 20);
  EXPECT_GT(learned.log_likelihood, start.log_likelihood + 1.0);
  EXPECT_GT(learned.matching, start.matching);
  EXPECT_GT(Cosine(theta, HiddenWeights()), Cosine(TimeWeights(), HiddenWeights()) + 0.2);
}

// logZ_n by the dense recursion over every road (the form before the sparse passes)
std::vector<std::vector<double>> DenseLogZ(const PathModel& m, const Eigen::VectorXd& r, int g, int horizon) {
  const double inf = std::numeric_limits<double>::infinity();
  const EdgeGraph& e = m.edges();
  std::vector<std::vector<double>> z(static_cast<size_t>(horizon) + 1, std::vector<double>(static_cast<size_t>(m.NumRoads()), -inf));
  z[0][static_cast<size_t>(g)] = 0.0;
  for (int n = 1; n <= horizon; ++n)
    for (int a = 0; a < m.NumRoads(); ++a) {
      if (a == g) {
        z[static_cast<size_t>(n)][static_cast<size_t>(a)] = 0.0;
        continue;
      }
      double s = 0.0;
      for (int t = e.offsets[static_cast<size_t>(a)]; t < e.offsets[static_cast<size_t>(a) + 1]; ++t)
        s += std::exp(r[t] + z[static_cast<size_t>(n) - 1][static_cast<size_t>(e.target[static_cast<size_t>(t)])]);
      if (s > 0) z[static_cast<size_t>(n)][static_cast<size_t>(a)] = std::log(s);
    }
  return z;
}

TEST(RoutesSparsePasses, EqualTheDenseRecursionWhereMostRoadsAreOutOfReach) {
  CityOptions c;
  c.columns = c.rows = 9, c.seed = 6;
  const PathModel m(GenerateCity(c));
  const Eigen::VectorXd r = m.Rewards(HiddenWeights());
  const int g = 40, horizon = 5;
  const Backward back = BackwardPass(m, r, g, horizon);
  const auto dense = DenseLogZ(m, r, g, horizon);
  int finite = 0;
  for (int n = 0; n <= horizon; ++n)
    for (int a = 0; a < m.NumRoads(); ++a) {
      const double want = dense[static_cast<size_t>(n)][static_cast<size_t>(a)], got = back.LogZ(a, n);
      if (std::isinf(want)) {
        EXPECT_TRUE(std::isinf(got) && got < 0) << "road " << a << ", n " << n;
      } else {
        EXPECT_NEAR(got, want, 1e-12) << "road " << a << ", n " << n;
        ++finite;
      }
    }
  EXPECT_GT(finite, 20);
  EXPECT_LT(back.count[static_cast<size_t>(horizon)], m.NumRoads() / 2);  // the point: few roads in reach
  // every trip from a road in reach ends on g (the origin g itself counted once, on the spot)
  std::vector<std::pair<int, double>> origins;
  for (int k = 0; k < back.count[static_cast<size_t>(horizon)]; k += 3) origins.push_back({back.order[static_cast<size_t>(k)], 1.0});
  const Forward f = ForwardPass(m, r, back, origins);
  EXPECT_NEAR(f.road_visits[g], static_cast<double>(origins.size()), 1e-9);
}

TEST(RoutesTask, PosteriorFollowsNewWeights) {
  RoutesTask t;  // the city preset
  ASSERT_TRUE(t.AddWaypoint(t.NearestNode({0, 1400})).ok());
  ASSERT_TRUE(t.AddWaypoint(t.NearestNode({600, 1400})).ok());
  const std::vector<double> time_based = t.posterior();
  t.SetWeights(HiddenWeights(), "hidden");
  auto model = t.Model();
  std::map<int, double> count;
  for (const Trip& trip : t.trips()) count[trip.roads.back()] += 1.0;
  std::vector<int> candidates;
  std::vector<double> prior;
  for (const auto& [r, n] : count) candidates.push_back(r), prior.push_back(n / static_cast<double>(t.trips().size()));
  const std::vector<double> want = DestinationPosterior(*model, HiddenWeights(), t.demonstrating(), candidates, prior, RoutesTask::kHorizon);
  ASSERT_EQ(t.posterior().size(), want.size());
  double change = 0.0;
  for (size_t k = 0; k < want.size(); ++k) {
    EXPECT_NEAR(t.posterior()[k], want[k], 1e-12);
    change += std::abs(want[k] - time_based[k]);
  }
  EXPECT_GT(change, 1e-3);  // the weights matter, so stale passes would show
}

// On a city larger than the horizon's reach the workbench makes the passes only toward the
// candidates the trip's origin can reach: the posterior is still the full one
TEST(RoutesTask, PosteriorWithCandidatesOutOfReachEqualsTheFullOne) {
  CityOptions c;
  c.columns = c.rows = 50, c.seed = 8;
  const PathModel m(GenerateCity(c));
  SimulationOptions o;
  o.trips = 80, o.destinations = 10, o.noise = 0.0, o.seed = 3;
  const std::vector<Trip> trips = SimulateTrips(m, HiddenWeights(), o);
  const std::string dir = std::filesystem::temp_directory_path().string();
  const std::string graph = dir + "/apprentice-reach-city.json", trips_path = dir + "/apprentice-reach-trips.json";
  ASSERT_TRUE(SaveGraph(graph, m.graph()));
  ASSERT_TRUE(SaveTrips(trips_path, trips, m.graph().name));
  RoutesTask t;
  ASSERT_TRUE(t.Open(graph));
  ASSERT_TRUE(t.OpenDemonstrations(trips_path));
  const Trip& along = trips.front();
  ASSERT_GE(along.roads.size(), 5u);
  ASSERT_TRUE(t.AddWaypoint(m.graph().roads[static_cast<size_t>(along.roads[1])].from));
  ASSERT_TRUE(t.AddWaypoint(m.graph().roads[static_cast<size_t>(along.roads[4])].to));
  std::vector<double> prior;
  std::map<int, double> count;
  for (const Trip& trip : trips) count[trip.roads.back()] += 1.0;
  for (const auto& [r, n] : count) prior.push_back(n / static_cast<double>(trips.size()));
  const std::vector<double> want = DestinationPosterior(m, t.weights(), t.demonstrating(), t.candidates(), prior, RoutesTask::kHorizon);
  ASSERT_EQ(t.posterior().size(), want.size());
  int zero = 0;
  for (size_t k = 0; k < want.size(); ++k) {
    EXPECT_NEAR(t.posterior()[k], want[k], 1e-12);
    zero += want[k] == 0.0;
  }
  EXPECT_GT(zero, 0);  // some candidates out of reach: the case of the skipped passes
  EXPECT_LT(zero, static_cast<int>(want.size()));
  std::filesystem::remove(graph), std::filesystem::remove(trips_path);
}

// At 1024 px the status bar holds this text, a 30 px gap and the host's message (the UI font is
// about 7.5 px a character): the task leaves its message to the host instead of repeating it
TEST(RoutesTask, StatusLineLeavesTheMessageToTheHostAndFits) {
  RoutesTask t;
  std::string said;
  TaskHost host;
  host.say = [&](const std::string& text, bool) { said = text; };
  t.SetHost(host);
  t.SetDrawing(true);
  t.Hover(engine::Vec2{20.0f, 20.0f});
  ASSERT_TRUE(t.SetRoad(0, RoadType::kArterial, 70.0, 2).ok());
  ASSERT_FALSE(said.empty());
  const std::string status = t.StatusText();
  EXPECT_EQ(status.find(said), std::string::npos) << status;
  size_t chars = 0;  // UTF-8 characters of both
  for (const std::string& s : {status, said})
    for (unsigned char ch : s) chars += (ch & 0xc0) != 0x80;
  EXPECT_LE(static_cast<double>(chars) * 7.5 + 30.0, 1000.0) << status << " | " << said;
}

}  // namespace
}  // namespace apprentice::tasks::routes
