#pragma once
// Hierarchical apprenticeship learning (Kolter, Abbeel & Ng, NIPS 2007, "Hierarchical
// Apprenticeship Learning with Application to Quadruped Locomotion") for the terrain task, the
// execution of a learned cost (A* body path, footsteps by the learned footstep cost within reach,
// in gait order, judged by the ground truth) and the evaluation of the four variants.
//
// One weight vector w (kNumWeights, features.h) under two sets of max-margin constraints, as a
// regularised hinge objective minimised by projected subgradient descent (like learners::Mmp):
//   J(w) = (λ/2)‖w‖²
//        + C_b · [w·Φ(demo) − min_P (cost_w(P) − loss(P))]₊ / L_demo          (body level, MMP)
//        + C_f · (1/N) Σ_n (1/|A_n|) Σ_{j∈A_n} [w·ψ(label_n) − w·ψ(j) + ℓ_n(j)]₊  (footstep level)
// where P ranges over lattice paths from the demo's start to its goal (A*, loss-augmented: loss
// `path_loss` per metre on cells more than one lattice cell from the demonstrated path), A_n is
// label n's search area and ℓ_n(j) = min(1, ‖j − label_n‖ / 2 cells). Each candidate j has its
// own constraint and slack (one hinge per candidate, averaged): a single max-violator hinge per
// label would only ever see the label's equally good neighbours (ties) and learn nothing from the
// bad cells. A step: g = λw + C_b (Φ(demo) − Φ(P*)) / L_demo
//                        + C_f (1/N) Σ_n (1/|A_n|) Σ_{j violated} (ψ(label_n) − ψ(j)),
// w ← Π(w − α_t g), α_t = rate / √t, Π: w ≥ 0 and w_bias ≥ min_bias (costs stay positive).
// Not monotone: the best w (lowest J) is kept.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/learners/learner.h"
#include "tasks/terrain/demonstration.h"
#include "tasks/terrain/features.h"
#include "tasks/terrain/planner.h"
#include "tasks/terrain/quadruped.h"

namespace apprentice::tasks::terrain {

/// A terrain with everything derived from it. Thread contract: a value, immutable once built.
struct TerrainModel {
  HeightMap map;
  FootholdFeatures features;
  BodyGrid grid;
  static TerrainModel Build(HeightMap map);
};

/// The four variants of the evaluation.
enum class HalVariant { kHierarchical, kFootstepsOnly, kBodyOnly, kFlat };
const char* VariantName(HalVariant v);  ///< "hierarchical", "footsteps-only", "body-only", "flat"

struct HalOptions {
  double body_weight = 1.0;       ///< C_b (0: footstep labels only)
  double footstep_weight = 1.0;   ///< C_f (0: body path only)
  double regularization = 0.01;   ///< λ
  double rate = 2.0;              ///< α_t = rate / √t
  int iterations = 150;
  double path_loss = 0.5;         ///< loss per metre off the demonstrated path
  double min_bias = 0.05;         ///< lower bound of w_bias
  /// The options of a variant (kFlat is not learned: use FlatWeights()).
  static HalOptions For(HalVariant v);
};

/// The hand-set weights of variant (d): cost per metre 1 everywhere (shortest path), every
/// foothold equal (the nominal one is taken: ties go to the cell nearest the nominal).
Eigen::VectorXd FlatWeights();

/// One footstep label's candidates: ψ of the labelled cell and of every cell of its area.
struct LabelCandidates {
  Eigen::VectorXd label;       ///< kNumWeights
  Eigen::MatrixXd candidates;  ///< kNumWeights × cells of the area (on the map)
  Eigen::VectorXd loss;        ///< ℓ(j)
};

/// The training problem built from a demonstration. Thread contract: a value; `model` must
/// outlive it.
struct HalProblem {
  const TerrainModel* model = nullptr;
  LatticePath demo_path;
  Eigen::VectorXd demo_phi;      ///< Φ(demo), kNumWeights
  double demo_length = 0.0;      ///< metres
  std::vector<double> path_loss; ///< per lattice cell, per metre
  std::vector<LabelCandidates> labels;
};
/// Fails on a demonstration that does not fit the terrain (ValidateDemonstration).
Result<HalProblem> BuildProblem(const TerrainModel& model, const Demonstration& demo, double path_loss);

/// Record: weights w_t (before the step), mu Φ(P*) / L (the loss-augmented plan's features per
/// metre), objective "hinge" J(w_t), extras {"body_hinge", "footstep_hinge", "footstep_violations"
/// (labels with more than 10% of their area strictly cheaper than the label), "alpha", "grad_norm",
/// "body_grad_norm", "footstep_grad_norm" (each level's part of the subgradient), "demo_cost",
/// "plan_cost", "expanded"}.
/// Thread contract: Learner's.
class HalLearner final : public learners::Learner {
 public:
  /// Fails on bad options, or when the chosen levels have nothing to learn from.
  static Result<std::unique_ptr<HalLearner>> Create(HalProblem problem, HalOptions options);
  std::string Name() const override { return "hal"; }
  Result<std::shared_ptr<const learners::IterationRecord>> Step(std::stop_token stop) override;
  bool Done() const override { return done_; }
  const std::vector<std::shared_ptr<const learners::IterationRecord>>& History() const override { return history_; }
  /// The best w so far (lowest J).
  learners::LearnedResult Learned() const override;
  const Eigen::VectorXd& BestWeights() const { return best_w_; }

