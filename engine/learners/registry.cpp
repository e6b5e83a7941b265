#include "engine/learners/registry.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "engine/learners/abbeel_ng.h"
#include "engine/learners/maxent.h"
#include "engine/learners/mmp.h"
#include "engine/learners/mwal.h"

namespace apprentice::learners {

namespace {

ParamSpec Int(std::string name, std::string label, double def, double lo, double hi, std::string tip) {
  return {std::move(name), std::move(label), ParamKind::kInt, def, lo, hi, false, {}, std::move(tip)};
}
ParamSpec Double(std::string name, std::string label, double def, double lo, double hi, bool log,
                 std::string tip) {
  return {std::move(name), std::move(label), ParamKind::kDouble, def, lo, hi, log, {}, std::move(tip)};
}
ParamSpec Bool(std::string name, std::string label, bool def, std::string tip) {
  return {std::move(name), std::move(label), ParamKind::kBool, def ? 1.0 : 0.0, 0, 1, false, {}, std::move(tip)};
}
ParamSpec Choice(std::string name, std::string label, int def, std::vector<std::string> choices, std::string tip) {
  const double hi = static_cast<double>(choices.size()) - 1;
  return {std::move(name), std::move(label), ParamKind::kChoice, static_cast<double>(def), 0, hi, false,
          std::move(choices), std::move(tip)};
}

// the CLI's defaults (apprentice learn): 30 iterations, ε = 0.001, rate 0.1, λ = 0.01, seed 0
ParamSpec Iterations(const char* tip) { return Int("iterations", "iterations", 30, 1, 100000, tip); }
ParamSpec Seed() {
  // values are doubles: every integer up to 2^53 − 1 is exact
  return Int("seed", "seed", 0, 0, 9007199254740991.0, "Seed of the random initial policy π(0): the same seed gives the same run.");
}

std::vector<LearnerInfo> BuildLearners() {
  const std::string an_eps =
      "Stop once the margin t(i) = max_w min_j w·(μ_E − μ(j)) is at most ε (μ scaled by 1−γ, so every "
      "component lies in [0, 1]).";
  std::vector<LearnerInfo> v;
  v.push_back({"max-margin",
               "Max-margin (Abbeel & Ng 2004)",
               "Each iteration solves a QP for the w (‖w‖ ≤ 1) that best separates μ_E from every μ(j) found so far, then plans under it.",
               {Iterations("Budget of RL calls (planner solves) after the random π(0)."),
                Double("epsilon", "stop at margin ε", 1e-3, 1e-15, 1000.0, true, an_eps), Seed()},
               false});
  v.push_back({"projection",
               "Projection (Abbeel & Ng 2004)",
               "Each iteration projects μ_E onto the line from μ̄(i−1) to μ(i); w = μ_E − μ̄ points from the projection to the expert.",
               {Iterations("Budget of RL calls (planner solves) after the random π(0)."),
                Double("epsilon", "stop at margin ε", 1e-3, 1e-15, 1000.0, true,
                       "Stop once t(i) = ‖μ_E − μ̄(i−1)‖ is at most ε (μ scaled by 1−γ)."),
                Seed()},
               false});
  v.push_back({"mwal",
               "MWAL (Syed & Schapire 2007)",
               "A game against the expert: multiplicative weights over the features, planning a best response each round.",
               {Iterations("T, the number of rounds; it also fixes the step β = 1/(1 + √(2 ln k / T)).")},
               false});
  v.push_back({"mmp",
               "Maximum margin planning (Ratliff et al. 2006)",
               "Subgradient descent on the structured hinge: plan with a loss for leaving the demonstrated cells, step w towards μ_E.",
               {Iterations("Subgradient steps."),
                Double("rate", "step size r", 0.1, 1e-6, 100.0, true, "r in the step size α_t = r/√t."),
                Double("lambda", "regulariser λ", 0.01, 0.0, 100.0, false,
                       "L2 regulariser (λ/2)‖w‖²; the slack weight is C = 1/λ.")},
               true});
  const ParamSpec optimizer = Choice("optimizer", "optimizer", 0, {"adam", "gradient"},
                                     "adam: Adam steps (robust to the features' scale); gradient: θ ← θ + α(μ_D − E[φ]).");
  v.push_back({"maxent",
               "Maximum entropy IRL (Ziebart et al. 2008)",
               "Backward pass (partition function), forward pass (state visitation), then a gradient step θ ← θ + α(μ_D − E[φ]).",
               {Iterations("Gradient steps (each one backward + forward pass)."),
                Double("rate", "learning rate α", 0.1, 1e-6, 100.0, true, "Step size of the optimiser."),
                Double("epsilon", "stop at ‖gradient‖ ≤", 1e-3, 1e-15, 1000.0, true,
                       "Stop once the gradient's norm ‖μ_D − E[φ]‖ is at most this."),
                optimizer,
                Int("horizon", "path length T", 0, 0, 100000,
                    "States per path in the backward and forward passes; 0 = the longest demonstration."),
                Bool("require_terminal", "paths must end at the goal", false,
                     "Count only paths that end in a terminal state (Ziebart's goal-conditioned form).")},
               true});
  v.push_back({"maxcausalent",
               "Maximum causal entropy IRL (Ziebart et al. 2010)",
               "Soft value iteration (a softmax Bellman backup), the discounted visitation of its soft policy, then a gradient step.",
               {Iterations("Gradient steps (each one soft-Bellman solve + visitation)."),
                Double("rate", "learning rate α", 0.1, 1e-6, 100.0, true, "Step size of the optimiser."),
                Double("epsilon", "stop at ‖gradient‖ ≤", 1e-3, 1e-15, 1000.0, true,
                       "Stop once the gradient's norm ‖μ_D − E[φ]‖ is at most this."),
                optimizer},
               true});
  return v;
}

std::string Number(double v) {
  std::ostringstream os;
  os.precision(12);
  os << v;
  return os.str();
}

double Get(const LearnerInfo& info, const ParamValues& values, const std::string& name) {
  auto it = values.find(name);
  if (it != values.end()) return it->second;
  const ParamSpec* p = info.Param(name);
  return p ? p->default_value : 0.0;
}

template <typename T>
Result<std::unique_ptr<Learner>> Upcast(Result<std::unique_ptr<T>> r) {
  if (!r) return r.error();
  return std::unique_ptr<Learner>(std::move(*r));
}

}  // namespace

const ParamSpec* LearnerInfo::Param(const std::string& name) const {
  for (const ParamSpec& p : params)
    if (p.name == name) return &p;
  return nullptr;
}

const std::vector<LearnerInfo>& Learners() {
  static const std::vector<LearnerInfo> learners = BuildLearners();
  return learners;
}

const LearnerInfo* FindLearner(const std::string& id) {
  for (const LearnerInfo& l : Learners())
    if (l.id == id) return &l;
  return nullptr;
}

std::string LearnerIds() {
  std::string s;
  for (const LearnerInfo& l : Learners()) s += (s.empty() ? "" : ", ") + l.id;
  return s;
}

ParamValues DefaultParams(const LearnerInfo& info) {
  ParamValues v;
  for (const ParamSpec& p : info.params) v[p.name] = p.default_value;
  return v;
}

Result<double> ParseParam(const ParamSpec& spec, const std::string& text) {
  if (spec.kind == ParamKind::kBool) {
    if (text == "on" || text == "true" || text == "yes" || text == "1") return 1.0;
    if (text == "off" || text == "false" || text == "no" || text == "0") return 0.0;
    return Error{"parameter \"" + spec.name + "\" expects on or off, got \"" + text + "\""};
  }
  if (spec.kind == ParamKind::kChoice) {
    for (size_t i = 0; i < spec.choices.size(); ++i)
      if (spec.choices[i] == text) return static_cast<double>(i);
    std::string list;
    for (const std::string& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
    return Error{"parameter \"" + spec.name + "\" expects one of " + list + ", got \"" + text + "\""};
  }
  double v = 0.0;
  try {
    size_t used = 0;
    v = std::stod(text, &used);
    if (used != text.size()) throw std::invalid_argument(text);
  } catch (...) {
    return Error{"parameter \"" + spec.name + "\" expects a number, got \"" + text + "\""};
  }
  return v;
}

std::string FormatParam(const ParamSpec& spec, double value) {
  switch (spec.kind) {
    case ParamKind::kBool: return value != 0.0 ? "on" : "off";
    case ParamKind::kChoice: {
      const auto i = static_cast<size_t>(value);
      return value >= 0 && i < spec.choices.size() ? spec.choices[i] : Number(value);
    }
    case ParamKind::kInt: return std::to_string(static_cast<long long>(value));
    case ParamKind::kDouble: return Number(value);
  }
  return Number(value);
}

Status CheckParams(const LearnerInfo& info, const ParamValues& values) {
  for (const auto& [name, v] : values) {
    const ParamSpec* p = info.Param(name);
    if (!p) {
      std::string list;
      for (const ParamSpec& q : info.params) list += (list.empty() ? "" : ", ") + q.name;
      return Error{info.id + " has no parameter \"" + name + "\" (" + list + ")"};
    }
    if (!std::isfinite(v)) return Error{"parameter \"" + name + "\" must be a finite number"};
    if ((p->kind == ParamKind::kInt || p->kind == ParamKind::kChoice || p->kind == ParamKind::kBool) &&
        v != std::round(v))
      return Error{"parameter \"" + name + "\" must be a whole number (got " + Number(v) + ")"};
    if (v < p->min || v > p->max) {
      if (p->kind == ParamKind::kChoice) return Error{"parameter \"" + name + "\": no choice " + Number(v)};
      return Error{"parameter \"" + name + "\" must lie in [" + Number(p->min) + ", " + Number(p->max) + "] (got " +
                   Number(v) + ")"};
    }
  }
  return Status::Ok();
}

engine::Json ParamsJson(const LearnerInfo& info, const ParamValues& values) {
  engine::Json j = engine::Json::object();
  for (const ParamSpec& p : info.params) {
    const double v = Get(info, values, p.name);
    switch (p.kind) {
      case ParamKind::kInt: j[p.name] = static_cast<long long>(v); break;
      case ParamKind::kDouble: j[p.name] = v; break;
      case ParamKind::kBool: j[p.name] = v != 0.0; break;
      case ParamKind::kChoice: j[p.name] = FormatParam(p, v); break;
    }
  }
  return j;
}

Result<std::unique_ptr<Learner>> MakeLearner(const std::string& id, const ParamValues& values,
                                             const LearningProblem& problem) {
  const LearnerInfo* info = FindLearner(id);
  if (!info) return Error{"unknown learner \"" + id + "\" (" + LearnerIds() + ")"};
  if (Status s = CheckParams(*info, values); !s) return s.error();
  if (!problem.planner) return Error{info->label + ": no planner for this task"};
  if (info->needs_tabular && (!problem.mdp || !problem.demonstrations))
    return Error{info->label + " needs a tabular MDP and its demonstrations; this task has none"};
  auto get = [&](const std::string& name) { return Get(*info, values, name); };
  const int iterations = static_cast<int>(get("iterations"));
  if (id == "max-margin" || id == "projection") {
    AbbeelNgOptions o;
    o.method = id == "max-margin" ? AbbeelNgMethod::kMaxMargin : AbbeelNgMethod::kProjection;
    o.epsilon = get("epsilon");
    o.max_iterations = iterations;
    o.seed = static_cast<uint64_t>(get("seed"));
    return Upcast(AbbeelNgLearner::Create(*problem.planner, problem.mu_expert, o));
  }
  if (id == "mwal") {
    MwalOptions o;
    o.iterations = iterations;
    return Upcast(MwalLearner::Create(*problem.planner, problem.mu_expert, o));
  }
  if (id == "mmp") {
    MmpOptions o;
    o.rate = get("rate");
    o.regularization = get("lambda");
    o.max_iterations = iterations;
    return Upcast(MmpLearner::Create(
        {{problem.planner, problem.mu_expert, OffPathLoss(problem.mdp->num_states(), *problem.demonstrations), 1.0}}, o));
  }
  // maxent, maxcausalent
  MaxEntOptions o;
  o.variant = id == "maxent" ? MaxEntVariant::kMaxEnt : MaxEntVariant::kMaxCausalEnt;
  o.optimizer = get("optimizer") == 0.0 ? MaxEntOptimizer::kAdam : MaxEntOptimizer::kGradientAscent;
  o.learning_rate = get("rate");
  o.gradient_tolerance = get("epsilon");
  o.max_iterations = iterations;
  if (o.variant == MaxEntVariant::kMaxEnt) {
    o.horizon = static_cast<int>(get("horizon"));
    o.require_terminal = get("require_terminal") != 0.0;
  }
  return Upcast(MaxEntLearner::Create(*problem.mdp, *problem.demonstrations, o));
}

}  // namespace apprentice::learners
