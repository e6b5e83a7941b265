#include "tasks/parking_lot/planner.h"

#include "tasks/parking_lot/hybrid_astar.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

namespace apprentice::tasks::parking {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

// exposes the interpolation along a precomputed Reeds–Shepp path
class RsSpace : public ob::ReedsSheppStateSpace {
 public:
  explicit RsSpace(double rho) : ob::ReedsSheppStateSpace(rho) {}
  using ob::ReedsSheppStateSpace::interpolate;
};

Pose PoseOf(const ob::State* s) {
  const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
  return {se2->getX(), se2->getY(), se2->getYaw()};
}

// samples the Reeds–Shepp curve s1 → s2 (both ends) every ≤ step metres
Path SampleCurve(const RsSpace& space, double rho, const ob::State* s1, const ob::State* s2, double step) {
  const ob::ReedsSheppStateSpace::ReedsSheppPath rs = space.reedsShepp(s1, s2);
  const double total = rs.length();  // in units of ρ
  Path out;
  out.push_back({PoseOf(s1), false});
  if (total <= 0) return out;
  const int n = std::max(1, static_cast<int>(std::ceil(total * rho / step)));
  ob::State* tmp = space.allocState();
  for (int k = 1; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    // direction: the segment holding the step's midpoint
    double u = (k - 0.5) / n * total;
    bool reverse = false;
    for (int i = 0; i < 5; ++i) {
      const double len = std::abs(rs.length_[i]);
      if (u <= len || i == 4) {
        reverse = rs.length_[i] < 0;
        break;
      }
      u -= len;
    }
    space.interpolate(s1, rs, t, tmp);
    out.push_back({PoseOf(tmp), reverse});
  }
  space.freeState(tmp);
  out.back().pose = PoseOf(s2);  // exact end
  return out;
}

// c·φ of one edge, seen alone
class FeatureObjective : public ob::OptimizationObjective {
 public:
  FeatureObjective(const ob::SpaceInformationPtr& si, const RsSpace& space, const FeatureMap& map,
                   Eigen::VectorXd weights, double step, const DemonstrationLoss* loss, double loss_weight)
      : ob::OptimizationObjective(si),
        space_(space),
        map_(map),
        weights_(std::move(weights)),
        step_(step),
        loss_(loss),
        loss_weight_(loss ? loss_weight : 0.0) {
    description_ = "weighted path features";
    // a lower bound: every feature is ≥ 0, and length ≥ the straight-line distance (cheaper
    // than the Reeds–Shepp distance, which costs trigonometry in every BIT* queue update)
    setCostToGoHeuristic([this](const ob::State* s, const ob::Goal* goal) {
      const auto* g = goal->as<ob::GoalState>();
      return motionCostHeuristic(s, g->getState());
    });
  }
  bool isSymmetric() const override { return false; }
  ob::Cost stateCost(const ob::State*) const override { return identityCost(); }
  ob::Cost motionCost(const ob::State* s1, const ob::State* s2) const override {
    const Path p = SampleCurve(space_, map_.scales().radius, s1, s2, step_);
    return ob::Cost(weights_.dot(map_.Compute(p)) - (loss_ ? loss_weight_ * loss_->Compute(p) : 0.0));
  }
  ob::Cost motionCostHeuristic(const ob::State* s1, const ob::State* s2) const override {
    // slightly below the true length term, so rounding never makes it inadmissible
    const auto* a = s1->as<ob::SE2StateSpace::StateType>();
    const auto* b = s2->as<ob::SE2StateSpace::StateType>();
    // with a loss, a metre costs at least c_length − loss_weight
    return ob::Cost(0.999 * (weights_[kLength] - loss_weight_) * std::hypot(a->getX() - b->getX(), a->getY() - b->getY()) / map_.scales().length);
  }