  /// J(w) and its parts, and a subgradient (for tests).
  struct Evaluation {
    double objective = 0, body_hinge = 0, footstep_hinge = 0;
    int footstep_violations = 0;
    double demo_cost = 0, plan_cost = 0;
    /// ‖C_b ∂(body hinge)‖ and ‖C_f ∂(footstep hinge)‖: how hard each level pulls on w
    double body_gradient_norm = 0, footstep_gradient_norm = 0;
    int64_t expanded = 0;
    Eigen::VectorXd gradient, plan_phi;
  };
  Result<Evaluation> Evaluate(const Eigen::VectorXd& w) const;

 private:
  HalLearner(HalProblem problem, HalOptions options);
  HalProblem problem_;
  HalOptions options_;
  Eigen::VectorXd w_, best_w_;
  double best_objective_ = 0;
  bool done_ = false;
  std::vector<std::shared_ptr<const learners::IterationRecord>> history_;
};

/// Learns a variant's weights (kFlat: FlatWeights()).
Result<Eigen::VectorXd> LearnVariant(const TerrainModel& training, const Demonstration& demo, HalVariant variant,
                                     int iterations);
/// The same with the options given (C_b, C_f, λ, ...; kFlat: FlatWeights()).
Result<Eigen::VectorXd> LearnWithOptions(const TerrainModel& training, const Demonstration& demo, HalVariant variant,
                                         const HalOptions& options);

// ---- execution ----

/// The foothold of a nominal step under w: the cell of the search area with the lowest w·ψ
/// among those within reach (ties: nearest the nominal, then lowest index).
CellIndex ChooseFoothold(const TerrainModel& model, const QuadrupedParams& q, const Eigen::VectorXd& w,
                         const NominalStep& step);

/// One executed step.
struct ExecutedStep {
  NominalStep step;
  CellIndex foot;
  FootholdVerdict verdict;
};

/// A crossing: plan, footsteps, verdicts. Thread contract: a value.
struct Execution {
  bool planned = false;
  bool fell = false;
  bool success = false;  ///< planned, no fall, bad footholds ≤ the limit, goal reached
  int bad_footholds = 0;
  std::vector<Point> body_path;
  std::vector<ExecutedStep> steps;
  std::string failure;
};

/// Plans the body path under w (A*), then walks the stepping sequence choosing footholds by w;
/// the walk stops at a fall. Success: no fall and at most `bad_limit` bad footholds.
Execution Execute(const TerrainModel& model, const QuadrupedParams& q, const Eigen::VectorXd& w, Point start,
                  Point goal, int bad_limit = 2);

/// Why a walk fell: the learned cost w·ψ of the foothold it chose (the hole) against the cheapest
/// foothold of the same search area that is in reach and that the judge accepts, and the features
/// that made the difference. Thread contract: a value.
struct FallExplanation {
  int step = 0, leg = 0;
  CellIndex chosen, best_good;
  bool has_good = false;  ///< false: no cell of the area in reach was acceptable
  double chosen_cost = 0, good_cost = 0;
  /// w_k (ψ_k(chosen) − ψ_k(best_good)) of each foothold feature with |·| ≥ 0.01, largest |·| first
  std::vector<std::pair<std::string, double>> contributions;
};
/// nullopt when `e` did not fall.
std::optional<FallExplanation> ExplainFall(const TerrainModel& model, const QuadrupedParams& q, const Eigen::VectorXd& w,
                                           const Execution& e);

/// Draws an execution at step `k` (the robot there, footholds so far coloured by the judge).
void DrawExecution(const TerrainModel& model, const QuadrupedParams& q, const Execution& e, size_t k,
                   engine::DrawList* out);

/// The learned foothold cost w·ψ of every cell as one CellField (dark blue cheap → yellow → red
/// dear, scaled between the map's 2nd and 98th percentile), for the workbench's live reward view.
void DrawFootholdCost(const TerrainModel& model, const Eigen::VectorXd& w, uint64_t version, engine::DrawList* out);

/// The start/goal pairs of the evaluation on a map: starts 0.3 m from the west edge, goals 0.3 m
/// from the east edge, at five fixed heights.
std::vector<std::pair<Point, Point>> EvaluationPairs(const HeightMap& map);

/// One row of the evaluation table.
struct EvaluationRow {
  std::string terrain;
  std::string variant;
  int crossings = 0;
  int successes = 0;
  int bad_footholds = 0;  ///< summed over the crossings
  int falls = 0;
  int steps = 0;
};
/// A fall of the evaluation, explained (EvaluationOptions::explain_falls).
struct ExplainedFall {
  std::string terrain, variant;
  int pair = 0;  ///< index into EvaluationPairs
  FallExplanation why;
};
struct EvaluationReport {
  std::vector<std::pair<std::string, Eigen::VectorXd>> weights;  ///< per variant
  std::vector<EvaluationRow> rows;
  std::vector<ExplainedFall> falls;  ///< with explain_falls only
};
/// What EvaluateVariants learns with: the iteration count of (a)–(c), and the level weights of the
/// hierarchical variant (a) (the single-level variants keep C = 1 on their one level).
struct EvaluationOptions {
  int iterations = 150;
  double body_weight = 1.0;      ///< C_b of (a)
  double footstep_weight = 1.0;  ///< C_f of (a)
  bool explain_falls = false;    ///< fill EvaluationReport::falls
};
/// Learns (a)–(c) on the training model from `demo`, sets (d), and crosses every test terrain at
/// its EvaluationPairs with each.
Result<EvaluationReport> EvaluateVariants(const TerrainModel& training, const Demonstration& demo,
                                          const std::vector<const TerrainModel*>& tests, const EvaluationOptions& options);

}  // namespace apprentice::tasks::terrain
