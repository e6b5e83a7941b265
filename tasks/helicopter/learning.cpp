#include "tasks/helicopter/learning.h"

namespace apprentice::tasks::helicopter {

std::vector<uint64_t> TrainingSeeds() { return {2000, 2001}; }

Result<Apprenticeship> LearnManoeuvre(const std::vector<Flight>& flights, const Airfield& airfield, const Vehicle& vehicle) {
  std::vector<Flight> demos;
  for (const Flight& f : flights)
    if (f.manoeuvre == airfield.manoeuvre) demos.push_back(f);
  if (demos.size() < 2)
    return Error{"the " + ManoeuvreLabel(airfield.manoeuvre) + " needs at least two of the teacher's flights (" +
                 std::to_string(demos.size()) + " here): add teacher flights or fly it with the keyboard"};
  Apprenticeship a;
  a.manoeuvre = airfield.manoeuvre;
  std::vector<Flight> train(flights.begin(), flights.end() - 1);
  Result<DynamicsModel> held = FitDynamics(train);
  if (!held) return held.error();
  a.held_out = EvaluateDynamics(*held, train, {flights.back()});
  Result<DynamicsModel> model = FitDynamics(flights);
  if (!model) return model.error();
  a.model = *model;
  Result<IntendedTrajectory> target = LearnIntendedTrajectory(demos);
  if (!target) return target.error();
  a.target = std::move(*target);
  a.reward_variance = RewardFromVariance(a.target);
  a.reward_uniform = RewardFromWeights(FeatureMatching{}.initial, TeacherDeviation(demos, a.target), a.target.Size());
  // the feature-matching loop's policy: the TV-LQR on the learned model, flown in the simulator
  // in training gusts
  a.matching = MatchFeatures(demos, a.target, [&](const Reward& r) {
    std::vector<Flight> out;
    Result<TrackingController> c = TrackingController::Solve(a.model, a.target, r, vehicle);
    for (uint64_t seed : TrainingSeeds())
      out.push_back(c ? FlyTarget(a.target, &*c, airfield.gust, seed, vehicle) : FlyTarget(a.target, nullptr, airfield.gust, seed, vehicle));
    return out;
  });
  a.reward = a.reward_variance;
  Result<TrackingController> c = TrackingController::Solve(a.model, a.target, a.reward, vehicle);
  if (!c) return c.error();
  a.controller = std::make_shared<const TrackingController>(std::move(*c));
  Result<TrackingController> ct = TrackingController::Solve(TrueDynamics(vehicle), a.target, a.reward, vehicle);
  if (!ct) return ct.error();
  a.controller_true_model = std::make_shared<const TrackingController>(std::move(*ct));
  a.flight = FlyTarget(a.target, a.controller.get(), airfield.gust, airfield.test_seed, vehicle);
  a.flight.manoeuvre = a.manoeuvre;
  a.flight_true_model = FlyTarget(a.target, a.controller_true_model.get(), airfield.gust, airfield.test_seed, vehicle);
  a.open_loop = FlyTarget(a.target, nullptr, airfield.gust, airfield.test_seed, vehicle);
  a.error = Tracking(a.flight, a.target);
  a.error_true_model = Tracking(a.flight_true_model, a.target);
  a.error_open_loop = Tracking(a.open_loop, a.target);
  double best = 1e300;
  for (size_t k = 0; k < demos.size(); ++k) {
    const AlignedError e = AlignedRms(a.target.states, demos[k].states);
    if (e.position + e.pitch < best) best = e.position + e.pitch, a.best_flight = static_cast<int>(k), a.best_aligned = e;
  }
  a.best_timed = Tracking(demos[static_cast<size_t>(a.best_flight)], a.target);
  a.best_timed.crashed = false;  // a shorter flight than the target's clock is not a crash
  return a;
}

}  // namespace apprentice::tasks::helicopter