 private:
  const RsSpace& space_;
  const FeatureMap& map_;
  Eigen::VectorXd weights_;
  double step_;
  const DemonstrationLoss* loss_;
  double loss_weight_;
};

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

const char* PlannerAlgorithmName(PlannerAlgorithm a) {
  return a == PlannerAlgorithm::kHybridAStar ? "hybrid-astar" : "bitstar";
}

Result<PlannerAlgorithm> ParsePlannerAlgorithm(const std::string& name) {
  if (name == "bitstar") return PlannerAlgorithm::kBitStar;
  if (name == "hybrid-astar") return PlannerAlgorithm::kHybridAStar;
  return Error{"unknown planner \"" + name + "\" (bitstar or hybrid-astar)"};
}

struct ReedsSheppCurves::Impl {
  explicit Impl(double r) : rho(r), space(r), a(space.allocState()), b(space.allocState()) {}
  ~Impl() {
    space.freeState(a);
    space.freeState(b);
  }
  void Set(const Pose& pa, const Pose& pb) const {
    auto* sa = a->as<ob::SE2StateSpace::StateType>();
    auto* sb = b->as<ob::SE2StateSpace::StateType>();
    sa->setXY(pa.x, pa.y);
    sa->setYaw(pa.theta);
    sb->setXY(pb.x, pb.y);
    sb->setYaw(pb.theta);
  }
  double rho;
  RsSpace space;
  ob::State* a;
  ob::State* b;
};

ReedsSheppCurves::ReedsSheppCurves(double rho) : impl_(std::make_unique<Impl>(rho)) {}
ReedsSheppCurves::~ReedsSheppCurves() = default;

Path ReedsSheppCurves::Sample(const Pose& a, const Pose& b, double step) const {
  impl_->Set(a, b);
  Path p = SampleCurve(impl_->space, impl_->rho, impl_->a, impl_->b, step);
  p.front().pose = a;  // exact ends (OMPL keeps the yaw in (−π, π])
  if (p.size() > 1) p.back().pose = b;
  return p;
}

double ReedsSheppCurves::Length(const Pose& a, const Pose& b) const {
  impl_->Set(a, b);
  return impl_->rho * impl_->space.reedsShepp(impl_->a, impl_->b).length();
}

LotPlanner::LotPlanner(const Lot& lot, double field_resolution)
    : lot_(lot), checker_(lot, field_resolution), features_(lot, checker_.field()) {}

LotPlanner::~LotPlanner() = default;

Path LotPlanner::ReedsSheppCurve(const Pose& a, const Pose& b, double step) const {
  RsSpace space(lot_.car.min_turn_radius);
  ob::ScopedState<ob::SE2StateSpace> sa(std::shared_ptr<ob::StateSpace>(&space, [](ob::StateSpace*) {}));
  ob::ScopedState<ob::SE2StateSpace> sb(sa.getSpace());
  sa->setXY(a.x, a.y);
  sa->setYaw(a.theta);
  sb->setXY(b.x, b.y);
  sb->setYaw(b.theta);
  return SampleCurve(space, lot_.car.min_turn_radius, sa.get(), sb.get(), step);
}

const CentreDistanceGrid& LotPlanner::GoalDistance(int goal) const {
  if (goal_distance_.size() != lot_.goals.size()) goal_distance_.resize(lot_.goals.size());
  auto& slot = goal_distance_[static_cast<size_t>(goal)];
  if (!slot) slot = std::make_shared<const CentreDistanceGrid>(*this, lot_.goals[static_cast<size_t>(goal)].pose);
  return *slot;
}

bool LotPlanner::PathIsFree(const Path& path) const {
  // path samples are ≤ sample_step apart; check every sample and the linear midpoints
  for (size_t i = 0; i < path.size(); ++i) {
    if (!checker_.IsFree(path[i].pose)) return false;
    if (i > 0) {
      const Pose& a = path[i - 1].pose;
      const Pose& b = path[i].pose;
      const Pose mid{0.5 * (a.x + b.x), 0.5 * (a.y + b.y), a.theta + 0.5 * WrapAngle(b.theta - a.theta)};
      if (!checker_.IsFree(mid)) return false;
    }
  }
  return true;
}

Result<PlanResult> LotPlanner::Plan(const Eigen::VectorXd& c, const PlannerOptions& options) const {
  const auto started = std::chrono::steady_clock::now();
  if (c.size() != kNumFeatures)
    return Error{"the cost has " + std::to_string(c.size()) + " weights, the parking lot has " +
                 std::to_string(kNumFeatures) + " features"};
  if (!c.allFinite() || c.minCoeff() < 0 || !(c[kLength] > 0))
    return Error{"cost weights must be finite and non-negative, with a positive length weight"};
  if (options.iterations <= 0 || options.seed == 0 || !(options.sample_step > 0) || !(options.check_step > 0))
    return Error{"planner options: iterations, seed, sample_step and check_step must be positive"};
  if (options.loss && !(options.loss_weight >= 0 && options.loss_weight < c[kLength]))
    return Error{"the loss weight must be >= 0 and below the length weight (so every step costs > 0)"};
  if (options.goal < 0 || options.goal >= static_cast<int>(lot_.goals.size()))
    return Error{"goal " + std::to_string(options.goal) + " does not exist (the lot has " +
                 std::to_string(lot_.goals.size()) + ")"};
  if (Status st = lot_.Validate(); !st) return Error{"the lot is invalid: " + st.error().message};
  if (options.algorithm == PlannerAlgorithm::kHybridAStar) {
    const HybridAStarOptions& h = options.lattice;
    if (!(h.cell > 0) || h.heading_bins < 8 || !(h.step > 0) || h.steers < 3 || h.steers % 2 == 0 ||
        h.expansions <= 0 || !(h.analytic_radius >= 0) || h.analytic_every <= 0 || h.smooth_window < 2)
      return Error{"hybrid A* options: cell, step and expansions must be positive, heading_bins >= 8, "
                   "steers odd and >= 3, analytic_every >= 1, smooth_window >= 2"};
  }

  // a goal the car's centre cannot reach at all: say so at once, whichever planner
  const std::string goal_name = "goal " + std::to_string(options.goal) +
                                (lot_.goals[static_cast<size_t>(options.goal)].name.empty()
                                     ? std::string()
                                     : " \"" + lot_.goals[static_cast<size_t>(options.goal)].name + "\"");
  if (GoalDistance(options.goal).Unreachable(lot_.start.Position())) {
    PlanResult out;
    out.status = PlanStatus::kNoPath;
    out.message = "no collision-free path from the start to " + goal_name +
                  ": the goal is unreachable (no way from the start to the spot keeps the car's "
                  "centre half its width clear of obstacles: the spot is walled in)";
    out.seconds = Seconds(started);
    return out;
  }
  if (options.algorithm == PlannerAlgorithm::kHybridAStar) {
    Result<PlanResult> r = PlanHybridAStar(*this, c, options);
    if (r) r->seconds = Seconds(started);
    return r;
  }

  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  ompl::RNG::setSeed(options.seed);  // before any space, sampler or planner exists

  const double rho = lot_.car.min_turn_radius;
  auto space = std::make_shared<RsSpace>(rho);
  const auto [lo, hi] = lot_.Bounds();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, lo.x());
  bounds.setLow(1, lo.y());
  bounds.setHigh(0, hi.x());
  bounds.setHigh(1, hi.y());
  space->setBounds(bounds);

