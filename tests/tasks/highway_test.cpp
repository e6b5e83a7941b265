// The highway (tasks/highway): the simulator's conventions, the features against an independent
// reading of the bin edges, the MDP's exactness on the simulator's states, the scripted styles,
// the files and the keyboard path.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>

#include "tasks/highway/drivers.h"
#include "tasks/highway/environment.h"
#include "tasks/highway/mdp.h"
#include "tasks/highway/road.h"
#include "tasks/highway/session.h"

namespace apprentice::tasks::highway {
namespace {

TEST(HighwaySim, IsDeterministicForASeedAndDiffersAcrossSeeds) {
  const TrafficSettings t;
  Simulator a(t, 5), b(t, 5), c(t, 6);
  for (int i = 0; i < 500; ++i) a.Step(i / 40 % 5), b.Step(i / 40 % 5), c.Step(i / 40 % 5);
  EXPECT_EQ(a.Digest(), b.Digest());
  EXPECT_NE(a.Digest(), c.Digest());
}

TEST(HighwaySim, EgoAt25MetresPerSecondTrafficSlowerAndLaneChangesTakeFourSteps) {
  const TrafficSettings t;
  Simulator sim(t, 3);
  EXPECT_EQ(sim.lane(), 2);
  for (int l = 1; l <= 3; ++l) {
    EXPECT_GE(sim.lane_speed(l), t.speed_lo[l - 1]);
    EXPECT_LE(sim.lane_speed(l), t.speed_hi[l - 1]);
  }
  sim.Step(3);
  EXPECT_DOUBLE_EQ(sim.ego_x(), 2.5);  // 25 m/s × 0.1 s
  sim.Step(3);                          // p 8 → 10: the centre crosses into the right lane
  EXPECT_EQ(sim.lane(), 3);
  sim.Step(3), sim.Step(3);
  EXPECT_EQ(sim.lateral(), 12);
  EXPECT_NEAR(sim.ego_y(), 3.5 * kLaneWidth, 1e-12);
  for (int i = 0; i < 20; ++i) sim.Step(4);
  EXPECT_EQ(sim.lane(), 4);  // off-road right
  EXPECT_EQ(sim.lateral(), 16);
}

TEST(HighwaySim, AtMostOneCarOfALaneInTheWindowAndCollisionsCountDistinctCars) {
  const TrafficSettings t;
  Simulator sim(t, 11);
  int overlapping_steps = 0;
  for (int i = 0; i < 3000; ++i) {
    int in_window[3] = {0, 0, 0};
    for (const Car& c : sim.cars())
      if (CellOfDistance(sim.Distance(c)) != kNoCar) ++in_window[c.lane - 1];
    for (int n : in_window) ASSERT_LE(n, 1);
    overlapping_steps += sim.colliding();
    sim.Step(2);
  }
  // every middle-lane car is overlapped for 2 car lengths of relative travel, several steps each
  EXPECT_GT(sim.collisions(), 10);
  EXPECT_GT(overlapping_steps, 3 * sim.collisions());
}

TEST(HighwayFeatures, BinsFollowTheDocumentedEdges) {
  // an independent reading of docs/highway.md: bin 0 while the cars overlap (|d| < 1 car length),
  // ahead k ≤ d < k+1 for k = 1, 2, behind k−1 ≤ d < k for k = −1 … −7, none elsewhere
  const struct {
    double d;
    int bin;
  } cases[] = {{0.0, 0},   {0.99, 0},  {-1.0, 0},  {1.0, 1},   {1.99, 1},  {2.0, 2},  {2.99, 2},
               {3.0, kNoCar}, {-1.01, -1}, {-2.0, -1}, {-2.01, -2}, {-7.5, -7}, {-8.0, -7}, {-8.01, kNoCar}};
  for (const auto& c : cases) {
    EXPECT_EQ(BinOfDistance(c.d), c.bin) << "d = " << c.d;
    EXPECT_EQ(BinOfCell(CellOfDistance(c.d)), c.bin) << "d = " << c.d;
  }
  EXPECT_EQ(FeatureNames().size(), 15u);
  EXPECT_EQ(FeatureNames()[kCollisionFeature], "collision");
}

TEST(HighwayFeatures, TheDiscretisedStateHasExactlyTheSimulatorsFeatures) {
  const TrafficSettings t;
  Simulator sim(t, 21);
  for (int i = 0; i < 2000; ++i) {
    // φ from the continuous state directly
    Eigen::VectorXd phi = Eigen::VectorXd::Zero(kNumFeatures);
    phi[sim.lane()] = 1.0;
    double nearest = 1e9;
    for (const Car& c : sim.cars())
      if (c.lane == sim.lane() && std::abs(sim.Distance(c)) < std::abs(nearest)) nearest = sim.Distance(c);
    if (const int bin = BinOfDistance(nearest); bin != kNoCar) phi[DistanceFeature(bin)] = 1.0;
    const DiscreteState s = sim.Discretise();
    ASSERT_EQ(Features(s), phi) << "step " << i;
    ASSERT_EQ(StateOf(StateIndex(s)), s);
    sim.Step((i / 13) % 5);
  }
}

TEST(HighwayMdp, RowsSumToOneAndTheChainMatchesTheMeanSpeeds) {
  const TrafficSettings t;
  Result<engine::TabularMdp> mdp = BuildHighwayMdp(t);
  ASSERT_TRUE(mdp) << mdp.error().message;
  EXPECT_EQ(mdp->num_states(), kNumStates);
  EXPECT_EQ(mdp->num_states(), 17 * 12 * 12 * 12);
  EXPECT_EQ(mdp->initial.sum(), 1.0);
  // right lane: mean speed 13.5 m/s, closing 11.5 m/s → 0.23 car lengths per step
  EXPECT_NEAR(ChainOf(t).move[2], 11.5 * 0.1 / 5.0, 1e-12);
  EXPECT_NEAR(ChainOf(t).arrive[2], 0.1 * 11.5 / (165.0 - 55.0), 1e-12);
  // the features of every state are its lane and its distance bin
  for (int s : {0, 1000, 20000, kNumStates - 1}) {
    Eigen::VectorXd row = mdp->state_features.row(s).transpose();
    EXPECT_EQ(row, Features(StateOf(s)));
  }
}

TEST(HighwayStyles, EachStyleDrivesAsItsDefinitionSays) {
  const Road road;
  std::map<std::string, DrivenDemonstration> driven;
  std::map<std::string, Eigen::VectorXd> mu;
  for (const std::string& style : StyleNames()) {
    Result<Demonstration> d = RecordStyle(style, road);
    ASSERT_TRUE(d);
    EXPECT_EQ(d->actions.size(), 1200u);
    driven[style] = Drive(*d);
    mu[style] = EmpiricalMu({*d});
  }
  EXPECT_EQ(driven["nice"].collisions, 0);
  EXPECT_EQ(driven["right-lane-nice"].collisions, 0);
  EXPECT_GT(driven["nasty"].collisions, driven["middle-lane"].collisions);
  EXPECT_GT(driven["right-lane-nasty"].collisions, 0);
  // the paper's 1.0000: (1−γ) Σ_{t<1200} γ^t = 1 − γ^1200 (the 2-minute demonstration's tail is missing)
  EXPECT_NEAR(mu["middle-lane"][2], 1.0 - std::pow(kGamma, 1200), 1e-12);
  EXPECT_GT(mu["nice"][3], 0.5);                 // mostly the right lane
  EXPECT_GT(mu["right-lane-nice"][3] + mu["right-lane-nice"][4], 0.95);
  EXPECT_GT(mu["right-lane-nasty"][4], 0.5);
}

TEST(HighwayFiles, DemonstrationsRoundTripAndBadFilesNameTheFileAndPlace) {
  const Road road;
  const std::string dir = ::testing::TempDir();
  const std::string path = dir + "/highway-demos.json";
  std::vector<Demonstration> demos = {*RecordStyle("nasty", road), *RecordStyle("nice", road)};
  ASSERT_TRUE(SaveDemonstrations(path, demos, road.name));
  Result<std::vector<Demonstration>> back = LoadDemonstrations(path);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(*back, demos);
  std::ofstream(path) << R"({"format": "apprentice.highway-demonstrations", "version": 1, "road": "x",
    "demonstrations": [{"driver": "nice", "seed": 1, "rate": 10, "traffic": {"lanes": [], "spacing": [80, 250], "first_ahead": 15}, "actions": [2]}]})";
  Result<std::vector<Demonstration>> bad = LoadDemonstrations(path);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find(path), std::string::npos) << bad.error().message;
  EXPECT_NE(bad.error().message.find("/demonstrations/0/traffic/lanes"), std::string::npos) << bad.error().message;
  std::ofstream(path) << R"({"format": "apprentice.highway-demonstrations", "version": 2, "road": "x", "demonstrations": []})";
  EXPECT_FALSE(LoadDemonstrations(path));
}

