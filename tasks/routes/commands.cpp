#include "tasks/routes/commands.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <map>

#include "engine/json_io.h"
#include "tasks/routes/learning.h"

namespace apprentice::tasks::routes {
namespace {

using namespace batch;  // Args, Command, CommandError, Unwrap, Check, IntArg, DoubleArg
using engine::Json;

Json WeightsJson(const Eigen::VectorXd& v) {
  Json j = Json::object();
  for (int k = 0; k < kNumFeatures; ++k) j[FeatureNames()[static_cast<size_t>(k)]] = v[k];
  return j;
}

CityOptions CityFrom(const Args& args) {
  CityOptions c;
  c.columns = static_cast<int>(IntArg(args, "columns", 2, 1000));
  c.rows = static_cast<int>(IntArg(args, "rows", 2, 1000));
  c.seed = static_cast<uint64_t>(IntArg(args, "seed", 0, 1'000'000'000));
  return c;
}

SimulationOptions SimulationFrom(const Args& args) {
  SimulationOptions o;
  o.trips = static_cast<int>(IntArg(args, "trips", 1, static_cast<long long>(kMaxTrips)));
  o.destinations = static_cast<int>(IntArg(args, "destinations", 1, 10000));
  o.horizon = static_cast<int>(IntArg(args, "horizon", 1, 1000));
  o.seed = static_cast<uint64_t>(IntArg(args, "trip-seed", 0, 1'000'000'000));
  return o;
}

int GenerateCommand(const Args& args, std::ostream& out, std::ostream& err) {
  const std::string dir = args.Get("out");
  const PathModel m(GenerateCity(CityFrom(args)));
  const std::vector<Trip> trips = SimulateTrips(m, HiddenWeights(), SimulationFrom(args));
  Check(SaveGraph(dir + "/city.json", m.graph()));
  Check(SaveTrips(dir + "/trips.json", trips, m.graph().name));
  err << m.graph().name << ": " << m.graph().nodes.size() << " intersections, " << m.graph().roads.size() << " roads, "
      << m.edges().NumTransitions() << " transitions; " << trips.size() << " simulated trips\n";
  out << engine::FormatJson(Json{{"format", "apprentice.report"}, {"version", 1},
                                 {"written", Json::array({dir + "/city.json", dir + "/trips.json"})}})
      << "\n";
  return 0;
}

struct Loaded {
  std::shared_ptr<const PathModel> model;
  std::vector<Trip> train, test;
  int horizon = 40;
};

Loaded Load(const Args& args) {
  Loaded d;
  d.model = std::make_shared<const PathModel>(Unwrap(LoadGraph(args.Get("graph"))));
  std::vector<Trip> trips = Unwrap(LoadTrips(args.Get("trips"), d.model->graph()));
  d.horizon = static_cast<int>(IntArg(args, "horizon", 1, 1000));
  const double share = DoubleArg(args, "test-share");
  if (!(share > 0.0 && share < 1.0)) throw CommandError{"--test-share must be between 0 and 1", 2};
  const size_t n_test = static_cast<size_t>(std::lround(share * static_cast<double>(trips.size())));
  if (n_test == 0 || n_test >= trips.size()) throw CommandError{"too few trips to hold some out (" + std::to_string(trips.size()) + ")"};
  d.train.assign(trips.begin(), trips.end() - static_cast<std::ptrdiff_t>(n_test));
  d.test.assign(trips.end() - static_cast<std::ptrdiff_t>(n_test), trips.end());
  return d;
}

Eigen::VectorXd Learn(const Loaded& d, const std::string& id, int iterations, double* seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  auto learner = Unwrap(MakeRouteLearner(id, {{"iterations", iterations}}, d.model, d.train, d.horizon));
  Check(learners::RunToCompletion(*learner, std::stop_token()));
  *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return learner->Learned().weights;
}

// the time-based model's one free number, its scale s in θ = s·(−1 per minute), fitted by
// maximum likelihood (golden section on the training trips), so its log-loss is comparable
Eigen::VectorXd FittedTimeWeights(const Loaded& d) {
  const RouteObjective obj(*d.model, d.train, d.horizon);
  auto f = [&](double s) { return obj.Evaluate(s * TimeWeights(), nullptr); };
  double a = 0.0, b = 50.0;
  const double r = (std::sqrt(5.0) - 1) / 2;
  for (int k = 0; k < 60; ++k) {
    const double c = b - r * (b - a), e = a + r * (b - a);
    if (f(c) > f(e)) b = e;
    else a = c;
  }
  return (a + b) / 2 * TimeWeights();
}

Json MetricsJson(const RouteMetrics& m) {
  return Json{{"matching", m.matching}, {"match90", m.match90}, {"exact", m.exact}, {"log_likelihood", m.log_likelihood}, {"trips", m.trips}};
}

int LearnCommand(const Args& args, std::ostream& out, std::ostream& err) {
  const Loaded d = Load(args);
  const int iterations = static_cast<int>(IntArg(args, "iterations", 1, 10000));
  double maxent_s = 0, mmp_s = 0, causal_s = 0, action_s = 0;
  const Eigen::VectorXd maxent = Learn(d, "routes-maxent", iterations, &maxent_s);
  const Eigen::VectorXd action = Learn(d, "routes-action", iterations, &action_s);
  const Eigen::VectorXd causal = Learn(d, "routes-maxcausalent", iterations, &causal_s);
  const Eigen::VectorXd mmp = Learn(d, "routes-mmp", iterations, &mmp_s);
  const std::vector<std::pair<std::string, Eigen::VectorXd>> models = {
      {"time-based (fastest, scale fitted)", FittedTimeWeights(d)}, {"max margin (MMP)", mmp}, {"action-based (per decision, ∝ exp Q*)", action}, {"MaxEnt over routes", maxent},
      {"MaxCausalEnt (engine soft Bellman solver)", causal}, {"the drivers' hidden weights (oracle)", HiddenWeights()}};
  err << "| model | matching | 90 % match | exact | log-likelihood per trip | cos ∠(θ, θ*) |\n|---|---|---|---|---|---|\n";
  Json rows = Json::array();
  for (const auto& [name, theta] : models) {
    // the action-based model is scored as itself: its most likely route, its per-decision likelihood
    const RouteMetrics m = name.rfind("action-based", 0) == 0 ? EvaluateActionRoutes(*d.model, theta, d.test, d.horizon)
                                                         : EvaluateRoutes(*d.model, theta, d.test, d.horizon);
    char line[256];
    std::snprintf(line, sizeof line, "| %s | %.2f %% | %.2f %% | %.2f %% | %.3f | %.3f |\n", name.c_str(), 100 * m.matching,
                  100 * m.match90, 100 * m.exact, m.log_likelihood, Cosine(theta, HiddenWeights()));
    err << line;
    rows.push_back(Json{{"model", name}, {"metrics", MetricsJson(m)}, {"cosine_to_hidden", Cosine(theta, HiddenWeights())},
                        {"weights", WeightsJson(theta)}});
  }
  err << "|θ_MaxEnt − θ_MaxCausalEnt|∞ = " << (maxent - causal).cwiseAbs().maxCoeff() << "\n";
  err << "MaxEnt " << maxent_s << " s, MaxCausalEnt " << causal_s << " s, MMP " << mmp_s << " s, action-based " << action_s << " s (" << iterations << " iterations each, " << d.train.size()
      << " training trips, " << d.test.size() << " held out)\n";
  out << engine::FormatJson(Json{{"format", "apprentice.report"}, {"version", 1}, {"task", "routes"}, {"horizon", d.horizon},
                                 {"train_trips", d.train.size()}, {"test_trips", d.test.size()}, {"iterations", iterations},
                                 {"seconds", Json{{"maxent", maxent_s}, {"maxcausalent", causal_s}, {"mmp", mmp_s}, {"action", action_s}}}, {"models", rows}})
      << "\n";
  return 0;
}

int PredictCommand(const Args& args, std::ostream& out, std::ostream& err) {
  const Loaded d = Load(args);
  const int iterations = static_cast<int>(IntArg(args, "iterations", 1, 10000));
  double seconds = 0;
  const Eigen::VectorXd theta = Learn(d, "routes-maxent", iterations, &seconds);
  std::map<int, double> count;
  for (const Trip& t : d.train) count[t.roads.back()] += 1.0;
  std::vector<int> candidates;
  std::vector<double> prior;
  for (const auto& [r, c] : count) candidates.push_back(r), prior.push_back(c / static_cast<double>(d.train.size()));
  err << "| trip seen | MAP destination correct | mean P(true destination) | prior's MAP correct |\n|---|---|---|---|\n";
  Json rows = Json::array();
  std::vector<Backward> backs;
  const Eigen::VectorXd rewards = d.model->Rewards(theta);
  for (int g : candidates) backs.push_back(BackwardPass(*d.model, rewards, g, d.horizon));
  const size_t map_prior = static_cast<size_t>(std::max_element(prior.begin(), prior.end()) - prior.begin());
  for (const double fraction : {0.0, 0.2, 0.4, 0.6, 0.8, 0.9}) {
    double correct = 0, p_true = 0, prior_correct = 0;
    int n = 0;
    for (const Trip& t : d.test) {
      const size_t seen = 1 + static_cast<size_t>(std::floor(fraction * static_cast<double>(t.roads.size() - 1)));
      const std::vector<int> prefix(t.roads.begin(), t.roads.begin() + static_cast<std::ptrdiff_t>(std::min(seen, t.roads.size() - 1)));
      const std::vector<double> post = DestinationPosterior(backs, prefix, prior);
      const size_t best = static_cast<size_t>(std::max_element(post.begin(), post.end()) - post.begin());
      const auto it = std::find(candidates.begin(), candidates.end(), t.roads.back());
      const double p = it == candidates.end() ? 0.0 : post[static_cast<size_t>(it - candidates.begin())];
      correct += candidates[best] == t.roads.back() ? 1 : 0;
      prior_correct += candidates[map_prior] == t.roads.back() ? 1 : 0;
      p_true += p;
      ++n;
    }
    char line[160];
    std::snprintf(line, sizeof line, "| %.0f %% | %.1f %% | %.3f | %.1f %% |\n", 100 * fraction, 100 * correct / n, p_true / n,
                  100 * prior_correct / n);
    err << line;
    rows.push_back(Json{{"fraction_seen", fraction}, {"map_correct", correct / n}, {"mean_p_true", p_true / n},
                        {"prior_map_correct", prior_correct / n}});
  }
  out << engine::FormatJson(Json{{"format", "apprentice.report"}, {"version", 1}, {"task", "routes"}, {"destinations", candidates.size()},
                                 {"test_trips", d.test.size()}, {"rows", rows}})
      << "\n";
  return 0;
}

int GradientCommand(const Args& args, std::ostream& out, std::ostream& err) {
  const auto t0 = std::chrono::steady_clock::now();
  const PathModel m(GenerateCity(CityFrom(args)));
  SimulationOptions o = SimulationFrom(args);
  o.noise = 0.0;  // one backward pass per destination to simulate: the timing is the gradient's
  const std::vector<Trip> trips = SimulateTrips(m, HiddenWeights(), o);
  const RouteObjective obj(m, trips, o.horizon);
  const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto t1 = std::chrono::steady_clock::now();
  const std::clock_t c1 = std::clock();
  Eigen::VectorXd grad;
  const double ll = obj.Evaluate(TimeWeights(), &grad);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
  // the process's CPU time too: on a shared machine the wall time counts other people's work
  const double cpu = static_cast<double>(std::clock() - c1) / CLOCKS_PER_SEC;
  err << m.graph().roads.size() << " roads, " << m.edges().NumTransitions() << " transitions, " << trips.size() << " trips to "
      << o.destinations << " destinations, horizon " << o.horizon << ": one gradient " << seconds << " s wall, " << cpu << " s CPU (setup " << setup << " s)\n";
  out << engine::FormatJson(Json{{"format", "apprentice.report"}, {"version", 1}, {"roads", m.graph().roads.size()},
                                 {"transitions", m.edges().NumTransitions()}, {"trips", trips.size()}, {"log_likelihood", ll},
                                 {"gradient_seconds", seconds}, {"gradient_cpu_seconds", cpu}})
      << "\n";
  return 0;
}

int ImportCommand(const Args& args, std::ostream& out, std::ostream& err) {
  const RoadGraph g = Unwrap(ImportOsm(args.Get("osm")));
  const std::string path = args.Get("out");
  Check(SaveGraph(path, g));
  const PathModel m(g);
  int counts[kNumRoadTypes] = {};
  for (const Road& r : g.roads) ++counts[static_cast<int>(r.type)];
  Json types = Json::object();
  for (int k = 0; k < kNumRoadTypes; ++k) types[RoadTypeName(static_cast<RoadType>(k))] = counts[k];
  err << args.Get("osm") << ": " << g.nodes.size() << " intersections, " << g.roads.size() << " roads, "
      << m.edges().NumTransitions() << " transitions -> " << path << "\n";
  out << engine::FormatJson(Json{{"format", "apprentice.report"}, {"version", 1}, {"intersections", g.nodes.size()},
                                 {"roads", g.roads.size()}, {"transitions", m.edges().NumTransitions()}, {"road_types", types},
                                 {"written", Json::array({path})}})
      << "\n";
  return 0;
}

std::vector<OptionSpec> CityOptionsSpec() {
  return {{"columns", "N", "intersections east-west", "8"},     {"rows", "N", "intersections north-south", "8"},
          {"seed", "S", "the city's seed", "1"},                {"trips", "N", "simulated trips", "400"},
          {"destinations", "N", "drop-off roads", "16"},        {"horizon", "N", "routes of at most N roads", "40"},
          {"trip-seed", "S", "the drivers' seed", "7"}};
}

std::vector<OptionSpec> DataSpec() {
  return {{"graph", "FILE", "road graph", "assets/routes/city.json"},
          {"trips", "FILE", "trips on it", "assets/routes/trips.json"},
          {"test-share", "X", "share of the trips (the last ones) held out", "0.25"},
          {"horizon", "N", "routes of at most N roads", "40"},
          {"iterations", "N", "learner iterations", "60"}};
}

}  // namespace

std::vector<batch::TaskCommand> BatchCommands() {
  std::vector<batch::TaskCommand> commands;
  std::vector<OptionSpec> gen = CityOptionsSpec();
  gen.insert(gen.begin(), {"out", "DIR", "folder to write city.json and trips.json", "assets/routes"});
  commands.push_back({"routes-generate", "a seeded city and its simulated taxi trips",
                      Command{CommandSpec("apprentice routes-generate [--out DIR] [--columns N] [--rows N] [--seed S] [--trips N] …",
                                          "Generates a seeded city (grid, arterials, one-way streets, a ring highway with "
                                          "ramps) and trips of simulated drivers with hidden preferences (docs/routes.md).",
                                          gen),
                              GenerateCommand}});
  commands.push_back({"routes-learn", "Ziebart et al. 2008 Table 1 on held-out simulated trips",
                      Command{CommandSpec("apprentice routes-learn [--graph FILE] [--trips FILE] [--test-share X] [--iterations N]",
                                          "Learns MaxEnt over routes and MMP from the first trips, and reports route matching, "
                                          "90 % match, exact matches and the log-likelihood per held-out trip beside the "
                                          "time-based model (markdown on stderr, JSON on stdout).",
                                          DataSpec()),
                              LearnCommand}});
  commands.push_back({"routes-predict", "destination prediction against the share of the trip seen",
                      Command{CommandSpec("apprentice routes-predict [--graph FILE] [--trips FILE] [--test-share X] [--iterations N]",
                                          "Learns MaxEnt from the first trips and predicts each held-out trip's destination "
                                          "by Bayes' rule over partition functions from 0 … 90 % of its roads.",
                                          DataSpec()),
                              PredictCommand}});
  commands.push_back({"routes-import", "an OpenStreetMap XML extract as a road graph",
                      Command{CommandSpec("apprentice routes-import --osm FILE.osm [--out FILE.json]",
                                          "Reads the drivable highway=* ways of an OSM XML file (libosmium) into a road "
                                          "graph and saves it as JSON (docs/routes.md, \"OpenStreetMap\").",
                                          {{"osm", "FILE", "OpenStreetMap XML", "assets/routes/small-town.osm"},
                                           {"out", "FILE", "road graph to write", "small-town.json"}}),
                              ImportCommand}});
  commands.push_back({"routes-gradient", "time one MaxEnt gradient on a generated city",
                      Command{CommandSpec("apprentice routes-gradient [--columns N] [--rows N] [--trips N] …",
                                          "Generates a city and simulated trips and times one exact MaxEnt gradient.",
                                          CityOptionsSpec()),
                              GradientCommand}});
  return commands;
}

}  // namespace apprentice::tasks::routes
