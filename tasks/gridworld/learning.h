#pragma once
// The gridworld's side of learning: what it offers the learners (Capabilities), the run it builds
// from a document (μ_E of its demonstrations, a TabularPlanner over its MDP) and the learned path
// a run's behaviour takes from the world's start. No ImGui, no GL; UI thread only.

#include <memory>
#include <string>

#include "engine/learners/registry.h"
#include "engine/learners/run.h"
#include "engine/mdp.h"
#include "engine/result.h"
#include "tasks/gridworld/gridworld_editor.h"

namespace apprentice::tasks::gridworld {

/// Whether rewards w ≥ 0 over `world`'s features mean something, as MWAL assumes (Syed & Schapire
/// 2007: the expert is matched from above on every feature): its true weights, where the world
/// has them, are all ≥ 0 (the Abbeel & Ng worlds); without true weights, only macro-cell
/// indicators (no terrain features: a terrain such as rocks is a cost, more of it is worse).
bool FeaturesMoreIsBetter(const GridWorld& world);

/// What the gridworld offers: its TabularMdp, loss-augmented planning (TabularPlanner::MmpLoss),
/// and features where more is better only where FeaturesMoreIsBetter(world) holds (else no MWAL).
learners::Capabilities GridworldCapabilities(const GridWorld& world);

/// Builds a run of learner `id` with `params` from a gridworld document: μ_E from its
/// demonstrations (discounted, scaled by 1−γ), a TabularPlanner over `mdp`. Fails with a message
/// a teacher can act on when there are no demonstrations, a demonstration is empty, the world has
/// no MDP or a parameter is bad. The learner is not started.
Result<std::unique_ptr<learners::LearnerRun>> BuildGridworldRun(const Document& doc,
                                                                std::shared_ptr<const engine::TabularMdp> mdp,
                                                                const std::string& id,
                                                                const learners::ParamValues& params,
                                                                uint64_t document_version);

/// The path of `learned`'s behaviour from DefaultStart(world) (at most 2·(width+height) cells, as
/// the report's greedy path). A mixture (drawn once at t = 0) is represented by one of its
/// policies: the closest single policy to μ_E (Abbeel & Ng's alternative) when the learner names
/// one, else the one with the largest λ; a stochastic policy follows its most likely action.
/// O(states) work; empty when there is no policy or its size does not match the world.
learners::LearnedPath ComputeLearnedPath(const GridWorld& world, const learners::LearnedResult& learned);
/// The path of one policy (its most likely action where it is stochastic) from the world's start;
/// `label` names it in the legend. Empty when the policy is null or does not match the world.
learners::LearnedPath PolicyPath(const GridWorld& world, const engine::Policy* policy, int index, std::string label);

/// The gridworld a run of the gridworld was built from (its task data), or null.
inline std::shared_ptr<const GridWorld> GridworldOf(const learners::LearnerRun& run) {
  return learners::TaskData<const GridWorld>(run);
}

}  // namespace apprentice::tasks::gridworld