TEST(HighwayShippedDemonstrations, AreWhatTheScriptedStylesDriveOnTheTrainingRoad) {
  Result<Road> road = LoadRoad(AssetPath("highway/training.json"));
  ASSERT_TRUE(road) << road.error().message;
  for (const std::string& style : StyleNames()) {
    Result<std::vector<Demonstration>> shipped = LoadDemonstrations(AssetPath("highway/demos-" + style + ".json"));
    ASSERT_TRUE(shipped) << shipped.error().message;
    ASSERT_EQ(shipped->size(), 1u);
    EXPECT_EQ(shipped->front(), *RecordStyle(style, *road)) << style << ": regenerate with apprentice highway-record";
  }
}

TEST(HighwayKeyboard, ArrowKeysThroughTheTasksInputRecordADemonstrationThatSavesReloadsAndReplays) {
  HighwayTask task;
  ASSERT_TRUE(task.OpenPreset("empty"));
  ASSERT_TRUE(task.BeginDrive());
  // a scripted person: the nice style's choice, given as arrow presses through Keys()
  for (int t = 0; t < 300; ++t) {
    const int want = *StyleAction("nice", *task.sim());
    KeyInput keys;
    if (want < task.sim()->target()) keys.pressed.push_back(engine::keys::kLeft);
    if (want > task.sim()->target()) keys.pressed.push_back(engine::keys::kRight);
    task.Keys(keys, 0.1);
    task.Tick(0.1);  // 10 Hz: one step
  }
  EXPECT_EQ(task.sim()->steps(), 300);
  KeyInput enter;
  enter.pressed.push_back(engine::keys::kEnter);
  task.Keys(enter, 0.0);
  ASSERT_EQ(task.demos().size(), 1u);
  EXPECT_EQ(task.demos()[0].driver, "keyboard");
  EXPECT_EQ(task.demos()[0].actions.size(), 300u);
  EXPECT_TRUE(task.Dirty());
  const std::string path = ::testing::TempDir() + "/highway-keyboard.json";
  ASSERT_TRUE(task.SaveDemonstrations(path));
  const std::vector<Demonstration> saved = task.demos();
  ASSERT_TRUE(task.DeleteDemonstration(0));
  EXPECT_TRUE(task.demos().empty());
  ASSERT_TRUE(task.OpenDemonstrations(path));
  ASSERT_EQ(task.demos(), saved);
  // the replay drives the same states as the drive
  ASSERT_TRUE(task.Replay(0));
  task.Advance(300);
  EXPECT_EQ(task.sim()->collisions(), Drive(saved[0]).collisions);
  EXPECT_EQ(task.sim()->steps(), 300);
}

