#include "engine/learners/explain.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace apprentice::learners {

namespace {

std::string Short(const std::string& name) {
  const auto colon = name.find(':');
  return colon == std::string::npos ? name : name.substr(colon + 1);
}

const auto Num = FormatNumber;

// Abbeel & Ng 2004, §3: iteration 0 is the random π(0) and its μ(0), before the budget's RL calls
std::string AbbeelNgStart(const IterationRecord& r, const std::vector<std::string>& names) {
  return "Iteration 0: drew a random policy π(0) and computed its feature expectations μ(0) = (" +
         FormatVector(names, r.mu) + "). Its distance to the expert's μ_E is " + Num(r.objective) + ".";
}

std::string AbbeelNgEnd(const IterationRecord& r, const std::vector<std::string>& names, std::string s) {
  if (r.converged) return s + " t ≤ ε, so the learner stops: no policy is planned.";
  return s + " Then the planner found the best policy under w: μ(" + std::to_string(r.iteration) + ") = (" +
         FormatVector(names, r.mu) + "). The best mixture of the policies so far is " + Num(r.Extra("mix_distance")) +
         " from μ_E.";
}

}  // namespace

std::string FormatNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

std::string FormatVector(const std::vector<std::string>& names, const Eigen::VectorXd& v) {
  if (v.size() == 0) return "(none)";
  std::vector<int> order(static_cast<size_t>(v.size()));
  std::iota(order.begin(), order.end(), 0);
  const bool many = v.size() > 6;
  if (many) {
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return std::abs(v[a]) > std::abs(v[b]); });
    order.resize(4);
  }
  std::string s;
  for (int i : order) {
    char buf[96];
    if (i < static_cast<int>(names.size()))
      std::snprintf(buf, sizeof buf, "%s %+.3g", Short(names[static_cast<size_t>(i)]).c_str(), v[i]);
    else
      std::snprintf(buf, sizeof buf, "#%d %+.3g", i, v[i]);
    s += (s.empty() ? "" : ", ") + std::string(buf);
  }
  if (many) s += ", … (" + std::to_string(v.size() - 4) + " more)";
  return s;
}

std::string GenericExplanation(const IterationRecord& r, const std::vector<std::string>& names,
                               const Eigen::VectorXd& mu_expert) {
  const std::string gap = r.mu.size() == mu_expert.size() && r.mu.size() ? Num((mu_expert - r.mu).norm()) : "?";
  return "Iteration " + std::to_string(r.iteration) + ": " + r.objective_name + " = " + Num(r.objective) + ", w = (" +
         FormatVector(names, r.weights) + "), ‖μ_E − μ‖ = " + gap + ".";
}

// Abbeel & Ng 2004, §3.1: the max-margin QP max_{t,‖w‖≤1} t s.t. w·μ_E ≥ w·μ(j) + t
std::string ExplainMaxMargin(const IterationRecord& r, const std::vector<std::string>& names) {
  if (r.iteration == 0) return AbbeelNgStart(r, names);
  return AbbeelNgEnd(r, names,
                     "Solved the max-margin QP: the weights w = (" + FormatVector(names, r.weights) +
                         ") with ‖w‖ ≤ 1 make the expert beat every policy found so far by the largest margin, t = " +
                         Num(r.objective) + ".");
}

// Abbeel & Ng 2004, §3.1, the projection method: μ̄(i−1) = μ̄(i−2) + c (μ(i−1) − μ̄(i−2)), w = μ_E − μ̄
std::string ExplainProjection(const IterationRecord& r, const std::vector<std::string>& names) {
  if (r.iteration == 0) return AbbeelNgStart(r, names);
  const double c = r.Extra("c", -1.0);
  std::string s = c >= 0 ? "Projected μ_E onto the line from μ̄(" + std::to_string(r.iteration - 2) + ") to μ(" +
                               std::to_string(r.iteration - 1) + "): μ̄ moved a fraction c = " + Num(c) + " of the way. "
                         : "Started μ̄ at μ(0). ";
  s += "The new weights point from μ̄ to the expert: w = μ_E − μ̄ = (" + FormatVector(names, r.weights) +
       "), and t = ‖μ_E − μ̄‖ = " + Num(r.objective) + ".";
  return AbbeelNgEnd(r, names, std::move(s));
}