  og::SimpleSetup ss(space);
  const CollisionChecker& checker = checker_;
  ss.setStateValidityChecker([&checker](const ob::State* s) { return checker.IsFree(PoseOf(s)); });
  auto si = ss.getSpaceInformation();
  si->setStateValidityCheckingResolution(options.check_step / space->getMaximumExtent());
  ob::ScopedState<> start(space), goal(space);
  start->as<ob::SE2StateSpace::StateType>()->setXY(lot_.start.x, lot_.start.y);
  start->as<ob::SE2StateSpace::StateType>()->setYaw(lot_.start.theta);
  const Pose g = lot_.goals[static_cast<size_t>(options.goal)].pose;
  goal->as<ob::SE2StateSpace::StateType>()->setXY(g.x, g.y);
  goal->as<ob::SE2StateSpace::StateType>()->setYaw(g.theta);
  ss.setStartAndGoalStates(start, goal, 1e-6);
  auto objective = std::make_shared<FeatureObjective>(si, *space, features_, c, options.sample_step, options.loss,
                                                      options.loss_weight);
  objective->setCostThreshold(ob::Cost(0.0));  // never satisfied: use the whole budget
  ss.setOptimizationObjective(objective);
  ss.setPlanner(std::make_shared<og::BITstar>(si, "kBITstar"));
  ss.setup();

