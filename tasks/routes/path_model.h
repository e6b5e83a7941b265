#pragma once
// Maximum-entropy distributions over routes on a road graph (Ziebart, Maas, Bagnell & Dey 2008,
// "Maximum Entropy Inverse Reinforcement Learning", AAAI, §4 and Algorithm 1; the taxi study of
// Ziebart, Maas, Dey & Bagnell 2008, "Navigate Like a Cabbie"). The MDP is deterministic: a state
// is a road, an action a transition road → road (edge graph, CSR), and a route ζ from origin road
// o to destination road g has P(ζ | θ, o, g) = exp(θ·f_ζ) / Z(o → g), with
//   f_ζ = Σ over its transitions a → b of [φ(b) + ψ(turn a → b)]      (road and turn features)
// over routes of at most N transitions that end on first entering g (absorbing, zero reward after).
//
// Everything is in log space (max-shifted logsumexp, −∞ for "cannot reach g within n steps"):
//   backward  logZ_0(a) = 0 if a = g else −∞;  logZ_n(g) = 0;
//             logZ_n(a) = logsumexp_t [θ·F_t + logZ_{n−1}(b_t)]                   (a ≠ g)
//   local     π_n(t | a) = exp(θ·F_t + logZ_{n−1}(b_t) − logZ_n(a))    (n steps to go)
//   forward   D_0 = the trips' origins; D_{k+1}(b) = Σ_{a ≠ g} D_k(a) π_{N−k}(t | a)
//   counts    E[f] = Σ_k Σ_t D_k(a_t) π_{N−k}(t | a_t) F_t
// The stored logZ_n (of the roads within n transitions of g) make the bounded-horizon counts exact, as
// ALGORITHMS.md §5 notes the paper's stationary Z is only once it has converged.

#include <Eigen/Core>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "engine/rng.h"
#include "tasks/routes/graph.h"

namespace apprentice::tasks::routes {

/// The features of a transition a → b (φ(b) + ψ(turn)), in this order (FeatureNames()).
enum Feature {
  kHighwayKm = 0, kArterialKm, kStreetKm, kRampKm,
  kFreeFlowMinutes, kCongestionMinutes, kRushHourMinutes,
  kAccidents, kConstructionKm, kSingleLaneKm,
  kStraight, kLeftTurns, kRightTurns, kUTurns,
  kNumFeatures
};
const std::vector<std::string>& FeatureNames();
/// φ(b): the road features of entering road b.
Eigen::VectorXd RoadFeatures(const Road& r);

/// The graph with its transitions' features F (transitions × features, row-major). Immutable.
class PathModel {
 public:
  explicit PathModel(RoadGraph graph);
  const RoadGraph& graph() const { return graph_; }
  const EdgeGraph& edges() const { return edges_; }
  int NumRoads() const { return edges_.NumRoads(); }
  /// F_t of transition t.
  auto TransitionFeatures(int t) const { return features_.row(t); }
  /// The transition a → b, or −1 when b does not follow a.
  int TransitionOf(int a, int b) const;
  /// f_ζ of a route.
  Eigen::VectorXd RouteFeatures(const std::vector<int>& roads) const;
  /// θ·F_t for every transition.
  Eigen::VectorXd Rewards(const Eigen::VectorXd& theta) const { return features_ * theta; }
  /// The roads with a transition into road b: into_[into_offsets_[b], into_offsets_[b+1]).
  const int* PredecessorsBegin(int b) const { return into_.data() + into_offsets_[static_cast<size_t>(b)]; }
  const int* PredecessorsEnd(int b) const { return into_.data() + into_offsets_[static_cast<size_t>(b) + 1]; }