// Syed & Schapire 2007, Algorithm 1 (MWAL): W(i) ← W(i) · β^{G(i)}
std::string ExplainMwal(const IterationRecord& r, const std::vector<std::string>& names) {
  return "Round " + std::to_string(r.iteration) + ": the feature weights w = (" + FormatVector(names, r.weights) +
         ") come from multiplicative updates. The planner found the best policy under w, μ = (" +
         FormatVector(names, r.mu) + "); each feature's weight is then multiplied by β^G (β = " + Num(r.Extra("beta")) +
         "), so features on which the learner already beats the expert count less next round. Worst feature gap of the "
         "average policy: " + Num(r.objective) + ".";
}

// Ratliff et al. 2006, §3.1: loss-augmented plan, subgradient g, step α_t = r/√t
std::string ExplainMmp(const IterationRecord& r, const std::vector<std::string>& names) {
  return "Iteration " + std::to_string(r.iteration) + ": planned with the loss-augmented reward w·φ + l (one unit of "
         "loss for every cell off the demonstrations) under w = (" + FormatVector(names, r.weights) +
         "). The hinge — how much that plan beats the demonstration — is " + Num(r.Extra("hinge")) +
         ". Took a subgradient step of size α = " + Num(r.Extra("alpha")) + " (‖g‖ = " + Num(r.Extra("grad_norm")) +
         ") towards the demonstration's features.";
}

// Ziebart et al. 2008, Algorithm 1 (backward and forward pass); Ziebart et al. 2010 (soft value iteration)
std::string ExplainMaxEnt(const IterationRecord& r, const std::vector<std::string>& names, bool causal) {
  const std::string w = FormatVector(names, r.weights), mu = FormatVector(names, r.mu);
  // the 2008 variant's gradient is in expected path counts; the record's μ (what the plots show) is
  // its policy's discounted, (1−γ)-scaled features, like μ_E (maxent.cpp)
  std::string s = !causal ? "Visitation pass under θ = (" + w + "): the backward pass (partition function) and the "
                            "forward pass (state visitation) give the expected feature counts E[f] along paths; the "
                            "gradient is μ_D − E[f] in those counts, ‖gradient‖ = " + Num(r.objective) +
                            ". Its policy's discounted features (scaled like μ_E, as plotted) are (" + mu + ")."
                          : "Soft value iteration under θ = (" + w + ") gave a soft policy; its discounted visitation "
                            "gives the expected features E[φ] = (" + mu + "). Gradient = μ_E − E[φ], ‖gradient‖ = " +
                            Num(r.objective) + ".";
  if (r.converged) return s + " It is below the tolerance: stop.";
  return s + " Took a step of length " + Num(r.Extra("step")) + " along it.";
}

std::string CaptionMaxMargin(const IterationRecord& r) {
  if (r.iteration == 0) return "random policy π(0) and its μ(0)";
  return "solved the QP for w; new policy π(" + std::to_string(r.iteration) + ")";
}

std::string CaptionProjection(const IterationRecord& r) {
  if (r.iteration == 0) return "random policy π(0) and its μ(0)";
  if (r.Extra("c", -1.0) >= 0) return "μ̄ moved toward μ_E (c = " + Num(r.Extra("c")) + ")";
  return "μ̄ starts at μ(0)";
}

std::string CaptionMwal(const IterationRecord& r) { return "multiplicative weight update (β = " + Num(r.Extra("beta")) + ")"; }

std::string CaptionMmp(const IterationRecord& r) { return "loss-augmented plan, subgradient step α = " + Num(r.Extra("alpha")); }

std::string CaptionMaxEnt(bool causal) {
  return causal ? "soft value iteration, gradient μ_E − E[φ]" : "visitation pass, gradient μ_E − E[φ]";
}

}  // namespace apprentice::learners