  // one budget of iterations; without an exact solution, up to `extra_budgets` more (BIT* goes on
  // from its tree), all under the one wall-clock limit when there is one
  int count = 0, used = 0;
  int limit = options.iterations;
  ob::PlannerTerminationCondition ptc([&count, &limit] { return ++count > limit; });
  ob::PlannerTerminationCondition timed =
      options.time_limit > 0 ? ob::timedPlannerTerminationCondition(options.time_limit)
                             : ob::PlannerTerminationCondition([] { return false; });
  ob::PlannerStatus status;
  for (int budget = 0; budget <= options.extra_budgets; ++budget) {
    count = 0;
    status = ss.solve(ob::plannerOrTerminationCondition(ptc, timed));
    used += std::min(count, limit);
    if (status == ob::PlannerStatus::EXACT_SOLUTION || timed()) break;
  }

  PlanResult out;
  out.iterations = used;
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    out.status = PlanStatus::kNoPath;
    out.message = "no collision-free path from the start to goal " + std::to_string(options.goal) +
                  " within " + std::to_string(out.iterations) + " planner iterations" +
                  (options.time_limit > 0 ? " or " + std::to_string(options.time_limit) + " s" : std::string()) +
                  " (the goal may be unreachable: is the spot enclosed, or too "
                  "tight for the car's turning radius?)";
    out.seconds = Seconds(started);
    return out;
  }

  // the waypoints, then the whole-path shortcut pass
  const og::PathGeometric& geo = ss.getSolutionPath();
  std::vector<ob::State*> way;
  for (size_t i = 0; i < geo.getStateCount(); ++i) way.push_back(si->cloneState(geo.getState(i)));
  auto assemble = [&](const std::vector<ob::State*>& w) {
    Path p;
    for (size_t i = 0; i + 1 < w.size(); ++i) {
      Path edge = SampleCurve(*space, rho, w[i], w[i + 1], options.sample_step);
      p.insert(p.end(), p.empty() ? edge.begin() : edge.begin() + 1, edge.end());
    }
    return p;
  };
  auto path_cost = [&](const Path& p) {
    return c.dot(features_.Compute(p)) - (options.loss ? options.loss_weight * options.loss->Compute(p) : 0.0);
  };
  Path path = assemble(way);
  double cost = path_cost(path);
  if (options.shortcut) {
    bool improved = true;
    while (improved && way.size() > 2) {
      improved = false;
      for (size_t i = 0; i + 2 < way.size() && !improved; ++i) {
        for (size_t j = way.size() - 1; j >= i + 2 && !improved; --j) {
          const Path direct = SampleCurve(*space, rho, way[i], way[j], options.sample_step);
          if (!PathIsFree(direct)) continue;
          std::vector<ob::State*> shorter(way.begin(), way.begin() + static_cast<long>(i) + 1);
          shorter.insert(shorter.end(), way.begin() + static_cast<long>(j), way.end());
          const Path candidate = assemble(shorter);
          const double cc = path_cost(candidate);
          if (cc < cost - 1e-12) {
            for (size_t k = i + 1; k < j; ++k) si->freeState(way[k]);
            out.shortcuts += static_cast<int>(j - i - 1);
            way = std::move(shorter);
            path = candidate;
            cost = cc;
            improved = true;
          }
        }
      }
    }
  }
  for (ob::State* s : way) si->freeState(s);
  out.status = PlanStatus::kOk;
  out.path = std::move(path);
  out.features = features_.Compute(out.path);
  out.loss = options.loss ? options.loss->Compute(out.path) : 0.0;
  out.cost = cost;
  out.seconds = Seconds(started);
  return out;
}

}  // namespace apprentice::tasks::parking
