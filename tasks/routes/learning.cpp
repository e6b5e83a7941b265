#include "tasks/routes/learning.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>
#include <set>

namespace apprentice::tasks::routes {

namespace ln = learners;

// how sure the drivers are of their preferences: the scale of θ* (larger: closer to their best route)
constexpr double kDriverScale = 2.0;

Eigen::VectorXd HiddenWeights() {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(kNumFeatures);
  w[kHighwayKm] = 0.0, w[kArterialKm] = -0.2, w[kStreetKm] = -0.6, w[kRampKm] = -0.3;
  w[kFreeFlowMinutes] = -1.5, w[kCongestionMinutes] = -1.0, w[kRushHourMinutes] = -0.5;
  w[kAccidents] = -0.4, w[kConstructionKm] = -4.0, w[kSingleLaneKm] = -0.5;
  w[kStraight] = 0.0, w[kLeftTurns] = -0.6, w[kRightTurns] = -0.2, w[kUTurns] = -3.0;
  return kDriverScale * w;
}

Eigen::VectorXd TimeWeights() {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(kNumFeatures);
  w[kFreeFlowMinutes] = -1.0;
  return w;
}

double Cosine(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const double n = a.norm() * b.norm();
  return n > 0 ? a.dot(b) / n : 0.0;
}

namespace {

double Normal(engine::Rng& rng) {  // Box–Muller
  const double u = std::max(rng.Uniform(), 1e-300), v = rng.Uniform();
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * std::numbers::pi * v);
}

}  // namespace

std::vector<Trip> SimulateTrips(const PathModel& m, const Eigen::VectorXd& hidden, const SimulationOptions& o) {
  engine::Rng rng(o.seed);
  const int roads = m.NumRoads();
  std::vector<Trip> trips;
  if (roads < 2) return trips;
  std::vector<int> drop_offs;
  for (int k = 0; k < std::max(1, o.destinations); ++k) drop_offs.push_back(static_cast<int>(rng.UniformInt(roads)));
  if (o.noise == 0.0) {
    // drivers that share θ*: one backward pass per destination for all of its trips (large graphs)
    const Eigen::VectorXd rewards = m.Rewards(hidden);
    std::vector<int> per(drop_offs.size(), 0);
    for (int k = 0; k < o.trips; ++k) ++per[static_cast<size_t>(rng.UniformInt(static_cast<int64_t>(drop_offs.size())))];
    for (size_t d = 0; d < drop_offs.size(); ++d) {
      if (per[d] == 0) continue;
      const Backward back = BackwardPass(m, rewards, drop_offs[d], o.horizon);
      for (int made = 0, attempt = 0; made < per[d] && attempt < per[d] * 50; ++attempt) {
        std::vector<int> route = SampleRoute(m, rewards, back, static_cast<int>(rng.UniformInt(roads)), rng);
        if (static_cast<int>(route.size()) - 1 < o.min_transitions) continue;
        trips.push_back(Trip{"simulated-" + std::to_string(trips.size() + 1), std::move(route)});
        ++made;
      }
    }
    return trips;
  }
  for (int attempt = 0; static_cast<int>(trips.size()) < o.trips && attempt < o.trips * 20; ++attempt) {
    Eigen::VectorXd theta = hidden;
    for (int k = 0; k < theta.size(); ++k) theta[k] *= 1.0 + o.noise * Normal(rng);
    const int g = drop_offs[static_cast<size_t>(rng.UniformInt(static_cast<int64_t>(drop_offs.size())))];
    const int origin = static_cast<int>(rng.UniformInt(roads));
    const Eigen::VectorXd rewards = m.Rewards(theta);
    const Backward back = BackwardPass(m, rewards, g, o.horizon);
    std::vector<int> route = SampleRoute(m, rewards, back, origin, rng);
    if (static_cast<int>(route.size()) - 1 < o.min_transitions) continue;
    trips.push_back(Trip{"simulated-" + std::to_string(trips.size() + 1), std::move(route)});
  }
  return trips;
}

RouteObjective::RouteObjective(const PathModel& m, const std::vector<Trip>& trips, int horizon, RouteModel model)
    : m_(m), horizon_(horizon), model_(model) {
  std::map<int, std::map<int, double>> by_destination;
  empirical_ = Eigen::VectorXd::Zero(kNumFeatures);
  if (model == RouteModel::kActionBased) trips_ = trips;
  for (const Trip& t : trips) {
    if (t.roads.size() < 2 || static_cast<int>(t.roads.size()) - 1 > horizon) continue;
    by_destination[t.roads.back()][t.roads.front()] += 1.0;
    empirical_ += m.RouteFeatures(t.roads);
    ++count_;
  }
  if (count_ > 0) empirical_ /= count_;
  for (const auto& [g, origins] : by_destination) groups_.push_back(Group{g, {origins.begin(), origins.end()}});
}

