#include "engine/learners/registry.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "engine/imitation/imitation_registry.h"
#include "engine/learners/abbeel_ng.h"
#include "engine/learners/explain.h"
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

template <typename T>
Result<std::unique_ptr<Learner>> Upcast(Result<std::unique_ptr<T>> r) {
  if (!r) return r.error();
  return std::unique_ptr<Learner>(std::move(*r));
}

int Iters(const ParamValues& v) { return static_cast<int>(v.at("iterations")); }

// Abbeel & Ng 2004, §3: the max-margin and projection methods
LearnerFactory AbbeelNg(AbbeelNgMethod method) {
  return [method](const LearnerInfo&, const ParamValues& v, const LearningProblem& problem) {
    AbbeelNgOptions o;
    o.method = method;
    o.epsilon = v.at("epsilon");
    o.max_iterations = Iters(v);
    o.seed = static_cast<uint64_t>(v.at("seed"));
    if (auto clamp = v.find("clamp"); clamp != v.end()) o.clamp_step = clamp->second != 0.0;
    return Upcast(AbbeelNgLearner::Create(*problem.planner, problem.mu_expert, o));
  };
}

// Syed & Schapire 2007, Algorithm 1
Result<std::unique_ptr<Learner>> MakeMwal(const LearnerInfo&, const ParamValues& v, const LearningProblem& problem) {
  MwalOptions o;
  o.iterations = Iters(v);
  return Upcast(MwalLearner::Create(*problem.planner, problem.mu_expert, o));
}

// Ratliff et al. 2006: one training world whose loss l (eq. 3) and feasible rewards (§3.1 step 3)
// the task's planner supplies; `loss` per unit of it where the task declares that parameter, else 1.
// margin = off-path (tabular tasks): Ratliff et al.'s "1 off the demonstrated states" instead of the
// planner's loss (the tabular planner's: the lecture's count of observed states where actions disagree)
Result<std::unique_ptr<Learner>> MakeMmp(const LearnerInfo&, const ParamValues& v, const LearningProblem& problem) {
  const auto loss_weight = v.find("loss");
  const double weight = loss_weight != v.end() ? loss_weight->second : 1.0;
  const auto margin = v.find("margin");
  const bool off_path = margin != v.end() && margin->second == 1.0;
  Result<LossAugmentation> loss = Error{""};
  if (off_path) {
    if (!problem.mdp || !problem.demonstrations || problem.demonstrations->empty())
      return Error{"Maximum margin planning: the off-path margin needs a tabular task and its demonstrations"};
    loss = LossAugmentation{OffPathLoss(problem.mdp->num_states(), *problem.demonstrations, weight), {}};
  } else {
    loss = problem.planner->MmpLoss(problem.demonstrations, weight);
  }
  if (!loss) return Error{"Maximum margin planning: " + loss.error().message};
  MmpOptions o;
  o.rate = v.at("rate");
  o.regularization = v.at("lambda");
  o.max_iterations = Iters(v);
  o.projection = std::move(loss->projection);
  return Upcast(MmpLearner::Create({{problem.planner, problem.mu_expert, std::move(loss->loss), 1.0}}, o));
}

// Ziebart et al. 2008 (MaxEnt) and 2010 (the causal variant)
LearnerFactory MaxEnt(MaxEntVariant variant) {
  return [variant](const LearnerInfo&, const ParamValues& v, const LearningProblem& problem) {
    MaxEntOptions o;
    o.variant = variant;
    o.optimizer = v.at("optimizer") == 0.0 ? MaxEntOptimizer::kAdam : MaxEntOptimizer::kGradientAscent;
    o.learning_rate = v.at("rate");
    o.gradient_tolerance = v.at("epsilon");
    o.max_iterations = Iters(v);
    if (variant == MaxEntVariant::kMaxEnt) {
      o.horizon = static_cast<int>(v.at("horizon"));
      o.require_terminal = v.at("require_terminal") != 0.0;
    }
    return Upcast(MaxEntLearner::Create(*problem.mdp, *problem.demonstrations, o));
  };
}

