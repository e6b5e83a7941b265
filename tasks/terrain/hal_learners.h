#pragma once
// The terrain's learners as registry entries (engine/learners/registry.h): the three variants of
// hierarchical apprenticeship learning (Kolter, Abbeel & Ng, NIPS 2007), each with its declared
// parameters and its own Teach-mode words. They have no factory: a HAL run is built from the
// terrain's demonstration (body path and footstep labels), which a LearningProblem does not
// carry, so the terrain's session builds it (BuildProblem, HalLearner::Create).

#include <string>

#include "engine/learners/registry.h"
#include "tasks/terrain/hal.h"

namespace apprentice::tasks::terrain {

/// "hal" (body path + footsteps), "hal-footsteps" (C_b = 0), "hal-body" (C_f = 0), in menu order.
learners::LearnerRegistry HalLearners();
/// The variant behind a HalLearners() id (kHierarchical for any other).
HalVariant HalVariantOf(const std::string& id);

}  // namespace apprentice::tasks::terrain
