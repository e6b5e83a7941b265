// Registry entries of the imitation learners (imitation_registry.h); the algorithms are
// dagger_family.h's, their parameters' meaning is in docs/imitation.md ("Learners").

#include "engine/imitation/imitation_registry.h"

#include <cmath>
#include <cstdio>

namespace apprentice::imitation {

namespace ln = learners;

namespace {

ln::ParamSpec Int(std::string name, std::string label, double def, double lo, double hi, std::string tip) {
  return {std::move(name), std::move(label), ln::ParamKind::kInt, def, lo, hi, false, {}, std::move(tip)};
}
ln::ParamSpec Double(std::string name, std::string label, double def, double lo, double hi, bool log, std::string tip) {
  return {std::move(name), std::move(label), ln::ParamKind::kDouble, def, lo, hi, log, {}, std::move(tip)};
}
ln::ParamSpec Choice(std::string name, std::string label, int def, std::vector<std::string> choices, std::string tip) {
  const double hi = static_cast<double>(choices.size()) - 1;
  return {std::move(name), std::move(label), ln::ParamKind::kChoice, static_cast<double>(def), 0, hi, false,
          std::move(choices), std::move(tip)};
}

const std::vector<std::string> kPolicyChoices = {"task default", "tabular", "linear-softmax", "knn", "mlp"};

std::string Num(double v) {
  if (std::isnan(v)) return "–";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::vector<ln::ParamSpec> CommonParams(Variant v) {
  std::vector<ln::ParamSpec> p;
  if (v != Variant::kBc) {
    p.push_back(Int("iterations", "iterations", 10, 1, 1000, "Iterations: each rolls out, aggregates D ← D ∪ D_i and retrains."));
    p.push_back(Int("episodes", "episodes per iteration", 5, 1, 1000, "Roll-out episodes in each iteration."));
    p.push_back(Int("steps", "steps per iteration", 0, 0, 1000000,
                    "Roll-out steps to collect in each iteration (0: just the episodes); ThriftyDAgger's obs_per_iter."));
  }
  p.push_back(Int("eval_episodes", "validation episodes", 5, 0, 1000,
                  "Autonomous roll-outs of the new policy after each retrain, always from the same seeds: the success rate."));
  p.push_back(Choice("policy", "policy", 0, kPolicyChoices, "The policy class to train; 'task default' keeps the task's choice."));
  p.push_back(Int("members", "ensemble members", 0, 0, 20,
                  "Bootstrapped members (0: the task's choice; the gated learners use at least 2, default 5)."));
  return p;
}

ln::LearnerInfo Info(Variant v) {
  ln::LearnerInfo i;
  i.id = VariantId(v);
  i.params = CommonParams(v);
  i.requirements.environment = true;
  i.requirements.no_planner = true;
  i.step = ln::FeatureSpaceStep::kNone;
  switch (v) {
    case Variant::kBc:
      i.label = "Behavioural cloning (Pomerleau 1989)";
      i.description = "Supervised learning on the demonstrations alone: the robot copies what the expert did where the expert went.";
      break;
    case Variant::kDagger:
      i.label = "DAgger (Ross, Gordon & Bagnell 2011)";
      i.description = "Roll out a mixture of the expert and the learner, label every visited state with the expert, aggregate, retrain.";
      i.params.push_back(Choice("beta", "β schedule", 0, {"indicator", "exponential"},
                                "indicator: β_i = I(i = 1), the expert drives only the first iteration; exponential: β_i = p^(i−1)."));
      i.params.push_back(Double("p", "decay p", 0.5, 0.0, 1.0, false, "The base of β_i = p^(i−1) (exponential schedule)."));
      break;
    case Variant::kHgDagger:
      i.label = "HG-DAgger (Kelly et al. 2019)";
      i.description = "The person watches the robot and takes over when needed; only the takeover segments join the data set.";
      break;
    case Variant::kEnsembleDagger:
      i.label = "EnsembleDAgger (Menda et al. 2018)";
      i.description = "The novice acts only where it agrees with the expert and its ensemble is sure; the expert labels every state.";
      i.params.push_back(Double("tau", "discrepancy τ", 0.5, 0.0, 100.0, false,
                                "The novice acts only if ‖a_nov − a_exp‖ ≤ τ (action-vector distance; one-hot for discrete actions)."));
      i.params.push_back(Double("chi", "doubt χ", 0.1, 0.0, 100.0, false, "…and only if its ensemble doubt ‖diag C‖₂ ≤ χ."));
      break;
    case Variant::kSafeDagger:
      i.label = "SafeDAgger (Zhang & Cho 2016)";
      i.description = "A safety classifier predicts where the robot would stray from the expert; only there is the expert asked.";
      i.params.push_back(Double("tau", "deviation τ", 0.5, 0.0, 100.0, false,
                                "The classifier learns 1[‖π(o) − π*(o)‖² > τ]: unsafe where the policy is that far from the expert."));
      i.params.push_back(Choice("classifier", "classifier", 0, {"linear-softmax", "mlp"}, "The safety classifier's policy class."));
      break;
    case Variant::kThriftyDagger:
      i.label = "ThriftyDAgger (Hoque et al. 2021)";
      i.description = "The robot asks for help where its ensemble disagrees (novel) or its Q_risk says the goal is unlikely (risky).";
      i.params.push_back(Double("alpha", "target rate α", 0.01, 0.0001, 0.5, true,
                                "The intervention rate the thresholds aim at: δ_h is the (1−α)-quantile of novelty, β_h the α-quantile of Q."));
      i.params.push_back(Double("gamma", "discount γ", 0.9999, 0.5, 1.0, false, "Q_risk's discount (the authors' 0.9999)."));
      i.params.push_back(Int("q_steps", "Q_risk steps", 2000, 0, 200000, "Gradient steps of Q_risk's TD training after each retrain."));
      break;
  }
  i.make = [v](const ln::LearnerInfo&, const ln::ParamValues& values,
               const ln::LearningProblem& problem) -> Result<std::unique_ptr<ln::Learner>> {
    if (!problem.imitation) return Error{std::string(VariantId(v)) + ": the task offers no imitation problem"};
    ImitationProblem& ip = *problem.imitation;
    const int policy = static_cast<int>(values.count("policy") ? values.at("policy") : 0);
    if (policy > 0) ip.policy.kind = kPolicyChoices[static_cast<size_t>(policy)];
    const int members = static_cast<int>(values.count("members") ? values.at("members") : 0);
    if (members > 0) ip.policy.members = members;
    Result<std::unique_ptr<ImitationLearner>> l = MakeImitationLearner(v, OptionsFromParams(v, values), std::move(ip));
    if (!l) return l.error();
    return std::unique_ptr<ln::Learner>(std::move(*l));
  };
  i.explain = [v](const ln::IterationRecord& r, const ln::IterationRecord*, const std::vector<std::string>&,
                  const Eigen::VectorXd&) { return ExplainImitation(v, r); };
  i.caption = [v](const ln::IterationRecord& r, const ln::IterationRecord*) { return CaptionImitation(v, r); };
  return i;
}

double Value(const ln::ParamValues& values, const std::string& name, double fallback) {
  auto it = values.find(name);
  return it == values.end() ? fallback : it->second;
}

}  // namespace

ImitationOptions OptionsFromParams(Variant v, const ln::ParamValues& values) {
  ImitationOptions o;
  o.iterations = static_cast<int>(Value(values, "iterations", v == Variant::kBc ? 1 : o.iterations));
  o.episodes = static_cast<int>(Value(values, "episodes", o.episodes));
  o.steps = static_cast<int>(Value(values, "steps", o.steps));
  o.eval_episodes = static_cast<int>(Value(values, "eval_episodes", o.eval_episodes));
  o.beta_exponential = Value(values, "beta", 0) > 0.5;
  o.beta_p = Value(values, "p", o.beta_p);
  o.tau = Value(values, "tau", o.tau);
  o.chi = Value(values, "chi", o.chi);
  o.classifier = Value(values, "classifier", 0) > 0.5 ? "mlp" : "linear-softmax";
  o.target_rate = Value(values, "alpha", o.target_rate);
  o.gamma = Value(values, "gamma", o.gamma);
  o.q_steps = static_cast<int>(Value(values, "q_steps", o.q_steps));
  return o;
}

void RegisterImitationLearners(ln::LearnerRegistry& registry) {
  for (Variant v : {Variant::kBc, Variant::kDagger, Variant::kHgDagger, Variant::kEnsembleDagger, Variant::kSafeDagger,
                    Variant::kThriftyDagger})
    registry.Register(Info(v));
}

std::string ExplainImitation(Variant v, const ln::IterationRecord& r) {
  const std::string it = "Iteration " + std::to_string(r.iteration) + ": ";
  const std::string data = "|D_i| = " + Num(r.Extra("new_samples")) + " new samples, |D| = " + Num(r.Extra("dataset_size")) + ". ";
  const std::string result = "Retrained on D; alone, the new policy reached the goal in " +
                             Num(100.0 * r.Extra("success_rate")) + " % of the validation roll-outs.";
  switch (v) {
    case Variant::kBc:
      return "Fitted the policy to the " + Num(r.Extra("dataset_size")) +
             " demonstrated (observation, action) pairs; it has only seen the states the expert visited. It reached the goal in " +
             Num(100.0 * r.Extra("success_rate")) + " % of the validation roll-outs.";
    case Variant::kDagger:
      return it + "the expert drove each step with probability β = " + Num(r.Extra("beta")) +
             ", the learner otherwise; the expert labelled every state visited, including the learner's mistakes. " + data + result;
    case Variant::kHgDagger:
      return it + "the person took over " + Num(r.Extra("person")) +
             " times; only the steps they drove joined D. " + data + "Doubt threshold τ (mean of the last quarter of the takeover doubts) = " +
             Num(r.Extra("tau", std::nan(""))) + ". " + result;
    case Variant::kEnsembleDagger:
      return it + "the novice drove where ‖a_nov − a_exp‖ ≤ τ = " + Num(r.Extra("tau")) + " and doubt ≤ χ = " + Num(r.Extra("chi")) +
             " (" + Num(100.0 * r.Extra("autonomous_fraction")) + " % of the steps); the expert drove the rest and labelled every state. " +
             data + result;
    case Variant::kSafeDagger:
      return it + "the safety classifier sent " + Num(r.Extra("other")) +
             " requests to the expert; only the queried states joined D. " + data + result;
    case Variant::kThriftyDagger:
      return it + "the robot asked for help " + Num(r.Extra("novel")) + " times as novel (novelty > δ_h = " +
             Num(r.Extra("delta_h")) + ") and " + Num(r.Extra("risky")) + " times as risky (Q < β_h = " + Num(r.Extra("beta_h")) +
             "); it drove " + Num(100.0 * r.Extra("autonomous_fraction")) + " % of the steps itself (target rate α = " +
             Num(r.Extra("target_rate")) + "). " + data + result;
  }
  return it + data + result;
}

std::string CaptionImitation(Variant v, const ln::IterationRecord& r) {
  const std::string success = "success " + Num(100.0 * r.Extra("success_rate")) + " %";
  switch (v) {
    case Variant::kBc: return "fitted the demonstrations (" + success + ")";
    case Variant::kDagger: return "β = " + Num(r.Extra("beta")) + ", +" + Num(r.Extra("new_samples")) + " expert labels (" + success + ")";
    case Variant::kHgDagger: return Num(r.Extra("person")) + " takeovers, +" + Num(r.Extra("new_samples")) + " samples (" + success + ")";
    case Variant::kThriftyDagger:
      return Num(r.Extra("novel")) + " novel, " + Num(r.Extra("risky")) + " risky requests (" + success + ")";
    default: return Num(r.Extra("interventions")) + " interventions, +" + Num(r.Extra("new_samples")) + " samples (" + success + ")";
  }
}

}  // namespace apprentice::imitation
