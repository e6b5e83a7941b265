// The fleet runner (engine/imitation/fleet.h) on the compounding-error chain: a hand-derived
// request/serve/hand-back timeline (idle and human time to the tick), the queue's order and
// first-come-first-served, lockstep determinism for a seed, the memory game's rules, the
// simulated person playing it, and the session file's round trip.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "engine/imitation/fleet.h"
#include "engine/imitation/fleet_person.h"
#include "engine/imitation/fleet_worker.h"
#include "engine/imitation/memory_game.h"
#include "engine/imitation/toy_chain.h"

namespace apprentice::imitation {
namespace {

// Asks for help ("novel") when robot r reaches step ask_at[r] of an episode; hands back after
// `hold` person-driven steps.
class ScriptedGate final : public FleetGate {
 public:
  ScriptedGate(std::map<int, int> ask_at, int hold) : ask_at_(std::move(ask_at)), hold_(hold) {}
  void Reset(int robot) override { steps_[robot] = 0, served_[robot] = 0; }
  Reason Check(int robot, const Eigen::VectorXd&, const Action&) override {
    const int step = steps_[robot]++;
    auto it = ask_at_.find(robot);
    return it != ask_at_.end() && it->second == step ? Reason::kNovel : Reason::kNone;
  }
  bool HandBack(int robot, const Eigen::VectorXd&, const Action&, const Action&) override {
    ++steps_[robot];
    return ++served_[robot] >= hold_;
  }

