// The parking lot's imitation capabilities (tasks/parking_lot/environment.h): range rays on a
// hand-made lot, seeded repeatability, clones (in free space and in contact), the expert's drive
// on the training lot, and the keys against the session's own drive.

#include "tasks/parking_lot/environment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "tasks/parking_lot/session.h"
#include "parking_lot_test_util.h"

namespace apprentice::tasks::parking {
namespace {

namespace im = imitation;
constexpr double kPi = 3.14159265358979323846;

// 30 × 20 m, a wall (a 2 m box, 10 m tall) whose west face is at x = 20, the car (4.5 × 1.9 m) at
// (10, 10) facing east: its front bumper is at x = 12.25, 7.75 m from the wall; its rear bumper is
// 7.75 m from the boundary at x = 0; its left side 9.05 m from the boundary at y = 20.
Lot WallLot() {
  Lot lot;
  lot.name = "wall";
  lot.boundary = {{0, 0}, {30, 0}, {30, 20}, {0, 20}};
  Obstacle wall;
  wall.kind = "curb";
  wall.box = {Vec2(21, 10), 0.0, 2.0, 10.0};
  lot.obstacles = {wall};
  lot.start = {10, 10, 0};
  lot.goals = {{"spot", {5, 16, 0}}};
  return lot;
}

TEST(ParkingRanges, FrontRayReadsTheWallDistance) {
  const Lot lot = WallLot();
  ASSERT_TRUE(lot.Validate().ok()) << lot.Validate().error().message;
  const std::vector<double> r = RangeReadings(lot, lot.start, 16, 20.0);
  ASSERT_EQ(r.size(), 16u);
  EXPECT_NEAR(r[0], 7.75, 0.01);   // ahead: the wall
  EXPECT_NEAR(r[8], 7.75, 0.01);   // behind: the boundary at x = 0
  EXPECT_NEAR(r[4], 9.05, 0.01);   // left: y = 20
  EXPECT_NEAR(r[12], 9.05, 0.01);  // right: y = 0
  // facing north, the front ray reads the boundary at y = 20
  EXPECT_NEAR(RangeReadings(lot, {10, 10, kPi / 2}, 16, 20.0)[0], 7.75, 0.01);
  // the environment observes the same rays, then speed and the goal in the car's frame
  auto env = ParkingEnvironment::Make(lot, 0);
  ASSERT_TRUE(env.ok()) << env.error().message;
  const Eigen::VectorXd obs = (*env)->Observe();
  ASSERT_EQ(obs.size(), static_cast<int>((*env)->ObservationNames().size()));
  EXPECT_NEAR(obs[0], 7.75, ParkingEnvironment::kStartJitter + 0.01);  // the start is jittered
  EXPECT_EQ(obs[16], 0.0);                                              // at rest
}

// a fixed open-loop driver: forward with a weave
im::Action Weave(const im::Environment& e) {
  const auto& car = static_cast<const ParkingEnvironment&>(e);
  CarControls c;
  c.throttle = car.steps() < 30 ? 0.6 : 0.2;
  c.steer = std::sin(0.1 * car.steps());
  c.brake = car.steps() > 60 ? 0.5 : 0.0;
  return ParkingEnvironment::ToAction(c);
}

TEST(ParkingEnvironment, SeededRolloutsRepeat) {
  auto env = ParkingEnvironment::Make(test_util::Load("training"), 0);
  ASSERT_TRUE(env.ok()) << env.error().message;
  const auto a = im::RolloutDigests(**env, 7, Weave);
  const auto b = im::RolloutDigests(**env, 7, Weave);
  const auto c = im::RolloutDigests(**env, 8, Weave);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  (*env)->Reset(9);
  const Pose start = (*env)->lot().start, p = (*env)->pose();
  EXPECT_LE(std::abs(p.x - start.x), ParkingEnvironment::kStartJitter + 1e-5);
  EXPECT_LE(std::abs(p.y - start.y), ParkingEnvironment::kStartJitter + 1e-5);
  EXPECT_LE(std::abs(WrapAngle(p.theta - start.theta)), ParkingEnvironment::kStartJitterAngle + 1e-5);
}

void ExpectCloneContinues(ParkingEnvironment& env, int steps_before, const im::Action& push) {
  for (int t = 0; t < steps_before; ++t) env.Step(push);
  std::unique_ptr<im::Environment> copy = env.Clone();
  ASSERT_EQ(copy->StateDigest(), env.StateDigest());
  for (int t = 0; t < 50; ++t) {
    const im::Action act = Weave(env);
    const im::StepOutcome o1 = env.Step(act), o2 = copy->Step(act);
    ASSERT_EQ(env.StateDigest(), copy->StateDigest()) << "step " << t;
    ASSERT_EQ(o1.collision, o2.collision) << "step " << t;
  }
}

TEST(ParkingEnvironment, CloneContinuesIdentically) {
  auto env = ParkingEnvironment::Make(test_util::Load("training"), 0);
  ASSERT_TRUE(env.ok());
  (*env)->Reset(3);
  ExpectCloneContinues(**env, 20, Weave(**env));
}

TEST(ParkingEnvironment, CloneInContactContinuesIdentically) {
  auto env = ParkingEnvironment::Make(WallLot(), 0);
  ASSERT_TRUE(env.ok());
  (*env)->Reset(1);
  CarControls full;
  full.throttle = 1.0;
  int t = 0;
  for (; t < 100 && (*env)->collisions() == 0; ++t) (*env)->Step(ParkingEnvironment::ToAction(full));
  ASSERT_GT((*env)->collisions(), 0) << "never reached the wall";
  ExpectCloneContinues(**env, 2, ParkingEnvironment::ToAction(full));  // pressed against the wall
}

class ParkingExpertGoal : public ::testing::TestWithParam<int> {};

TEST_P(ParkingExpertGoal, DrivesTheTrainingLotToTheGoal) {
  auto env = ParkingEnvironment::Make(test_util::Load("training"), GetParam());
  ASSERT_TRUE(env.ok());
  ParkingExpert expert;
  (*env)->Reset(0);
  im::StepOutcome out;
  while (!out.done) {
    Result<im::Action> a = expert.Act(**env);
    ASSERT_TRUE(a.ok()) << a.error().message;
    out = (*env)->Step(*a);
  }
  const Pose p = (*env)->pose(), g = (*env)->goal_pose();
  EXPECT_TRUE(out.success) << "ended after " << (*env)->steps() << " steps at (" << p.x << ", " << p.y << ", "
                           << p.theta << "), goal (" << g.x << ", " << g.y << ", " << g.theta << "), speed "
                           << (*env)->speed();
  EXPECT_EQ((*env)->collisions(), 0);
  EXPECT_LT((*env)->steps(), (*env)->MaxSteps());
  EXPECT_GE(expert.plans(), 1);
  std::printf("expert, goal %d: %d steps, %d plan(s), %d collision step(s)\n", GetParam(), (*env)->steps(),
              expert.plans(), (*env)->collisions());
}
// goal 0: the north row; goal 1: the spot behind the start (the "nice" plan drives a lap forward)
INSTANTIATE_TEST_SUITE_P(Training, ParkingExpertGoal, ::testing::Values(0, 1));

TEST(ParkingHumanControl, KeysGiveTheSessionsDriveControls) {
  ParkingTask task;
  ASSERT_TRUE(task.OpenPreset("training").ok());
  ASSERT_TRUE(task.BeginDrive().ok());
  auto env = ParkingEnvironment::Make(test_util::Load("training"), 0);
  ASSERT_TRUE(env.ok());
  ParkingHumanControl human;
  EXPECT_FALSE(human.FromKeys(KeyInput{}, **env).has_value());  // hands off
  std::vector<KeyInput> frames(12);
  frames[0].up = true;
  frames[1].up = frames[1].left = true;
  frames[2].left = true;
  frames[3].pressed = {'R'};
  frames[4].up = frames[4].right = true;
  frames[5].down = true;
  frames[6].right = true;
  frames[7].pressed = {'R'};
  frames[7].up = true;
  CarControls expected;
  for (const double dt : {1.0 / 60.0, 0.1}) {
    for (const KeyInput& k : frames) {
      task.Keys(k, dt);
      task.Tick(dt);
      expected = DriveControlsFromKeys(k, expected, dt);
      ASSERT_EQ(task.drive()->controls, expected);
      // the environment's human control: the same mapping over one 1/10 s step
      const CarControls before = (*env)->controls();
      const std::optional<im::Action> a = human.FromKeys(k, **env);
      const bool any = k.up || k.down || k.left || k.right || k.Pressed('R');
      ASSERT_EQ(a.has_value(), any);
      if (!a) continue;
      EXPECT_EQ(ParkingEnvironment::ToControls(*a), DriveControlsFromKeys(k, before, 0.1));
      (*env)->Step(*a);
      EXPECT_EQ((*env)->controls(), DriveControlsFromKeys(k, before, 0.1));
    }
  }
}

// issue 20: a drive into the wall, Backspace rewinds the last 3 s past the touch, Enter keeps a
// clean demonstration that ends where the rewind put the car; the clock stands while the car does
TEST(ParkingDrive, RewindUndoesATouchAndTheClockWaitsForTheFirstMove) {
  const std::string path = (std::filesystem::temp_directory_path() / "parking_rewind_wall.json").string();
  Lot lot = WallLot();  // stretched: the wall 37.75 m ahead, more than 3 s of throttle
  lot.boundary = {{0, 0}, {60, 0}, {60, 20}, {0, 20}};
  lot.obstacles[0].box = {Vec2(51, 10), 0.0, 2.0, 10.0};
  ASSERT_TRUE(SaveLot(path, lot).ok());
  ParkingTask task;
  ASSERT_TRUE(task.Open(path).ok());
  const double dt = 1.0 / 60.0;
  KeyInput none;
  task.Keys(KeyInput{.pressed = {engine::keys::kUp}}, dt);  // ↑ starts the drive
  ASSERT_NE(task.drive(), nullptr);
  for (int i = 0; i < 60; ++i) task.Keys(none, dt), task.Tick(dt);  // a second standing still
  EXPECT_EQ(task.drive()->sim->time(), 0.0);
  EXPECT_EQ(task.drive()->demo.samples.size(), 1u);
  KeyInput up;
  up.up = true;
  int frames = 0;
  while (!task.drive()->sim->ever_collided() && frames < 60 * 30) task.Keys(up, dt), task.Tick(dt), ++frames;
  ASSERT_TRUE(task.drive()->sim->ever_collided()) << "the car never reached the wall";
  const double touched_at = task.drive()->sim->time();
  ASSERT_GT(touched_at, 3.5);  // the rewind lands on a drive, not on the start
  EXPECT_NEAR(touched_at, frames * dt, 1e-6);  // the standing second was not counted
  for (int i = 0; i < 6; ++i) task.Keys(none, dt), task.Tick(dt);  // pressed against the wall
  const double now = task.drive()->sim->time();
  // what the drive was at the kept sample (sample k at t ≈ k/10 s)
  const std::vector<DemoSample> before = task.drive()->demo.samples;
  task.Keys(KeyInput{.pressed = {engine::keys::kBackspace}}, dt);
  const ParkingTask::Drive& d = *task.drive();
  ASSERT_FALSE(d.sim->ever_collided());
  ASSERT_GE(d.demo.samples.size(), 2u);
  const DemoSample& last = d.demo.samples.back();
  EXPECT_LE(last.t, now - 3.0 + 1e-9);
  EXPECT_GT(last.t, now - 3.0 - 0.1 - dt);
  ASSERT_LT(d.demo.samples.size(), before.size());
  // the car is where it was at that sample, exactly (the kept steps replayed)
  const DemoSample& then = before[d.demo.samples.size() - 1];
  EXPECT_EQ(last.t, then.t);
  EXPECT_NEAR(d.sim->time(), then.t, 1e-9);
  EXPECT_NEAR(d.sim->pose().x, then.pose.x, 1e-9);
  EXPECT_NEAR(d.sim->pose().theta, then.pose.theta, 1e-9);
  EXPECT_NEAR(d.sim->speed(), then.speed, 1e-9);
  const size_t kept = d.demo.samples.size();
  task.Keys(KeyInput{.pressed = {engine::keys::kEnter}}, dt);  // Enter: a clean drive is kept at once
  ASSERT_EQ(task.drive(), nullptr);
  ASSERT_EQ(task.demos().size(), 1u);
  const Demonstration& demo = task.demos().back();
  EXPECT_FALSE(demo.Collided());
  EXPECT_EQ(demo.samples.size(), kept);
  EXPECT_EQ(demo.samples.back().t, then.t);
  std::filesystem::remove(path);
}

TEST(ParkingTask, OffersTheImitationCapabilities) {
  ParkingTask task;
  ASSERT_TRUE(task.OpenPreset("training").ok());
  std::unique_ptr<im::Environment> env = task.MakeEnvironment();
  ASSERT_NE(env, nullptr);
  EXPECT_EQ(static_cast<const ParkingEnvironment&>(*env).goal(), 0);
  EXPECT_EQ(env->Actions().Dimensions(), 4);
  EXPECT_NE(task.MakeExpert(), nullptr);
  ASSERT_NE(task.Human(), nullptr);
  EXPECT_FALSE(task.Human()->KeyHelp().empty());
  task.Select({ParkingTask::Selection::Kind::kGoal, 1});
  if (task.lot().goals.size() > 1) {
    EXPECT_EQ(static_cast<const ParkingEnvironment&>(*task.MakeEnvironment()).goal(), 1);
  }
}

}  // namespace
}  // namespace apprentice::tasks::parking
