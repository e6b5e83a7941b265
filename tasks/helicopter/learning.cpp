#include "tasks/helicopter/learning.h"

namespace apprentice::tasks::helicopter {

std::vector<uint64_t> TrainingSeeds() { return {2000, 2001}; }

RecedingController Apprenticeship::Controller(bool true_model, const Vehicle& vehicle) const {
  std::shared_ptr<const StepModel> m = std::make_shared<const LearnedStepModel>(true_model ? TrueDynamics(vehicle) : model);
  return RecedingController(std::move(m), std::make_shared<const IntendedTrajectory>(target), reward, receding, vehicle);
}

Result<Apprenticeship> LearnManoeuvre(const std::vector<Flight>& flights, const Airfield& airfield, const Vehicle& vehicle,
                                      const LearnControl& control) {
  const Error cancelled{"cancelled"};
  auto progress = [&](double f, const char* stage) {
    if (control.progress) control.progress(f, stage);
    return !control.stop.stop_requested();
  };
  std::vector<Flight> demos;
  for (const Flight& f : flights)
    if (f.manoeuvre == airfield.manoeuvre) demos.push_back(f);
  if (demos.size() < 2)
    return Error{"the " + ManoeuvreLabel(airfield.manoeuvre) + " needs at least two of the teacher's flights (" +
                 std::to_string(demos.size()) + " here): add teacher flights or fly it with the keyboard"};
  if (!progress(0.0, "fitting the dynamics")) return cancelled;
  Apprenticeship a;
  a.manoeuvre = airfield.manoeuvre;
  std::vector<Flight> train(flights.begin(), flights.end() - 1);
  Result<DynamicsModel> held = FitDynamics(train);
  if (!held) return held.error();
  a.held_out = EvaluateDynamics(*held, train, {flights.back()});
  Result<DynamicsModel> model = FitDynamics(flights);
  if (!model) return model.error();
  a.model = *model;
  // the shares of the work below, measured on the flip: DTW ≈ 40 %, MWAL ≈ 25 %, the flights ≈ 35 %
  Result<IntendedTrajectory> target = LearnIntendedTrajectory(
      demos, 3, [&](int done, int total) { return progress(0.05 + 0.35 * done / total, "aligning the flights (DTW)"); });
  if (!target) return control.stop.stop_requested() ? cancelled : target.error();
  a.target = std::move(*target);
  a.reward_variance = RewardFromVariance(a.target);
  a.reward_uniform = RewardFromWeights(FeatureMatching{}.initial, TeacherDeviation(demos, a.target), a.target.Size());
  // the feature-matching loop's policy: the full-horizon TV-LQR on the learned model, flown in the
  // simulator in training gusts (16 flights; the receding iLQR would cost ~20 times as much, and
  // the weights are measured with the iLQR in helicopter-compare)
  const int rounds = 8;
  a.matching = MatchFeatures(
      demos, a.target,
      [&](const Reward& r) {
        std::vector<Flight> out;
        Result<TrackingController> c = TrackingController::Solve(a.model, a.target, r, vehicle);
        for (uint64_t seed : TrainingSeeds())
          out.push_back(c ? FlyTarget(a.target, &*c, airfield.gust, seed, vehicle) : FlyTarget(a.target, nullptr, airfield.gust, seed, vehicle));
        return out;
      },
      rounds, [&](int round) { return progress(0.40 + 0.25 * round / rounds, "reward weights (feature matching)"); });
  if (control.stop.stop_requested()) return cancelled;
  a.reward = a.reward_variance;
  // THE controller: the receding-horizon iLQR on the learned model, flown in the true simulator
  const LearnedStepModel learned(a.model), truth(TrueDynamics(vehicle));
  if (!progress(0.65, "flying the iLQR (learned model)")) return cancelled;
  a.flight = FlyReceding(learned, a.target, a.reward, airfield.gust, airfield.test_seed, a.receding, vehicle).flight;
  a.flight.manoeuvre = a.manoeuvre;
  if (!progress(0.80, "flying the iLQR (true model)")) return cancelled;
  a.flight_true_model = FlyReceding(truth, a.target, a.reward, airfield.gust, airfield.test_seed, a.receding, vehicle).flight;
  if (!progress(0.95, "flying the baselines")) return cancelled;
  a.open_loop = FlyTarget(a.target, nullptr, airfield.gust, airfield.test_seed, vehicle);
  Result<TrackingController> tvlqr = TrackingController::Solve(a.model, a.target, a.reward, vehicle);
  if (!tvlqr) return tvlqr.error();
  a.flight_tvlqr = FlyTarget(a.target, &*tvlqr, airfield.gust, airfield.test_seed, vehicle);
  a.error = Tracking(a.flight, a.target);
  a.error_true_model = Tracking(a.flight_true_model, a.target);
  a.error_open_loop = Tracking(a.open_loop, a.target);
  a.error_tvlqr = Tracking(a.flight_tvlqr, a.target);
  double best = 1e300;
  for (size_t k = 0; k < demos.size(); ++k) {
    const AlignedError e = AlignedRms(a.target.states, demos[k].states);
    if (e.position + e.pitch < best) best = e.position + e.pitch, a.best_flight = static_cast<int>(k), a.best_aligned = e;
  }
  a.best_timed = Tracking(demos[static_cast<size_t>(a.best_flight)], a.target);
  a.best_timed.crashed = false;  // a shorter flight than the target's clock is not a crash
  progress(1.0, "done");
  return a;
}

}  // namespace apprentice::tasks::helicopter