 private:
  std::map<int, int> ask_at_;
  int hold_;
  std::map<int, int> steps_, served_;
};

SimulatedPersonOptions QuickPerson(double reaction_seconds) {
  SimulatedPersonOptions p;
  p.reaction_seconds = reaction_seconds;
  p.noise = 0.0;
  p.flip_seconds = 0.1;
  return p;
}

FleetOptions ChainFleet(int robots, int ticks) {
  FleetOptions o;
  o.robots = robots;
  o.steps_per_second = 10;
  o.minutes = ticks / 600.0;
  o.policy.kind = "knn";
  o.policy.k = 1;
  o.policy.members = 2;
  o.demonstration_episodes = 1;
  o.q_learning = false;
  o.evaluation_episodes = 1;
  return o;
}

std::unique_ptr<FleetRunner> MakeRunner(const FleetOptions& o, FleetPerson* person, std::unique_ptr<FleetGate> gate,
                                        double epsilon = 0.0) {
  ChainEnvironment env(20, epsilon);
  Result<std::unique_ptr<FleetRunner>> r = FleetRunner::Make(env, std::make_unique<ChainExpert>(), person, o, std::move(gate));
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? std::move(*r) : nullptr;
}

// One robot, a 20-step chain without errors, a request at step 5, a person 2 ticks slow who is
// handed back after 3 steps. Per episode: ticks 0–4 the robot drives (steps 0–4); tick 5 it asks
// (idle); the person sees the queue at tick 6 and reacts during ticks 6 and 7 (idle); ticks 8–10
// the person drives steps 5–7 and the third hands back; ticks 11–22 the robot drives steps 8–19.
// So 23 ticks an episode, 3 of them idle and 3 the person's: two episodes in 46 ticks.
TEST(FleetRunner, IdleAndHumanTimeOfAScriptedRequest) {
  SimulatedPerson person(std::make_unique<ChainExpert>(), QuickPerson(0.2));
  auto runner = MakeRunner(ChainFleet(1, 46), &person, std::make_unique<ScriptedGate>(std::map<int, int>{{0, 5}}, 3));
  ASSERT_TRUE(runner);
  std::vector<RobotMode> modes;
  while (!runner->Done()) {
    ASSERT_TRUE(runner->Tick().ok());
    modes.push_back(runner->View().robots[0].mode);
  }
  ASSERT_EQ(modes.size(), 46u);
  EXPECT_EQ(modes[4], RobotMode::kAuto);
  EXPECT_EQ(modes[5], RobotMode::kWaiting);
  EXPECT_EQ(modes[7], RobotMode::kWaiting);
  EXPECT_EQ(modes[8], RobotMode::kHuman);
  EXPECT_EQ(modes[9], RobotMode::kHuman);
  EXPECT_EQ(modes[10], RobotMode::kAuto);  // handed back after its third person step
  const FleetMetrics m = runner->Metrics();
  EXPECT_EQ(m.episodes, 2);
  EXPECT_EQ(m.successes, 2);
  EXPECT_EQ(m.requests, 2);
  EXPECT_EQ(m.interventions, 2);
  EXPECT_EQ(m.interventions_novel, 2);
  EXPECT_NEAR(m.idle_seconds, 0.6, 1e-12);
  EXPECT_NEAR(m.human_seconds, 0.6, 1e-12);
  EXPECT_NEAR(m.human_seconds_novel, 0.6, 1e-12);
  EXPECT_EQ(m.autonomous_episodes, 0);
  EXPECT_NEAR(m.throughput, 2 / (1 * 46 / 600.0), 1e-9);
  EXPECT_EQ(m.dataset_size, 20 + 6);  // the demonstration's 20 steps and 3 person steps per episode
  EXPECT_EQ(m.fits.size(), 3u);       // the first fit and one after each episode with new samples
  int person_samples = 0;
  for (const Sample& s : runner->dataset().samples) person_samples += s.actor == Actor::kPerson && s.reason == Reason::kNovel;
  EXPECT_EQ(person_samples, 6);
}

// Robot 2 asks at step 3, robot 0 at step 5, robot 1 never; the person takes 3 ticks to react.
// Tick 3 robot 2 asks; the person reacts in ticks 4–6 (robot 0 asks at tick 5: the queue is
// [2, 0]) and drives robot 2 in ticks 7–10; then reacts in ticks 11–13 and takes robot 0 at 14.
// Idle: robot 2 ticks 3–6 (4), robot 0 ticks 5–13 (9).
TEST(FleetRunner, QueueIsFirstComeFirstServed) {
  SimulatedPerson person(std::make_unique<ChainExpert>(), QuickPerson(0.3));
  auto runner =
      MakeRunner(ChainFleet(3, 40), &person, std::make_unique<ScriptedGate>(std::map<int, int>{{2, 3}, {0, 5}}, 4));
  ASSERT_TRUE(runner);
  std::vector<int> served;
  std::vector<int> taken_at;
  bool saw_both_queued = false;
  for (int t = 0; t < 20; ++t) {
    ASSERT_TRUE(runner->Tick().ok());
    const FleetView v = runner->View();
    if (v.queue == std::vector<int>{2, 0}) saw_both_queued = true;
    if (v.controlled >= 0 && (served.empty() || served.back() != v.controlled))
      served.push_back(v.controlled), taken_at.push_back(t);
  }
  EXPECT_TRUE(saw_both_queued);
  EXPECT_EQ(served, (std::vector<int>{2, 0}));
  EXPECT_EQ(taken_at, (std::vector<int>{7, 14}));
  const FleetMetrics m = runner->Metrics();
  EXPECT_NEAR(m.idle_seconds, (4 + 9) / 10.0, 1e-12);
  EXPECT_EQ(m.interventions, 2);
  EXPECT_EQ(m.requests, 2);
}

TEST(FleetRunner, LockstepIsDeterministicForASeed) {
  const auto trace = [](uint64_t seed) {
    SimulatedPersonOptions po;
    po.seed = seed;
    SimulatedPerson person(std::make_unique<ChainExpert>(), po);
    FleetOptions o = ChainFleet(3, 300);
    o.seed = seed;
    auto runner = MakeRunner(o, &person, nullptr, 0.05);  // ThriftyDAgger's own gate
    std::vector<uint64_t> digests;
    while (runner && !runner->Done()) {
      EXPECT_TRUE(runner->Tick().ok());
      digests.push_back(runner->Digest());
    }
    return std::make_pair(digests, runner ? FleetMetricsJson(runner->Metrics()).dump() : std::string());
  };
  const auto a = trace(3), b = trace(3), c = trace(4);
  EXPECT_EQ(a.first.size(), 300u);
  EXPECT_EQ(a.first, b.first);
  EXPECT_EQ(a.second, b.second);
  EXPECT_NE(a.first, c.first);
}

// The workbench's path: the same runner ticked on a FleetWorker thread, by exact ticks in two
// requests, ends in the same state and the same metrics as the synchronous loop for the seed.
TEST(FleetWorker, GivesTheSynchronousSessionForASeed) {
  const auto make = [](SimulatedPerson* person) {
    FleetOptions o = ChainFleet(3, 300);
    o.seed = 5;
    return MakeRunner(o, person, nullptr, 0.05);
  };
  SimulatedPersonOptions po;
  po.seed = 5;
  SimulatedPerson sync_person(std::make_unique<ChainExpert>(), po);
  auto sync = make(&sync_person);
  ASSERT_TRUE(sync);
  ASSERT_TRUE(sync->Run().ok());

  SimulatedPerson worker_person(std::make_unique<ChainExpert>(), po);
  auto runner = make(&worker_person);
  ASSERT_TRUE(runner);
  FleetWorker worker(std::move(runner));
  EXPECT_EQ(worker.Latest()->view.tick, 0);
  worker.RunTicks(120);
  ASSERT_TRUE(worker.WaitIdle(std::chrono::seconds(60)));
  EXPECT_EQ(worker.Latest()->view.tick, 120);
  EXPECT_FALSE(worker.Latest()->done);
  EXPECT_EQ(worker.Latest()->robots.size(), 3u);
  worker.RunTicks(1000);  // more than are left: the worker stops at the session's end
  ASSERT_TRUE(worker.WaitIdle(std::chrono::seconds(60)));
  const std::shared_ptr<const FleetSnapshot> end = worker.Latest();
  EXPECT_TRUE(end->done);
  EXPECT_TRUE(end->error.empty());
  EXPECT_EQ(end->view.tick, 300);
  EXPECT_EQ(end->digest, sync->Digest());
  EXPECT_EQ(FleetMetricsJson(end->metrics).dump(), FleetMetricsJson(sync->Metrics()).dump());
}

TEST(FleetRunner, RejectsBadOptions) {
  SimulatedPerson person(std::make_unique<ChainExpert>(), {});
  ChainEnvironment env(20, 0.0);
  FleetOptions o = ChainFleet(9, 10);
  Result<std::unique_ptr<FleetRunner>> r = FleetRunner::Make(env, std::make_unique<ChainExpert>(), &person, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("robots must be 1 to 8"), std::string::npos);
  o.robots = 2, o.minutes = 0;
  r = FleetRunner::Make(env, std::make_unique<ChainExpert>(), &person, o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("minutes"), std::string::npos);
  EXPECT_FALSE(ParseCondition("both").ok());
  EXPECT_EQ(*ParseCondition("human-gated"), FleetCondition::kHumanGated);
}

TEST(MemoryGame, RulesOfAMove) {
  MemoryGame g(3, 7);
  ASSERT_EQ(g.cards(), 6);
  std::map<int, std::vector<int>> where;
  for (int i = 0; i < 6; ++i) where[g.value(i)].push_back(i);
  ASSERT_EQ(where.size(), 3u);
  for (const auto& [v, cards] : where) EXPECT_EQ(cards.size(), 2u) << v;
  // a mismatch stays up until the next turn, then turns back
  const int a = where[0][0], b = where[1][0];
  EXPECT_EQ(g.Turn(a), MemoryGame::Flip::kFirst);
  EXPECT_EQ(g.Turn(a), MemoryGame::Flip::kRefused);  // already face up
  EXPECT_EQ(g.Turn(b), MemoryGame::Flip::kMismatch);
  EXPECT_TRUE(g.face_up(a) && g.face_up(b));
  EXPECT_EQ(g.Turn(where[0][1]), MemoryGame::Flip::kFirst);
  EXPECT_FALSE(g.face_up(a) || g.face_up(b));
  EXPECT_EQ(g.Turn(a), MemoryGame::Flip::kMatch);
  EXPECT_TRUE(g.out(a));
  EXPECT_EQ(g.Turn(a), MemoryGame::Flip::kRefused);  // out
  EXPECT_EQ(g.pairs_found(), 1);
  EXPECT_EQ(g.moves(), 2);
  EXPECT_EQ(g.Turn(-1), MemoryGame::Flip::kRefused);
  // clearing the board deals the next one
  EXPECT_EQ(g.Turn(where[1][0]), MemoryGame::Flip::kFirst);
  EXPECT_EQ(g.Turn(where[1][1]), MemoryGame::Flip::kMatch);
  EXPECT_EQ(g.Turn(where[2][0]), MemoryGame::Flip::kFirst);
  EXPECT_EQ(g.Turn(where[2][1]), MemoryGame::Flip::kMatch);
  EXPECT_EQ(g.boards(), 1);
  EXPECT_EQ(g.pairs_found(), 3);
  for (int i = 0; i < 6; ++i) EXPECT_FALSE(g.out(i));
  // the same seed deals the same boards
  MemoryGame h(3, 7);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(h.value(i), MemoryGame(3, 7).value(i));
}

// With perfect memory a player needs at most 2P − 1 moves... here: more free time finds more pairs,
// and a person who never forgets finds at least as many as one who forgets everything.
TEST(SimulatedPerson, PlaysTheSideTaskWhenFree) {
  const auto pairs_after = [](int ticks, double forget) {
    SimulatedPersonOptions o = QuickPerson(0.0);
    o.forget = forget;
    SimulatedPerson p(std::make_unique<ChainExpert>(), o);
    FleetView v;
    v.condition = FleetCondition::kRobotGated;
    v.robots.resize(1);
    for (int t = 0; t < ticks; ++t) {
      EXPECT_EQ(p.Control(v), -1);
      p.AfterTick(v);
    }
    return p.SidePairs();
  };
  const int full = pairs_after(400, 0.0);
  EXPECT_GT(full, pairs_after(100, 0.0));
  // 400 flips = 200 moves; a perfect-memory player clears an 8-pair board in at most 15 moves
  // (each unseen card is turned once, every pair known is taken at once), so ≥ 13 boards' worth
  EXPECT_GE(full, 8 * (200 / 16));
}

TEST(FleetMetrics, SessionFileRoundTrip) {
  SimulatedPerson person(std::make_unique<ChainExpert>(), QuickPerson(0.2));
  auto runner = MakeRunner(ChainFleet(1, 46), &person, std::make_unique<ScriptedGate>(std::map<int, int>{{0, 5}}, 3));
  ASSERT_TRUE(runner && runner->Run().ok());
  FleetMetrics m = runner->Metrics();
  m.task = "chain";
  const std::string path = (std::filesystem::temp_directory_path() / "apprentice_fleet_session_test.json").string();
  ASSERT_TRUE(SaveFleetSession(m, path).ok());
  Result<FleetMetrics> back = LoadFleetSession(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(FleetMetricsJson(*back).dump(), FleetMetricsJson(m).dump());
  const std::string csv = FleetCsv({m});
  EXPECT_NE(csv.find("\nchain,robot-gated,1,"), std::string::npos);
  std::filesystem::remove(path);
  Result<FleetMetrics> missing = LoadFleetSession(path);
  EXPECT_FALSE(missing.ok());
}

}  // namespace
}  // namespace apprentice::imitation
