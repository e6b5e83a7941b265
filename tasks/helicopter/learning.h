#pragma once
// The apprenticeship loop of the lecture for one manoeuvre (docs/helicopter.md): the teacher's
// flights → the dynamics model (model.h) → the intended trajectory and the reward (align.h,
// control.h) → the time-varying LQR → its flight in the true simulator, beside the open-loop
// replay of the mean controls, the controller on the true model, and the best demonstration.

#include <memory>
#include <string>
#include <vector>

#include "engine/result.h"
#include "tasks/helicopter/control.h"
#include "tasks/helicopter/feature_matching.h"

namespace apprentice::tasks::helicopter {

struct Apprenticeship {
  std::string manoeuvre;
  DynamicsModel model;             ///< fitted on every flight given
  DynamicsError held_out;          ///< a model fitted without the last flight, on the last flight
  IntendedTrajectory target;
  Reward reward;                   ///< the default reward (see RewardChoice)
  Reward reward_variance;          ///< inverse-variance weights (control.h)
  Reward reward_uniform;           ///< uniform feature weights (feature_matching.h)
  FeatureMatching matching;        ///< the weights learned by MWAL (feature_matching.h)
  std::shared_ptr<const TrackingController> controller, controller_true_model;
  Flight flight, flight_true_model, open_loop;  ///< in the true simulator, the airfield's test gusts
  TrackingError error, error_true_model, error_open_loop;
  int best_flight = 0;             ///< the teacher's flight closest to the target (DTW-aligned)
  AlignedError best_aligned;       ///< its DTW-aligned error against the target
  TrackingError best_timed;        ///< its time-indexed error (as the controller's is measured)
};

/// The gust seeds of the flights feature matching flies in training (never the test seed).
std::vector<uint64_t> TrainingSeeds();

/// Runs the loop on `flights` (those of `airfield.manoeuvre` are the demonstrations; every flight
/// trains the dynamics). Fails with a message a teacher can act on (too few flights).
Result<Apprenticeship> LearnManoeuvre(const std::vector<Flight>& flights, const Airfield& airfield, const Vehicle& vehicle = {});

}  // namespace apprentice::tasks::helicopter