// issue 20: an arrow key starts the drive; Backspace takes back the last 3 s (30 steps): the car,
// its collisions, μ and the recorded actions are those of the drive 30 steps earlier
TEST(HighwayKeyboard, AnArrowStartsADriveAndBackspaceRewindsItsLastThreeSeconds) {
  HighwayTask task;
  ASSERT_TRUE(task.OpenPreset("empty"));
  KeyInput right;
  right.pressed.push_back(engine::keys::kRight);
  task.Keys(right, 0.0);
  ASSERT_EQ(task.mode(), HighwayTask::Mode::kDriving);
  EXPECT_EQ(task.sim()->steps(), 0);
  struct Then {
    double ego_x = 0;
    int collisions = 0, target = 0;
    Eigen::VectorXd mu;
  } then;
  std::vector<int> actions;
  for (int t = 0; t < 80; ++t) {
    if (t == 50) then = {task.sim()->ego_x(), task.sim()->collisions(), task.sim()->target(), task.drive_mu()};
    const int want = *StyleAction("nasty", *task.sim());
    KeyInput keys;
    if (want < task.sim()->target()) keys.pressed.push_back(engine::keys::kLeft);
    if (want > task.sim()->target()) keys.pressed.push_back(engine::keys::kRight);
    task.Keys(keys, 0.1);
    task.Tick(0.1);
  }
  ASSERT_EQ(task.sim()->steps(), 80);
  KeyInput back;
  back.pressed.push_back(engine::keys::kBackspace);
  task.Keys(back, 0.0);
  ASSERT_EQ(task.mode(), HighwayTask::Mode::kDriving);
  EXPECT_EQ(task.sim()->steps(), 50);
  EXPECT_EQ(task.sim()->ego_x(), then.ego_x);
  EXPECT_EQ(task.sim()->collisions(), then.collisions);
  EXPECT_EQ(task.drive_mu(), then.mu);
  KeyInput enter;
  enter.pressed.push_back(engine::keys::kEnter);
  task.Keys(enter, 0.0);
  ASSERT_EQ(task.demos().size(), 1u);
  EXPECT_EQ(task.demos()[0].actions.size(), 50u);
  EXPECT_EQ(Drive(task.demos()[0]).collisions, then.collisions);
}

