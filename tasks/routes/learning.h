#pragma once
// Learning route preferences (docs/routes.md): simulated drivers with hidden preferences, the
// MaxEnt IRL objective over their trips (Ziebart et al. 2008; path_model.h), its L-BFGS ascent and
// the Maximum Margin Planning baseline (Ratliff, Bagnell & Zinkevich 2006) as learners::Learners,
// and the study's metrics on held-out trips. No GL, no ImGui.

#include <Eigen/Core>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/learners/learner.h"
#include "engine/learners/run.h"
#include "engine/learners/registry.h"
#include "tasks/routes/path_model.h"

namespace apprentice::tasks::routes {

/// The simulated drivers' hidden reward weights θ* (negative costs; docs/routes.md, "Drivers").
Eigen::VectorXd HiddenWeights();
/// The time-based baseline: θ = −1 per free-flow minute (the fastest route).
Eigen::VectorXd TimeWeights();

struct SimulationOptions {
  int trips = 300;
  int destinations = 16;  ///< drop-off roads the trips end on (drawn once; taxi drop-offs cluster)
  double noise = 0.2;     ///< each trip's driver: θ* scaled per feature by (1 + noise·N(0, 1));
                          ///< 0: one backward pass per destination (fast on large graphs)
  int horizon = 40;       ///< routes of at most this many transitions
  int min_transitions = 4;
  uint64_t seed = 7;
};
/// Trips of simulated drivers on `m`: a seeded origin and destination each, the route drawn from
/// P(ζ | θ_driver) (path_model.h). Deterministic in the seed.
std::vector<Trip> SimulateTrips(const PathModel& m, const Eigen::VectorXd& hidden, const SimulationOptions& o);

/// MaxCausalEnt toward one destination (causal.cpp; Ziebart, Bagnell & Dey 2010) by the engine's
/// finite-horizon soft solver on the road graph as a tabular MDP: log Z(o → g) of each origin
/// (in order) and the expected features summed over the origins (their counts as weights).
struct CausalPass {
  std::vector<double> log_z;
  Eigen::VectorXd expected;
};
CausalPass CausalRoutePass(const PathModel& m, const Eigen::VectorXd& theta, int destination, int horizon,
                           const std::vector<std::pair<int, double>>& origins);

/// How RouteObjective computes log Z and E[f]: path_model.cpp's passes (MaxEnt over paths,
/// Ziebart et al. 2008) or the engine's causal soft Bellman solver (causal.cpp).
/// kActionBased: the paper's per-decision baseline (action_model.cpp), not a MaxEnt model.
enum class RouteModel { kMaxEntPaths, kMaxCausalEnt, kActionBased };

/// The MaxEnt log-likelihood of trips, grouped by destination (one backward and one forward pass
/// per destination, all its trips' origins at once).
class RouteObjective {
 public:
  RouteObjective(const PathModel& m, const std::vector<Trip>& trips, int horizon, RouteModel model = RouteModel::kMaxEntPaths);
  /// The mean log-likelihood per trip; `grad` (may be null): its gradient, mean f̃ − mean E[f];
  /// `expected` (may be null): mean E[f]. Trips longer than the horizon are left out (count()).
  double Evaluate(const Eigen::VectorXd& theta, Eigen::VectorXd* grad, Eigen::VectorXd* expected = nullptr) const;
  const Eigen::VectorXd& empirical() const { return empirical_; }  ///< mean f̃
  int count() const { return count_; }
  int horizon() const { return horizon_; }

 private:
  struct Group {
    int destination;
    std::vector<std::pair<int, double>> origins;
  };
  const PathModel& m_;
  int horizon_;
  RouteModel model_;
  std::vector<Group> groups_;
  std::vector<Trip> trips_;  // kActionBased: its likelihood is per decision, so per trip
  Eigen::VectorXd empirical_;
  int count_ = 0;
};

/// The study's metrics on trips (Ziebart et al. 2008 "Navigate Like a Cabbie", Table 1): the
/// predicted route is the most likely one under θ (BestRoute); "matching" is the mean share of a
/// true route's distance the prediction shares, "match90" the share of trips sharing ≥ 90 %,
/// "exact" the share predicted road for road; log_likelihood the mean log P(ζ | θ) per trip.
struct RouteMetrics {
  double matching = 0.0, match90 = 0.0, exact = 0.0, log_likelihood = 0.0;
  int trips = 0;
};
RouteMetrics EvaluateRoutes(const PathModel& m, const Eigen::VectorXd& theta, const std::vector<Trip>& trips, int horizon);

/// The metrics of `predict`ed routes and `log_likelihood`s on the trips that fit the horizon.
RouteMetrics ScoreRoutes(const PathModel& m, const std::vector<Trip>& trips, int horizon,
                         const std::function<std::vector<int>(const Trip&)>& predict,
                         const std::function<double(const Trip&)>& log_likelihood);

/// The action-based baseline (action_model.cpp; Ziebart et al. 2008 Table 1 "action"):
/// P(next road | road, destination, n to go) ∝ exp Q*_n — the mean log-likelihood per trip of
/// its decisions, its gradient in `grad` (may be null), the trips counted in `counted` (may be null).
double ActionLogLikelihood(const PathModel& m, const Eigen::VectorXd& theta, const std::vector<Trip>& trips, int horizon,
                           Eigen::VectorXd* grad, int* counted = nullptr);
/// The study's metrics for the action-based model: its most likely route, its log-likelihood.
RouteMetrics EvaluateActionRoutes(const PathModel& m, const Eigen::VectorXd& theta, const std::vector<Trip>& trips, int horizon);

/// The learners the task offers ("routes-maxent", "routes-maxcausalent", "routes-mmp"); built by
/// MakeRouteLearner. MakeRouteLearner also builds "routes-action" (the action-based baseline by
/// the same L-BFGS, for `apprentice routes-learn`; not offered in the Learn tab).
std::vector<learners::LearnerInfo> RouteLearners();
/// A learner of `id` on `trips`; `theta0` the starting weights (time-based when empty). The model
/// and trips must outlive it.
Result<std::unique_ptr<learners::Learner>> MakeRouteLearner(const std::string& id, const learners::ParamValues& params,
                                                            std::shared_ptr<const PathModel> m, std::vector<Trip> trips,
                                                            int horizon, Eigen::VectorXd theta0 = {});

/// cos ∠(a, b).
double Cosine(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

}  // namespace apprentice::tasks::routes