double RouteObjective::Evaluate(const Eigen::VectorXd& theta, Eigen::VectorXd* grad, Eigen::VectorXd* expected) const {
  if (count_ == 0) {
    if (grad) *grad = Eigen::VectorXd::Zero(kNumFeatures);
    if (expected) *expected = Eigen::VectorXd::Zero(kNumFeatures);
    return 0.0;
  }
  if (model_ == RouteModel::kActionBased) {
    const double ll = ActionLogLikelihood(m_, theta, trips_, horizon_, grad);
    if (expected) *expected = empirical_ - (grad ? *grad : Eigen::VectorXd::Zero(kNumFeatures));
    return ll;
  }
  const Eigen::VectorXd rewards = m_.Rewards(theta);
  double log_z = 0.0;
  Eigen::VectorXd e = Eigen::VectorXd::Zero(kNumFeatures);
  for (const Group& grp : groups_) {
    if (model_ == RouteModel::kMaxCausalEnt) {
      const CausalPass pass = CausalRoutePass(m_, theta, grp.destination, horizon_, grp.origins);
      for (size_t k = 0; k < grp.origins.size(); ++k) log_z += grp.origins[k].second * pass.log_z[k];
      e += pass.expected;
      continue;
    }
    const Backward back = BackwardPass(m_, rewards, grp.destination, horizon_);
    for (const auto& [o, count] : grp.origins) log_z += count * back.LogZ(o, horizon_);
    if (grad || expected) e += ForwardPass(m_, rewards, back, grp.origins).expected_features;
  }
  e /= count_;
  if (grad) *grad = empirical_ - e;
  if (expected) *expected = e;
  // Σ log P = Σ θ·f̃ − Σ log Z; −∞ when a demonstrated trip is out of reach (cannot happen: it reaches)
  return theta.dot(empirical_) - log_z / count_;
}

RouteMetrics ScoreRoutes(const PathModel& m, const std::vector<Trip>& trips, int horizon,
                         const std::function<std::vector<int>(const Trip&)>& predict,
                         const std::function<double(const Trip&)>& log_likelihood) {
  RouteMetrics out;
  for (const Trip& t : trips) {
    if (t.roads.size() < 2 || static_cast<int>(t.roads.size()) - 1 > horizon) continue;
    const std::vector<int> predicted = predict(t);
    const std::set<int> on(predicted.begin() + (predicted.empty() ? 0 : 1), predicted.end());
    double shared = 0.0;
    for (size_t k = 1; k < t.roads.size(); ++k)
      if (on.count(t.roads[k])) shared += m.graph().roads[static_cast<size_t>(t.roads[k])].length;
    const double share = shared / DrivenLength(m.graph(), t.roads);
    out.matching += share;
    out.match90 += share >= 0.9 ? 1.0 : 0.0;
    out.exact += predicted == t.roads ? 1.0 : 0.0;
    out.log_likelihood += log_likelihood(t);
    ++out.trips;
  }
  if (out.trips > 0) {
    out.matching /= out.trips, out.match90 /= out.trips, out.exact /= out.trips, out.log_likelihood /= out.trips;
  }
  return out;
}

RouteMetrics EvaluateRoutes(const PathModel& m, const Eigen::VectorXd& theta, const std::vector<Trip>& trips, int horizon) {
  const Eigen::VectorXd rewards = m.Rewards(theta);
  std::map<int, Backward> backs;
  return ScoreRoutes(
      m, trips, horizon, [&](const Trip& t) { return BestRoute(m, rewards, t.roads.front(), t.roads.back(), horizon); },
      [&](const Trip& t) {
        auto it = backs.find(t.roads.back());
        if (it == backs.end()) it = backs.emplace(t.roads.back(), BackwardPass(m, rewards, t.roads.back(), horizon)).first;
        return RouteLogLikelihood(m, theta, it->second, t.roads);
      });
}