// the explanation functions take what they use
ExplainFn Explain(std::string (*f)(const IterationRecord&, const std::vector<std::string>&)) {
  return [f](const IterationRecord& r, const IterationRecord*, const std::vector<std::string>& names,
             const Eigen::VectorXd&) { return f(r, names); };
}
CaptionFn Caption(std::string (*f)(const IterationRecord&)) {
  return [f](const IterationRecord& r, const IterationRecord*) { return f(r); };
}

LearnerInfo MaxMarginInfo(const std::string& an_eps) {
  LearnerInfo i;
  i.id = "max-margin";
  i.label = "Max-margin (Abbeel & Ng 2004)";
  i.description = "Each iteration solves a QP for the w (‖w‖ ≤ 1) that best separates μ_E from every μ(j) found so far, then plans under it.";
  i.params = {Iterations("Budget of RL calls (planner solves) after the random π(0)."),
              Double("epsilon", "stop at margin ε", 1e-3, 1e-15, 1000.0, true, an_eps), Seed()};
  i.make = AbbeelNg(AbbeelNgMethod::kMaxMargin);
  i.explain = Explain(ExplainMaxMargin);
  i.caption = Caption(CaptionMaxMargin);
  i.random_first_iteration = true;
  i.policy_per_iteration = true;
  return i;
}

LearnerInfo ProjectionInfo() {
  LearnerInfo i;
  i.id = "projection";
  i.label = "Projection (Abbeel & Ng 2004)";
  i.description = "Each iteration projects μ_E onto the line from μ̄(i−1) to μ(i); w = μ_E − μ̄ points from the projection to the expert.";
  i.params = {Iterations("Budget of RL calls (planner solves) after the random π(0)."),
              Double("epsilon", "stop at margin ε", 1e-3, 1e-15, 1000.0, true,
                     "Stop once t(i) = ‖μ_E − μ̄(i−1)‖ is at most ε (μ scaled by 1−γ)."),
              Seed(),
              Bool("clamp", "clamp the step c to [0, 1]", true,
                   "Keeps μ̄ a mixture of the policies found (λ ≥ 0). The paper's §3.1 projects without a "
                   "clamp; its reproduction turns this off.")};
  i.make = AbbeelNg(AbbeelNgMethod::kProjection);
  i.explain = Explain(ExplainProjection);
  i.caption = Caption(CaptionProjection);
  i.random_first_iteration = true;
  i.policy_per_iteration = true;
  i.step = FeatureSpaceStep::kMuBarArrow;
  return i;
}

LearnerInfo MwalInfo() {
  LearnerInfo i;
  i.id = "mwal";
  i.label = "MWAL (Syed & Schapire 2007)";
  i.description = "A game against the expert: multiplicative weights over the features, planning a best response each round.";
  i.params = {Iterations("T, the number of rounds; it also fixes the step β = 1/(1 + √(2 ln k / T)).")};
  i.requirements.features_more_is_better = true;
  i.make = MakeMwal;
  i.explain = Explain(ExplainMwal);
  i.caption = Caption(CaptionMwal);
  i.policy_per_iteration = true;
  return i;
}

LearnerInfo MmpInfo() {
  LearnerInfo i;
  i.id = "mmp";
  i.label = "Maximum margin planning (Ratliff et al. 2006)";
  i.description = "Subgradient descent on the structured hinge: plan with a loss for leaving the demonstrated cells, step w towards μ_E.";
  i.params = {Iterations("Subgradient steps."),
              Double("rate", "step size r", 0.1, 1e-6, 100.0, true, "r in the step size α_t = r/√t."),
              Double("lambda", "regulariser λ", 0.01, 0.0, 100.0, false,
                     "L2 regulariser (λ/2)‖w‖²; the slack weight is C = 1/λ."),
              Choice("margin", "structured margin", 0, {"disagree", "off-path"},
                     "disagree (the lecture's): 1 for each visit to an observed state with an action the "
                     "demonstration does not take there; off-path (Ratliff et al.): 1 for each visit to a "
                     "state no demonstration visits.")};
  i.requirements.loss_augmented = true;
  i.make = MakeMmp;
  i.explain = Explain(ExplainMmp);
  i.caption = Caption(CaptionMmp);
  return i;
}

