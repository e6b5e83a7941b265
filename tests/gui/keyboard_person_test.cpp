// The workbench's KeyboardPerson (gui/imitation.h): the UI thread feeds keys while a learner thread
// asks for control and actions. Built into runner_tests, which ./build.sh test also runs under
// ThreadSanitizer, so a data race between the two threads fails there.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "gui/imitation.h"
#include "tasks/gridworld/environment.h"
#include "tasks/gridworld/gridworld.h"

namespace apprentice::gui {
namespace {

namespace gw = tasks::gridworld;

std::unique_ptr<gw::GridEnvironment> SmallWorld() {
  gw::GridWorld world = gw::ToyNavigationWorld();
  auto env = gw::GridEnvironment::Make(world);
  EXPECT_TRUE(env.ok()) << env.error().message;
  return env.ok() ? std::move(*env) : nullptr;
}

engine::KeyInput Pressing(int key) {
  engine::KeyInput k;
  k.pressed.push_back(key);
  return k;
}

TEST(KeyboardPerson, SpaceTogglesControlAndTheTasksKeysBecomeActions) {
  auto env = SmallWorld();
  ASSERT_TRUE(env);
  const gw::GridHumanControl keys;
  KeyboardPerson person;
  person.SetHuman(&keys);
  EXPECT_FALSE(person.WantsControl(*env));
  person.Feed(Pressing(KeyboardPerson::kTakeoverKey));
  EXPECT_TRUE(person.WantsControl(*env));
  EXPECT_FALSE(person.Act(*env).has_value()) << "no key held: no action of the person's";
  const engine::KeyInput up = Pressing(engine::keys::kUp);  // the gridworld moves a cell per press
  person.Feed(up);
  const std::optional<imitation::Action> a = person.Act(*env);
  ASSERT_TRUE(a.has_value());
  EXPECT_EQ(a, keys.FromKeys(up, *env));
  person.Feed(Pressing(KeyboardPerson::kTakeoverKey));
  EXPECT_FALSE(person.WantsControl(*env));
  person.HelpRequested(true, imitation::Reason::kRisky);
  imitation::Reason why = imitation::Reason::kNone;
  EXPECT_TRUE(person.AskedForHelp(&why));
  EXPECT_EQ(why, imitation::Reason::kRisky);
  person.Clear();
  EXPECT_FALSE(person.AskedForHelp());
}

// a press between two of the learner's steps is not lost, and is seen once
TEST(KeyboardPerson, APressBetweenStepsReachesTheNextActOnce) {
  auto env = SmallWorld();
  ASSERT_TRUE(env);
  const gw::GridHumanControl keys;
  KeyboardPerson person;
  person.SetHuman(&keys);
  person.SetControl(true);
  engine::KeyInput right;
  right.pressed.push_back(engine::keys::kRight);
  person.Feed(right);
  person.Feed(engine::KeyInput{});  // the next frame: released
  EXPECT_EQ(person.Act(*env), keys.FromKeys(right, *env));
  EXPECT_FALSE(person.Act(*env).has_value());
}

// the UI thread feeding 60 Hz-style frames against a learner thread stepping: TSan checks the races;
// the toggles are counted so that control ends where the UI left it
TEST(KeyboardPerson, TheUiThreadAndTheLearnerThreadShareItRaceFree) {
  auto env = SmallWorld();
  ASSERT_TRUE(env);
  const gw::GridHumanControl keys;
  KeyboardPerson person;
  person.SetHuman(&keys);
  std::atomic<bool> done{false};
  std::atomic<int> actions{0};
  std::thread learner([&] {
    auto own = env->Clone();
    while (!done.load()) {
      if (person.WantsControl(*own) && person.Act(*own).has_value()) actions.fetch_add(1);
      person.HelpRequested(actions.load() % 2 == 0, imitation::Reason::kNovel);
      std::this_thread::yield();
    }
  });
  constexpr int kFrames = 4000;
  for (int f = 0; f < kFrames; ++f) {
    engine::KeyInput k;
    k.left = f % 3 == 0;
    if (f % 3 == 0) k.pressed.push_back(engine::keys::kLeft);
    if (f % 100 == 0) k.pressed.push_back(KeyboardPerson::kTakeoverKey);
    person.Feed(k);
    (void)person.InControl();
    (void)person.AskedForHelp();
    if (f == kFrames / 2) person.SetHuman(&keys);  // a new run's task while the old thread reads
  }
  EXPECT_FALSE(person.InControl()) << "40 toggles: handed back";
  // then the person keeps control and presses until the learner thread has acted on a press
  person.SetControl(true);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (actions.load() == 0 && std::chrono::steady_clock::now() < deadline) {
    person.Feed(Pressing(engine::keys::kLeft));
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  done.store(true);
  learner.join();
  EXPECT_GT(actions.load(), 0) << "the learner saw the person's presses";
}

}  // namespace
}  // namespace apprentice::gui
