#pragma once
// The apprenticeship loop of the lecture for one manoeuvre (docs/helicopter.md): the teacher's
// flights → the dynamics model (model.h) → the intended trajectory and the reward (align.h,
// control.h) → the receding-horizon iLQR on the learned model and reward (ilqr.h) → its flight in
// the true simulator, beside the same controller on the true model, the open-loop replay of the
// mean controls, the full-horizon TV-LQR (control.h, a baseline) and the best demonstration.

#include <functional>
#include <memory>
#include <stop_token>
#include <string>
#include <vector>

#include "engine/result.h"
#include "tasks/helicopter/control.h"
#include "tasks/helicopter/feature_matching.h"
#include "tasks/helicopter/ilqr.h"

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
  RecedingOptions receding;        ///< the controller's horizon and re-plan interval
  /// In the true simulator with the airfield's test gusts: the receding iLQR on the learned model
  /// (THE controller), on the true model, the open-loop mean controls, the TV-LQR on the learned model.
  Flight flight, flight_true_model, open_loop, flight_tvlqr;
  TrackingError error, error_true_model, error_open_loop, error_tvlqr;
  int best_flight = 0;             ///< the teacher's flight closest to the target (DTW-aligned)
  AlignedError best_aligned;       ///< its DTW-aligned error against the target
  TrackingError best_timed;        ///< its time-indexed error (as the controller's is measured)
  /// A fresh receding-horizon iLQR controller of `reward` on the learned model (or the true one).
  RecedingController Controller(bool true_model = false, const Vehicle& vehicle = {}) const;
};

/// The gust seeds of the flights feature matching flies in training (never the test seed).
std::vector<uint64_t> TrainingSeeds();

/// How a caller on another thread follows and stops the loop (the workbench's worker).
struct LearnControl {
  std::stop_token stop;  ///< when stopped, LearnManoeuvre returns the error "cancelled" soon
  /// Called on the learning thread: the fraction done (0–1) and the stage's name.
  std::function<void(double fraction, const char* stage)> progress;
};

/// Runs the loop on `flights` (those of `airfield.manoeuvre` are the demonstrations; every flight
/// trains the dynamics). Fails with a message a teacher can act on (too few flights).
Result<Apprenticeship> LearnManoeuvre(const std::vector<Flight>& flights, const Airfield& airfield, const Vehicle& vehicle = {},
                                      const LearnControl& control = {});

}  // namespace apprentice::tasks::helicopter