namespace {

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// MaxEnt IRL over routes: L-BFGS ascent (memory 8, Armijo backtracking) on the mean
// log-likelihood, which is concave in θ on a deterministic MDP (Ziebart et al. 2008 §4.1).
// The same ascent serves MaxCausalEnt (RouteModel::kMaxCausalEnt: the engine's soft Bellman
// solver, causal.cpp), whose log-likelihood is also concave in θ, and the action-based baseline
// (RouteModel::kActionBased, action_model.cpp), whose is not: from the time-based start the ascent
// finds a local optimum.
class MaxEntLearner final : public ln::Learner {
 public:
  MaxEntLearner(std::shared_ptr<const PathModel> m, std::vector<Trip> trips, int horizon, Eigen::VectorXd theta0,
                int budget, double tolerance, RouteModel model)
      : m_(std::move(m)), trips_(std::move(trips)), objective_(*m_, trips_, horizon, model), theta_(std::move(theta0)),
        budget_(budget), tolerance_(tolerance), model_(model) {}
  std::string Name() const override {
    return model_ == RouteModel::kMaxCausalEnt ? "routes-maxcausalent" : model_ == RouteModel::kActionBased ? "routes-action" : "routes-maxent";
  }
  bool Done() const override { return converged_ || static_cast<int>(history_.size()) >= budget_; }
  const std::vector<ln::RecordPtr>& History() const override { return history_; }
  ln::LearnedResult Learned() const override { return ln::SinglePolicyResult(theta_, converged_, nullptr, expected_); }

  Result<ln::RecordPtr> Step(std::stop_token stop) override {
    const auto t0 = std::chrono::steady_clock::now();
    if (stop.stop_requested()) return Error{"stopped"};
    if (objective_.count() == 0) return Error{"no trip fits the horizon of " + std::to_string(objective_.horizon()) + " roads"};
    if (!started_) value_ = objective_.Evaluate(theta_, &grad_, &expected_), started_ = true;
    // two-loop recursion: d ≈ H⁻¹ ∇ for the concave objective (ascent)
    Eigen::VectorXd q = grad_;
    std::vector<double> alpha(s_.size());
    for (int i = static_cast<int>(s_.size()) - 1; i >= 0; --i) {
      alpha[static_cast<size_t>(i)] = s_[static_cast<size_t>(i)].dot(q) / y_[static_cast<size_t>(i)].dot(s_[static_cast<size_t>(i)]);
      q -= alpha[static_cast<size_t>(i)] * y_[static_cast<size_t>(i)];
    }
    Eigen::VectorXd d = q;
    if (!s_.empty()) d *= s_.back().dot(y_.back()) / y_.back().squaredNorm();
    else d /= std::max(1.0, grad_.norm());
    for (size_t i = 0; i < s_.size(); ++i) d += s_[i] * (alpha[i] - y_[i].dot(d) / y_[i].dot(s_[i]));
    if (d.dot(grad_) <= 0) d = grad_ / std::max(1.0, grad_.norm()), s_.clear(), y_.clear();
    double step = 1.0, value = 0.0;
    Eigen::VectorXd theta, grad, expected;
    bool accepted = false;
    for (int k = 0; k < 30 && !accepted; ++k, step *= 0.5) {
      if (stop.stop_requested()) return Error{"stopped"};
      theta = theta_ + step * d;
      value = objective_.Evaluate(theta, &grad, &expected);
      accepted = std::isfinite(value) && value >= value_ + 1e-4 * step * d.dot(grad_);
    }
    if (accepted) {
      // the curvature pair of −LL: s = Δθ, y = −Δ∇
      const Eigen::VectorXd s = theta - theta_, y = grad_ - grad;
      if (y.dot(s) > 1e-12) {
        s_.push_back(s), y_.push_back(y);
        if (s_.size() > 8) s_.pop_front(), y_.pop_front();
      }
      theta_ = theta, grad_ = grad, expected_ = expected;
      converged_ = grad_.norm() < tolerance_ || std::abs(value - value_) < 1e-12;
      value_ = value;
    } else {
      converged_ = true;  // no ascent along the direction: at the optimum to numerical precision
    }
    auto r = std::make_shared<ln::IterationRecord>();
    r->iteration = static_cast<int>(history_.size()) + 1;
    r->weights = theta_;
    r->mu = expected_;
    r->objective_name = "log_likelihood";
    r->objective = value_;
    r->extras = {{"grad_norm", grad_.norm()}, {"step", accepted ? 2 * step : 0.0}};
    r->converged = converged_;
    r->seconds = Seconds(t0);
    history_.push_back(r);
    return ln::RecordPtr(r);
  }

