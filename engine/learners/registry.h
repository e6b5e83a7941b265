#pragma once
// The learners as values (STYLE.md §2): each one declares its id, label, a one-line description
// and its parameters, so the workbench generates its form, the CLI and scripts parse
// `name=value`, and one factory builds any of them for a task-agnostic problem (a Planner, μ_E,
// the demonstrations, and the tabular MDP when the task has one).

#include <Eigen/Core>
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

/// A learner as the registry describes it. Thread contract: a value.
struct LearnerInfo {
  std::string id;           ///< Learner::Name() of what the factory builds
  std::string label;        ///< "Projection (Abbeel & Ng 2004)"
  std::string description;  ///< one line
  std::vector<ParamSpec> params;
  bool needs_tabular = false;  ///< needs the task's TabularMdp (MaxEnt, MMP's per-state loss)
  /// Finds a declared parameter; nullptr when the learner has none of that name.
  const ParamSpec* Param(const std::string& name) const;
};

/// What every learner is built from; pointers must outlive the learner. Thread contract: a value.
struct LearningProblem {
  Planner* planner = nullptr;       ///< the task's best response (required)
  Eigen::VectorXd mu_expert;        ///< μ̂_E in the planner's scaling
  const std::vector<engine::Trajectory>* demonstrations = nullptr;  ///< tabular tasks' demos
  const engine::TabularMdp* mdp = nullptr;  ///< nullptr when the task has none
};

/// Every learner, in menu order.
const std::vector<LearnerInfo>& Learners();
/// The learner with this id, or nullptr.
const LearnerInfo* FindLearner(const std::string& id);
/// "max-margin, projection, ..." (for messages).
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

/// Builds learner `id` with `values` (missing ones default) for `problem`. Fails with a message
/// naming the learner or the parameter when the id is unknown, a value is bad, the problem lacks
/// what the learner needs, or the learner itself rejects its inputs.
Result<std::unique_ptr<Learner>> MakeLearner(const std::string& id, const ParamValues& values,
                                             const LearningProblem& problem);

}  // namespace apprentice::learners