LearnerInfo MaxEntInfo(bool causal) {
  const ParamSpec optimizer = Choice("optimizer", "optimizer", 0, {"adam", "gradient"},
                                     "adam: Adam steps (robust to the features' scale); gradient: θ ← θ + α(μ_D − E[φ]).");
  LearnerInfo i;
  i.id = causal ? "maxcausalent" : "maxent";
  i.label = causal ? "Maximum causal entropy IRL (Ziebart et al. 2010)" : "Maximum entropy IRL (Ziebart et al. 2008)";
  i.description = causal ? "Soft value iteration (a softmax Bellman backup), the discounted visitation of its soft policy, then a gradient step."
                         : "Backward pass (partition function), forward pass (state visitation), then a gradient step θ ← θ + α(μ_D − E[φ]).";
  i.params = {Iterations(causal ? "Gradient steps (each one soft-Bellman solve + visitation)."
                                : "Gradient steps (each one backward + forward pass)."),
              Double("rate", "learning rate α", 0.1, 1e-6, 100.0, true, "Step size of the optimiser."),
              Double("epsilon", "stop at ‖gradient‖ ≤", 1e-3, 1e-15, 1000.0, true,
                     "Stop once the gradient's norm ‖μ_D − E[φ]‖ is at most this."),
              optimizer};
  if (!causal) {
    i.params.push_back(Int("horizon", "path length T", 0, 0, 100000,
                           "States per path in the backward and forward passes; 0 = the longest demonstration."));
    i.params.push_back(Bool("require_terminal", "paths must end at the goal", false,
                            "Count only paths that end in a terminal state (Ziebart's goal-conditioned form)."));
  }
  i.requirements.tabular_mdp = true;
  i.make = MaxEnt(causal ? MaxEntVariant::kMaxCausalEnt : MaxEntVariant::kMaxEnt);
  i.explain = [causal](const IterationRecord& r, const IterationRecord*, const std::vector<std::string>& names,
                       const Eigen::VectorXd&) { return ExplainMaxEnt(r, names, causal); };
  i.caption = [causal](const IterationRecord&, const IterationRecord*) { return CaptionMaxEnt(causal); };
  i.step = FeatureSpaceStep::kNone;
  return i;
}

LearnerRegistry BuildDefault() {
  const std::string an_eps =
      "Stop once the margin t(i) = max_w min_j w·(μ_E − μ(j)) is at most ε (μ scaled by 1−γ, so every "
      "component lies in [0, 1]).";
  LearnerRegistry r;
  r.Register(MaxMarginInfo(an_eps));
  r.Register(ProjectionInfo());
  r.Register(MwalInfo());
  r.Register(MmpInfo());
  r.Register(MaxEntInfo(false));
  r.Register(MaxEntInfo(true));
  // behavioural cloning and the DAgger family: offered only where a task has an Environment
  imitation::RegisterImitationLearners(r);
  (void)r.SetPreferred("projection");
  return r;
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

}  // namespace

const ParamSpec* LearnerInfo::Param(const std::string& name) const {
  for (const ParamSpec& p : params)
    if (p.name == name) return &p;
  return nullptr;
}

ParamSpec* LearnerInfo::MutableParam(const std::string& name) {
  for (ParamSpec& p : params)
    if (p.name == name) return &p;
  return nullptr;
}

bool Capabilities::Meets(const Requirements& r) const {
  return (!r.tabular_mdp || has_mdp) && (!r.loss_augmented || loss_augmented) &&
         (!r.features_more_is_better || features_more_is_better) && (!r.environment || has_environment);
}

void LearnerRegistry::Register(LearnerInfo info) {
  for (LearnerInfo& l : learners_)
    if (l.id == info.id) {
      l = std::move(info);
      return;
    }
  learners_.push_back(std::move(info));
}

