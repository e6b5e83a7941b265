#pragma once
// Behavioural cloning and the DAgger family as stepwise ImitationLearners (docs/imitation.md,
// "Learners"; shared ALGORITHMS.md §8). One Step() is one iteration: roll out episodes with the
// learner's gate (rollout.h), aggregate the samples the gate records into D, retrain the policy
// from scratch on D, and evaluate the new policy by autonomous roll-outs on fixed validation
// seeds. The IterationRecord's objective is that success rate; its extras (in this order) are
//   beta, new_samples |D_i|, dataset_size |D|, rollout_success, success_rate, expert_queries,
//   interventions, novel, risky, person, other, autonomous_fraction, training_loss,
//   validation_loss, then the learner's own thresholds (tau, chi, delta_h, beta_h, beta_r, delta_r).
//
//   bc              Pomerleau 1989 (ALVINN): supervised fit on the demonstrations; one iteration.
//   dagger          Ross, Gordon & Bagnell 2011: π_i = β_iπ* + (1−β_i)π̂_i chosen per step, every
//                   visited state labelled by the expert, the best π̂_i on validation returned.
//   hg-dagger       Kelly et al. 2019: the person gates; only intervention segments join D; doubt
//                   ξ(o) = ‖diag C(o)‖₂ logged at each takeover, τ = mean of its last 25 %.
//   ensemble-dagger Menda et al. 2018: the novice acts only if ‖a_nov − a_exp‖ ≤ τ and doubt ≤ χ;
//                   every visited state labelled by the expert (a DAgger with a safety gate).
//   safe-dagger     Zhang & Cho 2016: a safety classifier trained on 1[‖π(o) − π*(o)‖² > τ]
//                   decides when the expert is queried; only queried states join D.
//   thrifty-dagger  Hoque et al. 2021: novelty and Q_risk gates (gating.h, q_risk.h); only
//                   intervention steps join D; thresholds from the target rate α.
//
// When D is empty at the first iteration (no demonstrations), the first `episodes` episodes are
// driven by the expert and recorded as demonstrations. Gated learners need an ensemble: a
// PolicySpec with fewer than 2 members gets 5 (ThriftyDAgger's count).
//
// Thread contract: learner.h's (Live, LatestDataset, LearnedPolicy from any thread).

#include <memory>
#include <string>

#include "engine/imitation/learner.h"
#include "engine/result.h"

namespace apprentice::imitation {

enum class Variant { kBc, kDagger, kHgDagger, kEnsembleDagger, kSafeDagger, kThriftyDagger };

/// "bc", "dagger", "hg-dagger", "ensemble-dagger", "safe-dagger", "thrifty-dagger".
const char* VariantId(Variant v);

struct ImitationOptions {
  int iterations = 10;          ///< Step budget (bc: always 1)
  int episodes = 5;             ///< roll-out episodes per iteration
  int steps = 0;                ///< > 0: stop collecting once this many steps were taken
  int eval_episodes = 5;        ///< autonomous validation roll-outs after each retrain
  double validation_fraction = 0.1;  ///< of D held out for the fit's validation loss
  // dagger
  bool beta_exponential = false;  ///< β_i = p^{i−1} (true) or I(i = 1) (false)
  double beta_p = 0.5;
  // ensemble-dagger and safe-dagger (τ), ensemble-dagger (χ)
  double tau = 0.5;
  double chi = 0.1;
  std::string classifier = "linear-softmax";  ///< safe-dagger's safety classifier kind
  // thrifty-dagger
  double target_rate = 0.01;  ///< α
  double gamma = 0.9999;
  int q_steps = 2000;
  bool q_learning = true;     ///< false: the novelty gate only
};

/// Builds a learner of `variant`, taking over `problem` (moved from). Fails with a message when
/// the problem lacks what the variant needs (an expert for dagger / ensemble / safe / thrifty
/// unless a person answers, a person for hg-dagger, demonstrations or an expert for all).
Result<std::unique_ptr<ImitationLearner>> MakeImitationLearner(Variant variant, const ImitationOptions& options,
                                                               ImitationProblem&& problem);

}  // namespace apprentice::imitation