 private:
  std::shared_ptr<const PathModel> m_;
  std::vector<Trip> trips_;
  RouteObjective objective_;
  Eigen::VectorXd theta_, grad_, expected_;
  double value_ = 0.0;
  bool started_ = false, converged_ = false;
  int budget_;
  double tolerance_;
  RouteModel model_;
  std::deque<Eigen::VectorXd> s_, y_;
  std::vector<ln::RecordPtr> history_;
};

// Maximum Margin Planning (Ratliff, Bagnell & Zinkevich 2006, §3) with rewards θ·F: the
// loss-augmented plan of each trip maximises θ·f_ζ + l·ζ (l: `loss` per km of road off the
// demonstrated route), the subgradient of (λ/2)‖θ‖² + mean hinge is mean(f* − f̃) + λθ, and
// θ ← θ − (rate/√t)·g. Not monotone: Learned() keeps the best objective's θ.
class MmpLearner final : public ln::Learner {
 public:
  MmpLearner(std::shared_ptr<const PathModel> m, std::vector<Trip> trips, int horizon, Eigen::VectorXd theta0, int budget,
             double rate, double lambda, double loss)
      : m_(std::move(m)), trips_(std::move(trips)), horizon_(horizon), theta_(std::move(theta0)), best_(theta_),
        budget_(budget), rate_(rate), lambda_(lambda), loss_(loss) {}
  std::string Name() const override { return "routes-mmp"; }
  bool Done() const override { return static_cast<int>(history_.size()) >= budget_; }
  const std::vector<ln::RecordPtr>& History() const override { return history_; }
  ln::LearnedResult Learned() const override { return ln::SinglePolicyResult(best_, false, nullptr, best_mu_); }

  Result<ln::RecordPtr> Step(std::stop_token stop) override {
    const auto t0 = std::chrono::steady_clock::now();
    const Eigen::VectorXd rewards = m_->Rewards(theta_);
    Eigen::VectorXd g = Eigen::VectorXd::Zero(kNumFeatures), mu = Eigen::VectorXd::Zero(kNumFeatures);
    double hinge = 0.0;
    int n = 0;
    Eigen::VectorXd extra(m_->NumRoads());
    for (const Trip& t : trips_) {
      if (stop.stop_requested()) return Error{"stopped"};
      if (static_cast<int>(t.roads.size()) - 1 > horizon_) continue;
      for (int b = 0; b < m_->NumRoads(); ++b) extra[b] = loss_ * m_->graph().roads[static_cast<size_t>(b)].length / 1000.0;
      for (int b : t.roads) extra[b] = 0.0;
      const std::vector<int> star = BestRoute(*m_, rewards, t.roads.front(), t.roads.back(), horizon_, extra);
      if (star.empty()) continue;
      double l = 0.0;
      for (size_t k = 1; k < star.size(); ++k) l += extra[star[k]];
      const Eigen::VectorXd f_star = m_->RouteFeatures(star), f_demo = m_->RouteFeatures(t.roads);
      hinge += theta_.dot(f_star) + l - theta_.dot(f_demo);
      g += f_star - f_demo;
      mu += f_star;
      ++n;
    }
    if (n == 0) return Error{"no trip fits the horizon of " + std::to_string(horizon_) + " roads"};
    g /= n, mu /= n, hinge /= n;
    const double objective = 0.5 * lambda_ * theta_.squaredNorm() + hinge;
    if (objective < best_objective_) best_objective_ = objective, best_ = theta_, best_mu_ = mu;
    auto r = std::make_shared<ln::IterationRecord>();
    r->iteration = static_cast<int>(history_.size()) + 1;
    r->weights = theta_;
    r->mu = mu;
    r->objective_name = "hinge";
    r->objective = objective;
    g += lambda_ * theta_;
    const double alpha = rate_ / std::sqrt(static_cast<double>(r->iteration));
    r->extras = {{"mean_hinge", hinge}, {"alpha", alpha}, {"grad_norm", g.norm()}};
    theta_ -= alpha * g;
    r->seconds = Seconds(t0);
    history_.push_back(r);
    return ln::RecordPtr(r);
  }

 private:
  std::shared_ptr<const PathModel> m_;
  std::vector<Trip> trips_;
  int horizon_;
  Eigen::VectorXd theta_, best_, best_mu_ = Eigen::VectorXd::Zero(kNumFeatures);
  double best_objective_ = std::numeric_limits<double>::infinity();
  int budget_;
  double rate_, lambda_, loss_;
  std::vector<ln::RecordPtr> history_;
};

ln::ParamSpec IntParam(std::string name, std::string label, double def, double lo, double hi, std::string tip) {
  ln::ParamSpec p;
  p.name = std::move(name), p.label = std::move(label), p.kind = ln::ParamKind::kInt;
  p.default_value = def, p.min = lo, p.max = hi, p.tooltip = std::move(tip);
  return p;
}

ln::ParamSpec DoubleParam(std::string name, std::string label, double def, double lo, double hi, std::string tip) {
  ln::ParamSpec p = IntParam(std::move(name), std::move(label), def, lo, hi, std::move(tip));
  p.kind = ln::ParamKind::kDouble;
  p.log_scale = true;
  return p;
}

double Param(const ln::ParamValues& v, const ln::LearnerInfo& info, const std::string& name) {
  auto it = v.find(name);
  return it != v.end() ? it->second : info.Param(name)->default_value;
}

}  // namespace