const LearnerInfo* LearnerRegistry::Find(const std::string& id) const {
  for (const LearnerInfo& l : learners_)
    if (l.id == id) return &l;
  return nullptr;
}

std::string LearnerRegistry::Ids() const {
  std::string s;
  for (const LearnerInfo& l : learners_) s += (s.empty() ? "" : ", ") + l.id;
  return s;
}

std::vector<LearnerInfo> LearnerRegistry::Offered(const Capabilities& offered) const {
  std::vector<LearnerInfo> out;
  for (const LearnerInfo& l : learners_)
    if (offered.Meets(l.requirements)) out.push_back(l);
  return out;
}

Status LearnerRegistry::Adjust(const std::string& id, const std::function<void(LearnerInfo&)>& change) {
  for (LearnerInfo& l : learners_)
    if (l.id == id) {
      change(l);
      return Status::Ok();
    }
  return Error{"no learner \"" + id + "\" to adjust (" + Ids() + ")"};
}

Status LearnerRegistry::WithDefault(const std::string& id, const std::string& param, double value) {
  std::string missing;
  Status s = Adjust(id, [&](LearnerInfo& l) {
    ParamSpec* p = l.MutableParam(param);
    if (!p) {
      missing = l.id + " has no parameter \"" + param + "\"";
      return;
    }
    p->default_value = value;
    p->min = std::min(p->min, value);
    p->max = std::max(p->max, value);
  });
  if (!s) return s;
  if (!missing.empty()) return Error{missing};
  return Status::Ok();
}

Status LearnerRegistry::MoveToFront(const std::string& id) {
  auto it = std::find_if(learners_.begin(), learners_.end(), [&](const LearnerInfo& l) { return l.id == id; });
  if (it == learners_.end()) return Error{"no learner \"" + id + "\" (" + Ids() + ")"};
  std::rotate(learners_.begin(), it, it + 1);
  return Status::Ok();
}

Status LearnerRegistry::SetPreferred(const std::string& id) {
  if (!Find(id)) return Error{"no learner \"" + id + "\" (" + Ids() + ")"};
  preferred_ = id;
  return Status::Ok();
}

Result<std::unique_ptr<Learner>> LearnerRegistry::Make(const std::string& id, const ParamValues& values,
                                                       const LearningProblem& problem) const {
  const LearnerInfo* info = Find(id);
  if (!info) return Error{"unknown learner \"" + id + "\" (" + Ids() + ")"};
  return MakeLearner(*info, values, problem);
}

const LearnerRegistry& DefaultRegistry() {
  static const LearnerRegistry registry = BuildDefault();
  return registry;
}

const std::vector<LearnerInfo>& Learners() { return DefaultRegistry().All(); }

const LearnerInfo* FindLearner(const std::string& id) { return DefaultRegistry().Find(id); }

std::string LearnerIds() { return DefaultRegistry().Ids(); }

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

Result<std::unique_ptr<Learner>> MakeLearner(const LearnerInfo& info, const ParamValues& values,
                                             const LearningProblem& problem) {
  if (Status s = CheckParams(info, values); !s) return s.error();
  if (!problem.planner && !info.requirements.no_planner) return Error{info.label + ": no planner for this task"};
  if (info.requirements.environment && !problem.imitation)
    return Error{info.label + " needs an environment and its expert; this task has none"};
  if (info.requirements.tabular_mdp && (!problem.mdp || !problem.demonstrations))
    return Error{info.label + " needs a tabular MDP and its demonstrations; this task has none"};
  if (!info.make) return Error{info.label + ": the task builds this learner itself (it has no factory)"};
  ParamValues full = DefaultParams(info);
  for (const auto& [name, v] : values) full[name] = v;
  return info.make(info, full, problem);
}

Result<std::unique_ptr<Learner>> MakeLearner(const std::string& id, const ParamValues& values,
                                             const LearningProblem& problem) {
  return DefaultRegistry().Make(id, values, problem);
}

}  // namespace apprentice::learners
