#pragma once
// The learners as values (STYLE.md §2): each one declares its id, label, a one-line description,
// its parameters, what it requires of a task, its factory and its own Teach-mode words, so the
// workbench generates its form and offers it where a task's Capabilities meet its Requirements,
// the CLI and scripts parse `name=value`, and MakeLearner builds any of them through its entry for
// a task-agnostic problem (a Planner, μ_E, the demonstrations, and the tabular MDP when the task
// has one). A LearnerRegistry is a value with one Register line per learner; a task copies
// DefaultRegistry(), adjusts what it must (Adjust, WithDefault) and offers Offered(its caps).

#include <Eigen/Core>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/json_io.h"
#include "engine/learners/learner.h"
#include "engine/learners/planner.h"
#include "engine/mdp.h"
#include "engine/result.h"
#include "engine/trajectory.h"

namespace apprentice::imitation {
struct ImitationProblem;
}

namespace apprentice::learners {

enum class ParamKind { kInt, kDouble, kBool, kChoice };

/// One declared parameter. Values are doubles: ints are whole numbers, bools 0/1, choices the
/// index into `choices`. Thread contract: a value.
struct ParamSpec {
  std::string name;     ///< the key in `name=value` and in result files ("epsilon")
  std::string label;    ///< for people ("stop at margin ε")
  ParamKind kind = ParamKind::kDouble;
  double default_value = 0.0;
  double min = 0.0;     ///< inclusive bounds (int, double)
  double max = 0.0;
  bool log_scale = false;  ///< a slider should move logarithmically
  std::vector<std::string> choices;  ///< kChoice only
  std::string tooltip;  ///< one or two sentences: what it does, in the learner's terms
};

/// Parameter values by name; a missing name takes its declared default.
using ParamValues = std::map<std::string, double>;

/// What a learner requires of a task beyond a Planner (docs/architecture.md, "Capabilities a task
/// offers"); a task offers a learner only when its Capabilities meet every requirement.
/// Thread contract: a value.
struct Requirements {
  /// The task's TabularMdp and its demonstrations as state sequences (MaxEnt and MaxCausalEnt:
  /// their backward/forward passes sweep the MDP's states; Ziebart et al. 2008, 2010).
  bool tabular_mdp = false;
  /// Loss-augmented planning, with the loss supplied by the task's planner (Planner::MmpLoss and
  /// SolveLossAugmented; Maximum Margin Planning, Ratliff et al. 2006, eq. 3).
  bool loss_augmented = false;
  /// Features where more is better, so that rewards w ≥ 0 over them mean something (MWAL plays
  /// over the simplex of non-negative weights, Syed & Schapire 2007 §2); a task whose features
  /// are all costs (the parking lot) would plan every MWAL w as the shortest path.
  bool features_more_is_better = false;
  /// An imitation::Environment with its Expert (and a person's keys) instead of a Planner: the
  /// imitation learners (engine/imitation/learner.h; LearningProblem::imitation).
  bool environment = false;
  /// Only the imitation learners set it: a task without a Planner offers just them.
  bool no_planner = false;
};

/// What a task offers its learners, filled by the task. Thread contract: a value.
struct Capabilities {
  bool has_mdp = false;                  ///< a TabularMdp and state-sequence demonstrations
  bool loss_augmented = false;           ///< its planner implements MmpLoss and SolveLossAugmented
  bool features_more_is_better = false;  ///< w ≥ 0 is a meaningful reward over its features
  bool has_environment = false;  ///< Task::MakeEnvironment and MakeExpert give one
  /// True when every requirement is met.
  bool Meets(const Requirements& r) const;
};

struct LearnerInfo;
struct LearningProblem;

/// Builds a learner from `values` (every declared parameter present: MakeLearner fills the
/// defaults in and checks them) for `problem` (its requirements already checked).
using LearnerFactory = std::function<Result<std::unique_ptr<Learner>>(
    const LearnerInfo& info, const ParamValues& values, const LearningProblem& problem)>;
/// Teach mode: a few plain-language sentences on what the learner did in `record` (`previous` is
/// the record before it, null for the first), in the plots' markup (explain.h).
using ExplainFn = std::function<std::string(const IterationRecord& record, const IterationRecord* previous,
                                            const std::vector<std::string>& feature_names,
                                            const Eigen::VectorXd& mu_expert)>;
/// Teach mode's banner: the short phrase for what `record`'s step did ("μ̄ moved toward μ_E
/// (c = 0.42)"); the workbench adds the iteration, the id and the objective around it.
using CaptionFn = std::function<std::string(const IterationRecord& record, const IterationRecord* previous)>;

/// What the feature-space plot highlights in Teach mode as the step of an iteration (the
/// workbench maps it to its own StepHighlight).
enum class FeatureSpaceStep {
  kNewMu,      ///< the new μ_i the iteration planned (max-margin, MWAL, MMP, HAL)
  kMuBarArrow, ///< μ̄ moving toward μ_E (projection)
  kNone,       ///< no point of its own in feature space (MaxEnt's gradient step)
};

/// A learner as the registry describes it. Thread contract: a value.
struct LearnerInfo {
  std::string id;           ///< Learner::Name() of what the factory builds
  std::string label;        ///< "Projection (Abbeel & Ng 2004)"
  std::string description;  ///< one line
  std::vector<ParamSpec> params;
  Requirements requirements;
  LearnerFactory make;      ///< empty: the task builds it itself (MakeLearner fails)
  ExplainFn explain;        ///< empty: a generic sentence (GenericExplanation)
  CaptionFn caption;        ///< empty: "one iteration"
  /// Record 0 is the random π(0), before the iteration budget (Abbeel & Ng): progress counts the
  /// last record's iteration rather than the records.
  bool random_first_iteration = false;
  /// LearnedResult::policies[k] is the policy found in record k (Abbeel & Ng, MWAL); otherwise
  /// only the latest policy is kept.
  bool policy_per_iteration = false;
  FeatureSpaceStep step = FeatureSpaceStep::kNewMu;
  /// Finds a declared parameter; nullptr when the learner has none of that name.
  const ParamSpec* Param(const std::string& name) const;
  /// The parameter named `name` (nullptr when none), to adjust.
  ParamSpec* MutableParam(const std::string& name);
};

/// What every learner is built from; pointers must outlive the learner. Thread contract: a value.
struct LearningProblem {
  Planner* planner = nullptr;       ///< the task's best response (required unless no_planner)
  Eigen::VectorXd mu_expert;        ///< μ̂_E in the planner's scaling
  const std::vector<engine::Trajectory>* demonstrations = nullptr;  ///< tabular tasks' demos
  const engine::TabularMdp* mdp = nullptr;  ///< nullptr when the task has none
  /// The imitation learners' problem (environment, expert, person, demonstrations); nullptr for
  /// the inverse-RL learners. Moved from by the factory.
  imitation::ImitationProblem* imitation = nullptr;
};

/// A set of learners, in menu order: a value that a task copies, filters and adjusts (STYLE.md §2:
/// one Register line per learner, no static self-registration). Thread contract: a value.
class LearnerRegistry {
 public:
  /// Adds `info` at the end; an entry with the same id is replaced in place.
  void Register(LearnerInfo info);
  /// The learner with this id, or nullptr.
  const LearnerInfo* Find(const std::string& id) const;
  const std::vector<LearnerInfo>& All() const { return learners_; }
  /// "max-margin, projection, ..." (for messages).
  std::string Ids() const;
  /// The learners whose requirements `offered` meets, in registry order.
  std::vector<LearnerInfo> Offered(const Capabilities& offered) const;
  /// Changes a registered learner in place (a task's description, defaults, extra parameters);
  /// fails on an unknown id.
  Status Adjust(const std::string& id, const std::function<void(LearnerInfo&)>& change);
  /// Sets one declared parameter's default (widening its bounds when needed); fails on an
  /// unknown id or parameter.
  Status WithDefault(const std::string& id, const std::string& param, double value);
  /// Moves a learner to the front of the menu; fails on an unknown id.
  Status MoveToFront(const std::string& id);
  /// The learner a menu starts on: DefaultRegistry's is projection (Abbeel & Ng's simpler method,
  /// the workbench's first choice); empty: the first one.
  const std::string& Preferred() const { return preferred_; }
  /// Sets Preferred(); fails on an unknown id.
  Status SetPreferred(const std::string& id);
  /// MakeLearner with this registry's entry for `id`.
  Result<std::unique_ptr<Learner>> Make(const std::string& id, const ParamValues& values,
                                        const LearningProblem& problem) const;