 private:
  RoadGraph graph_;
  EdgeGraph edges_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> features_;
  std::vector<int> into_offsets_, into_;  // the reverse edge graph (CSR), for the sparse passes
};

/// The backward pass toward one destination: logZ_n(a) for n = 0 … N. Stored sparsely: only the
/// roads that reach g within n transitions have a finite logZ_n, and on a large graph with a
/// bounded horizon those are few (a road 40 hops away from g never enters the recursion).
struct Backward {
  int destination = -1;
  int horizon = 0;
  std::vector<int> order;          ///< the roads in the order they reach g (g first)
  std::vector<int> first;          ///< per road: the least n with a finite logZ_n (horizon + 1: none)
  std::vector<int> position;       ///< per road: its place in `order`
  std::vector<int> count;          ///< per n: the roads reaching g within n transitions, order[0, count[n])
  std::vector<size_t> row_start;   ///< per n: where row n (count[n] values, in `order`) starts in `values`
  std::vector<double> values;
  /// log Z(a → g) over routes of at most n transitions (−∞: g not within n transitions, and
  /// everywhere for a Backward never made: an empty `first`).
  double LogZ(int road, int n) const {
    const size_t r = static_cast<size_t>(road);
    if (r >= first.size() || first[r] > n) return -std::numeric_limits<double>::infinity();
    return values[row_start[static_cast<size_t>(n)] + static_cast<size_t>(position[r])];
  }
};
Backward BackwardPass(const PathModel& m, const Eigen::VectorXd& rewards, int destination, int horizon);

/// The forward pass from `origins` (a count per road; several trips may share an origin):
/// expected transition visits summed over the trips, and their expected features.
struct Forward {
  Eigen::VectorXd transition_visits;  ///< Σ_k D_k(a_t) π_{N−k}(t | a_t)
  Eigen::VectorXd road_visits;        ///< expected entries of each road (origins included)
  Eigen::VectorXd expected_features;  ///< Σ_t visits_t F_t
};
Forward ForwardPass(const PathModel& m, const Eigen::VectorXd& rewards, const Backward& back,
                    const std::vector<std::pair<int, double>>& origins);

/// One route drawn from P(ζ | θ, origin, g) (empty when g is out of reach within the horizon).
std::vector<int> SampleRoute(const PathModel& m, const Eigen::VectorXd& rewards, const Backward& back, int origin,
                             engine::Rng& rng);

/// The most likely route origin → g within `horizon` transitions (maximum θ·f_ζ: the max-sum
/// form of the backward pass, i.e. the shortest path under cost −θ·F); empty when out of reach.
/// `extra` (per road, may be empty) is added to the reward of entering each road (MMP's loss).
std::vector<int> BestRoute(const PathModel& m, const Eigen::VectorXd& rewards, int origin, int destination, int horizon,
                           const Eigen::VectorXd& extra = {});

/// The max-sum form of BackwardPass: V_n(a), the best reward θ·f_ζ of a route a → g within n
/// transitions (−∞: none), in the same sparse layout (read with LogZ); `choice` (may be null): the
/// maximising transition of each stored entry (−1 for g); `extra` as in BestRoute.
Backward MaxBackwardPass(const PathModel& m, const Eigen::VectorXd& rewards, int destination, int horizon,
                         std::vector<int>* choice, const Eigen::VectorXd& extra = {});

/// log P(ζ | θ) = θ·f_ζ − logZ_N(origin) for a trip toward back.destination.
double RouteLogLikelihood(const PathModel& m, const Eigen::VectorXd& theta, const Backward& back,
                          const std::vector<int>& roads);

/// Ziebart's destination prediction (Navigate Like a Cabbie §"Destination prediction"):
///   P(g | ζ_{o→b}) ∝ P(g) · Z_{N−m}(b → g) / Z_N(o → g)
/// for a partial trip `prefix` (o … b, m transitions) over the candidate destinations with their
/// priors; a candidate the prefix passed through before its end gets 0 (the trip would have
/// ended there). Returns the posterior (sums to 1; all 0 when no candidate is reachable).
std::vector<double> DestinationPosterior(const PathModel& m, const Eigen::VectorXd& theta, const std::vector<int>& prefix,
                                         const std::vector<int>& candidates, const std::vector<double>& prior,
                                         int horizon);
/// The same from backward passes already made toward each candidate (`backs[c]` toward
/// candidates[c], all of one horizon): the passes do not depend on the trip, so many trips share them.
std::vector<double> DestinationPosterior(const std::vector<Backward>& backs, const std::vector<int>& prefix,
                                         const std::vector<double>& prior);

}  // namespace apprentice::tasks::routes