TEST(HighwayEnvironment, HumanControlMovesTheTargetLaneOneLanePerArrow) {
  HighwayEnvironment env(TrafficSettings{}, 1200);
  env.Reset(1);
  HighwayHumanControl human;
  KeyInput none, left;
  left.pressed.push_back(engine::keys::kLeft);
  EXPECT_FALSE(human.FromKeys(none, env));
  ASSERT_TRUE(human.FromKeys(left, env));
  EXPECT_EQ(human.FromKeys(left, env)->index, 1);
  EXPECT_EQ(env.Observe().size(), static_cast<int>(env.ObservationNames().size()));
}


// The distribution-shift picture places a highway state where the MDP sees it (environment.h):
// across at the ego's lateral place, along at the closest car of its lane in the window, or on the
// clear-lane row; the places of a drive spread along the road, not along one row.
TEST(HighwayEnvironment, PositionPlacesAStateAtTheClosestCarOfTheEgosLane) {
  HighwayEnvironment env(TrafficSettings{}, 400);
  env.Reset(3);
  std::set<long> rows;
  int with_car = 0, clear = 0;
  for (int t = 0; t < env.MaxSteps(); ++t) {
    const Simulator& sim = env.sim();
    std::optional<double> closest;  // an independent reading: the smallest |d| of the lane in −8 ≤ d < 3
    for (const Car& c : sim.cars()) {
      const double d = (c.x - sim.ego_x()) / kCarLength;
      if (c.lane == LaneOfLateral(sim.lateral()) && d >= -8 && d < 3 && (!closest || std::abs(d) < std::abs(*closest)))
        closest = d;
    }
    const std::optional<double> expected =
        closest ? std::optional<double>(std::max(-22.0, *closest * kCarLength)) : std::nullopt;  // the scene's edge
    const Eigen::Vector2d p = env.Position();
    ASSERT_DOUBLE_EQ(p.x(), sim.ego_y());
    ASSERT_DOUBLE_EQ(p.y(), expected.value_or(HighwayEnvironment::kClearLaneRow)) << "step " << t;
    (expected ? with_car : clear)++;
    rows.insert(std::lround(p.y()));
    env.Step({(t / 40) % 2 == 0 ? 2 : 3, {}});  // the middle lane and the right one in turn
  }
  EXPECT_GT(with_car, 20);
  EXPECT_GT(clear, 20);
  EXPECT_GT(rows.size(), 10u) << "the places spread along the road";
}

// The highway's success for imitation (environment.h, docs/imitation.md): an episode run to its
// end without hitting a car and without a step off the road; only the last step reports it.
TEST(HighwayEnvironment, SuccessIsAFullLengthDriveWithoutAHitAndOnTheRoad) {
  int clean = 0;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    for (const int target : {2, 0}) {  // keep the middle lane; steer off-road left
      HighwayEnvironment env(TrafficSettings{}, 40);
      env.Reset(seed);
      imitation::StepOutcome last;
      for (int t = 0; t < env.MaxSteps(); ++t) {
        last = env.Step({target, {}});
        if (t + 1 < env.MaxSteps()) {
          ASSERT_FALSE(last.done);
          ASSERT_FALSE(last.success) << "success is the episode's, reported at its end";
        }
      }
      ASSERT_TRUE(last.done);
      if (target == 0) {
        EXPECT_GT(env.offroad_steps(), 0);
        EXPECT_FALSE(last.success) << "seed " << seed << ": off the road is no success";
      } else {
        EXPECT_EQ(env.offroad_steps(), 0);
        EXPECT_EQ(last.success, env.sim().collisions() == 0) << "seed " << seed;
        clean += env.sim().collisions() == 0 ? 1 : 0;
      }
    }
  }
  EXPECT_GT(clean, 0) << "some seeds give a clean drive in the middle lane";
}

}  // namespace
}  // namespace apprentice::tasks::highway
