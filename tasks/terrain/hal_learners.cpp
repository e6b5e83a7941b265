#include "tasks/terrain/hal_learners.h"

#include "engine/learners/explain.h"

namespace apprentice::tasks::terrain {

namespace {

namespace ln = learners;

std::vector<ln::ParamSpec> Params(int iterations) {
  std::vector<ln::ParamSpec> p;
  p.push_back({"iterations", "iterations", ln::ParamKind::kInt, static_cast<double>(iterations), 1, 2000, true, {},
               "Projected-subgradient steps; the best w (lowest objective) is kept."});
  p.push_back({"rate", "step size α", ln::ParamKind::kDouble, 2.0, 0.01, 50, true, {},
               "α_t = rate / √t: larger moves the weights faster and less steadily."});
  p.push_back({"regularization", "regularization λ", ln::ParamKind::kDouble, 0.01, 0.0, 1.0, false, {},
               "(λ/2)‖w‖²: larger keeps the weights small (and the costs closer to flat)."});
  p.push_back({"path_loss", "path loss", ln::ParamKind::kDouble, 0.5, 0.0, 5.0, false, {},
               "Loss per metre off the demonstrated body path (Maximum Margin Planning's loss augmentation)."});
  return p;
}

// Kolter, Abbeel & Ng 2007, §3: one projected subgradient step on C_b·(body hinge) + C_f·(footstep
// hinges) + (λ/2)‖w‖², w ≥ 0
ln::LearnerInfo Hal(std::string id, std::string label, std::string description, HalVariant variant) {
  ln::LearnerInfo i;
  i.id = std::move(id);
  i.label = std::move(label);
  i.description = std::move(description);
  i.params = Params(150);
  const bool body = variant != HalVariant::kFootstepsOnly, feet = variant != HalVariant::kBodyOnly;
  i.explain = [body, feet](const ln::IterationRecord& r, const ln::IterationRecord*,
                           const std::vector<std::string>& names, const Eigen::VectorXd&) {
    const auto num = ln::FormatNumber;
    std::string s = "Iteration " + std::to_string(r.iteration) + ": under w = (" + ln::FormatVector(names, r.weights) + ")";
    if (body)
      s += " planned the body path with the loss-augmented cost (a loss for every metre off the demonstrated path); "
           "it beats the demonstration by the body hinge " + num(r.Extra("body_hinge")) + ".";
    if (feet)
      s += std::string(body ? " Then" : "") + " checked every footstep label against the other footholds of its "
           "search area: footstep hinge " + num(r.Extra("footstep_hinge")) + ", " +
           num(r.Extra("footstep_violations")) + " labels with cheaper footholds.";
    return s + " Took a projected subgradient step of size α = " + num(r.Extra("alpha")) + " (‖g‖ = " +
           num(r.Extra("grad_norm")) + "), keeping w ≥ 0.";
  };
  i.caption = [body, feet](const ln::IterationRecord& r, const ln::IterationRecord*) {
    const std::string what = body && feet ? "body path and footstep constraints" : body ? "body-path constraint"
                                                                                         : "footstep constraints";
    return what + ", subgradient step α = " + ln::FormatNumber(r.Extra("alpha"));
  };
  return i;
}

}  // namespace

ln::LearnerRegistry HalLearners() {
  ln::LearnerRegistry r;
  r.Register(Hal("hal", "HAL: body path + footsteps",
                 "Kolter, Abbeel & Ng 2007: one weight vector under both the body-path and the footstep max-margin constraints.",
                 HalVariant::kHierarchical));
  r.Register(Hal("hal-footsteps", "HAL: footstep labels only", "The footstep constraints alone (C_b = 0).",
                 HalVariant::kFootstepsOnly));
  r.Register(Hal("hal-body", "HAL: body path only", "The body-path constraints alone (C_f = 0), as Maximum Margin Planning.",
                 HalVariant::kBodyOnly));
  return r;
}

HalVariant HalVariantOf(const std::string& id) {
  if (id == "hal-footsteps") return HalVariant::kFootstepsOnly;
  if (id == "hal-body") return HalVariant::kBodyOnly;
  return HalVariant::kHierarchical;
}

}  // namespace apprentice::tasks::terrain
