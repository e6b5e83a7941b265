#pragma once
// Teach mode's words for one iteration of each engine learner (registry.cpp wires them into the
// learners' LearnerInfo): a few plain-language sentences on what the iteration did, and the short
// phrase of the scene's banner. Written in the plots' markup (gui/views/plots.h PlotText): '_' only
// as a subscript ("μ_E"), a combining macron for μ̄. Thread contract: pure functions.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/learners/learner.h"

namespace apprentice::learners {

/// "path +0.12, grass −0.30, …" (the largest |v| first when there are more than six; a name's
/// part after ':' only).
std::string FormatVector(const std::vector<std::string>& names, const Eigen::VectorXd& v);
/// A number as "%.3g" writes it.
std::string FormatNumber(double v);

/// The explanation of a learner that has none of its own: "Iteration 3: margin = 0.1, w = (…),
/// ‖μ_E − μ‖ = 0.2."
std::string GenericExplanation(const IterationRecord& r, const std::vector<std::string>& names,
                               const Eigen::VectorXd& mu_expert);

// Each engine learner's explanation (LearnerInfo::explain) and banner phrase (LearnerInfo::caption).
std::string ExplainMaxMargin(const IterationRecord& r, const std::vector<std::string>& names);
std::string ExplainProjection(const IterationRecord& r, const std::vector<std::string>& names);
std::string ExplainMwal(const IterationRecord& r, const std::vector<std::string>& names);
std::string ExplainMmp(const IterationRecord& r, const std::vector<std::string>& names);
std::string ExplainMaxEnt(const IterationRecord& r, const std::vector<std::string>& names, bool causal);
std::string CaptionMaxMargin(const IterationRecord& r);
std::string CaptionProjection(const IterationRecord& r);
std::string CaptionMwal(const IterationRecord& r);
std::string CaptionMmp(const IterationRecord& r);
std::string CaptionMaxEnt(bool causal);

}  // namespace apprentice::learners
