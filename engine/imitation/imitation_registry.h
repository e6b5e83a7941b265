#pragma once
// The imitation learners as registry entries (engine/learners/registry.h): bc, dagger, hg-dagger,
// ensemble-dagger, safe-dagger and thrifty-dagger, each with its parameters, requirements
// {environment, no_planner}, a factory that takes over LearningProblem::imitation, and its
// Teach-mode words. DefaultRegistry() calls RegisterImitationLearners after the inverse-RL ones.

#include "engine/imitation/dagger_family.h"
#include "engine/learners/registry.h"

namespace apprentice::imitation {

/// Adds the six imitation learners to `registry` (in the order above).
void RegisterImitationLearners(learners::LearnerRegistry& registry);

/// The options a registry entry's values give (every value present, as MakeLearner passes them).
ImitationOptions OptionsFromParams(Variant variant, const learners::ParamValues& values);

/// Teach mode's sentences and banner phrase for one iteration of `variant`.
std::string ExplainImitation(Variant variant, const learners::IterationRecord& r);
std::string CaptionImitation(Variant variant, const learners::IterationRecord& r);

}  // namespace apprentice::imitation