 private:
  std::vector<LearnerInfo> learners_;
  std::string preferred_;
};

/// The engine's learners: max-margin, projection, mwal, mmp, maxent, maxcausalent.
const LearnerRegistry& DefaultRegistry();
/// DefaultRegistry().All().
const std::vector<LearnerInfo>& Learners();
/// DefaultRegistry().Find(id).
const LearnerInfo* FindLearner(const std::string& id);
/// DefaultRegistry().Ids().
std::string LearnerIds();

/// Every declared parameter at its default.
ParamValues DefaultParams(const LearnerInfo& info);
/// Parses one value for `spec`: numbers; bools as on/off/true/false/1/0; choices by name or
/// index. The error names the parameter and what it expected.
Result<double> ParseParam(const ParamSpec& spec, const std::string& text);
/// The value written back as text (the inverse of ParseParam).
std::string FormatParam(const ParamSpec& spec, double value);
/// Checks every value: known name, whole numbers for ints, inside [min, max], a valid choice.
Status CheckParams(const LearnerInfo& info, const ParamValues& values);
/// The values (defaults filled in) as a JSON object; choices and bools as their names.
engine::Json ParamsJson(const LearnerInfo& info, const ParamValues& values);

/// Builds `info`'s learner through its factory with `values` (missing ones default) for
/// `problem`. Fails with a message naming the learner or the parameter when a value is bad, the
/// problem lacks what the learner requires, the entry has no factory, or the learner itself
/// rejects its inputs (MMP: the planner's MmpLoss says why it has no loss).
Result<std::unique_ptr<Learner>> MakeLearner(const LearnerInfo& info, const ParamValues& values,
                                             const LearningProblem& problem);
/// DefaultRegistry().Make(id, values, problem): fails also when the id is unknown.
Result<std::unique_ptr<Learner>> MakeLearner(const std::string& id, const ParamValues& values,
                                             const LearningProblem& problem);

}  // namespace apprentice::learners