std::vector<ln::LearnerInfo> RouteLearners() {
  ln::LearnerInfo maxent;
  maxent.id = "routes-maxent";
  maxent.label = "MaxEnt IRL over routes (Ziebart et al. 2008)";
  maxent.description = "maximises the log-likelihood of the trips under P(route) ∝ exp(θ·f) by L-BFGS";
  maxent.params = {IntParam("iterations", "iterations", 40, 1, 10000, "L-BFGS iterations at most"),
                   DoubleParam("tolerance", "stop at ‖∇‖ ≤", 1e-5, 1e-12, 1.0, "gradient norm at which to stop")};
  maxent.step = ln::FeatureSpaceStep::kNone;
  ln::LearnerInfo causal = maxent;
  causal.id = "routes-maxcausalent";
  causal.label = "MaxCausalEnt IRL over routes (Ziebart et al. 2010)";
  causal.description = "the causal soft Bellman recursion by the engine's finite-horizon solver; on roads (deterministic) "
                       "the same model as MaxEnt over routes";
  ln::LearnerInfo mmp;
  mmp.id = "routes-mmp";
  mmp.label = "Maximum Margin Planning over routes (Ratliff et al. 2006)";
  mmp.description = "subgradient descent on the structured hinge with a loss per km off the demonstrated route";
  mmp.params = {IntParam("iterations", "iterations", 60, 1, 10000, "subgradient steps"),
                DoubleParam("rate", "step size r (α_t = r/√t)", 0.03, 1e-4, 100.0, "subgradient step size"),
                DoubleParam("lambda", "regulariser λ", 0.05, 0.0, 100.0, "weight of (λ/2)‖θ‖²"),
                DoubleParam("loss", "loss per km off the route", 1.0, 0.0, 100.0, "the margin MMP asks for")};
  return {maxent, causal, mmp};
}

Result<std::unique_ptr<ln::Learner>> MakeRouteLearner(const std::string& id, const ln::ParamValues& params,
                                                      std::shared_ptr<const PathModel> m, std::vector<Trip> trips,
                                                      int horizon, Eigen::VectorXd theta0) {
  if (theta0.size() == 0) theta0 = TimeWeights();
  if (theta0.size() != kNumFeatures) return Error{"starting weights of the wrong size"};
  std::vector<ln::LearnerInfo> infos = RouteLearners();
  ln::LearnerInfo action = infos.front();  // the baseline: the same ascent on its own likelihood
  action.id = "routes-action";
  infos.push_back(action);
  for (const ln::LearnerInfo& info : infos) {
    if (info.id != id) continue;
    for (const auto& [name, value] : params) {
      const ln::ParamSpec* p = info.Param(name);
      if (!p) return Error{id + ": no parameter \"" + name + "\""};
      if (!(value >= p->min && value <= p->max))
        return Error{id + ": " + name + " must be " + std::to_string(p->min) + " … " + std::to_string(p->max)};
    }
    const int iterations = static_cast<int>(Param(params, info, "iterations"));
    if (id == "routes-maxent" || id == "routes-maxcausalent" || id == "routes-action")
      return std::unique_ptr<ln::Learner>(std::make_unique<MaxEntLearner>(
          std::move(m), std::move(trips), horizon, std::move(theta0), iterations, Param(params, info, "tolerance"),
          id == "routes-maxent" ? RouteModel::kMaxEntPaths : id == "routes-action" ? RouteModel::kActionBased : RouteModel::kMaxCausalEnt));
    return std::unique_ptr<ln::Learner>(std::make_unique<MmpLearner>(
        std::move(m), std::move(trips), horizon, std::move(theta0), iterations, Param(params, info, "rate"),
        Param(params, info, "lambda"), Param(params, info, "loss")));
  }
  return Error{"no route learner \"" + id + "\" (routes-maxent, routes-maxcausalent, routes-mmp, routes-action)"};
}

}  // namespace apprentice::tasks::routes
