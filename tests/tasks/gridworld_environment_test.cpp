// The gridworld's imitation capabilities (tasks/gridworld/environment.h): the expert's rollout on
// a hand-made world, seeded repeatability, clones, the keys, and the slip frequency of a
// stochastic world against its MDP.

#include "tasks/gridworld/environment.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "engine/imitation/dagger_family.h"
#include "engine/rng.h"

namespace apprentice::tasks::gridworld {
namespace {

namespace im = imitation;

// 5 × 3 cells, start (0, 0), terminal goal (4, 0), a wall of rocks at x = 2 for y = 0, 1:
//   y=2  . . . . .
//   y=1  . . R . .
//   y=0  S . R . G
// ground −1, rocks −10, goal +10, γ = 0.95. Through the rocks is 4 steps (−1, −10, −1, +10);
// around them is up 2, east 4, down 2 = 8 steps (seven −1, then +10): discounted, the detour is
// worth ≈ +0.96 against ≈ −2.83 through the rocks, so the optimal episode takes 8 steps.
GridWorld DetourWorld() {
  GridWorld w;
  w.name = "detour";
  w.width = 5;
  w.height = 3;
  w.gamma = 0.95;
  w.terrains = {{"ground", 0xff808080}, {"rocks", 0xff404040}, {"goal", 0xff00ffff}};
  w.terrain.assign(w.NumCells(), 0);
  w.terrain[w.StateOf({2, 0})] = 1;
  w.terrain[w.StateOf({2, 1})] = 1;
  w.terrain[w.StateOf({4, 0})] = 2;
  w.goal = Cell{4, 0};
  w.starts = {{0, 0}};
  w.true_weights = Eigen::Vector3d(-1.0, -10.0, 10.0);
  return w;
}

std::unique_ptr<GridEnvironment> MakeEnv(const GridWorld& w) {
  auto env = GridEnvironment::Make(w);
  EXPECT_TRUE(env.ok()) << env.error().message;
  return std::move(*env);
}

TEST(GridEnvironment, SpacesAndObservation) {
  auto env = MakeEnv(DetourWorld());
  ASSERT_EQ(env->Actions().discrete, 4);
  EXPECT_EQ(env->Actions().names, (std::vector<std::string>{"east", "north", "west", "south"}));
  EXPECT_EQ(env->ObservationNames(),
            (std::vector<std::string>{"terrain:ground", "terrain:rocks", "terrain:goal", "x", "y"}));
  EXPECT_EQ(env->MaxSteps(), 16);
  env->Reset(7);
  EXPECT_EQ(env->cell(), (Cell{0, 0}));
  EXPECT_EQ(env->Observe(), (Eigen::VectorXd(5) << 1, 0, 0, 0, 0).finished());
  env->Step({1, {}});  // north to (0, 1)
  env->Step({0, {}});  // east to (1, 1)
  env->Step({0, {}});  // east to (2, 1): rocks
  EXPECT_EQ(env->Observe(), (Eigen::VectorXd(5) << 0, 1, 0, 0.5, 0.5).finished());
  // refused: out of range, nothing changes
  const uint64_t before = env->StateDigest();
  const im::StepOutcome refused = env->Step({7, {}});
  EXPECT_FALSE(refused.done);
  EXPECT_EQ(env->StateDigest(), before);
  EXPECT_EQ(env->steps(), 3);
}

TEST(GridEnvironment, ExpertTakesTheShortestSafeRoute) {
  const GridWorld w = DetourWorld();
  auto env = MakeEnv(w);
  auto expert = GridExpert::Make(w);
  ASSERT_TRUE(expert.ok()) << expert.error().message;
  env->Reset(1);
  std::vector<Cell> cells{env->cell()};
  im::StepOutcome out;
  while (!out.done) {
    Result<im::Action> a = (*expert)->Act(*env);
    ASSERT_TRUE(a.ok()) << a.error().message;
    out = env->Step(*a);
    cells.push_back(env->cell());
  }
  EXPECT_TRUE(out.success);
  EXPECT_EQ(env->steps(), 8);
  EXPECT_EQ(cells.back(), (Cell{4, 0}));
  for (const Cell& c : cells) EXPECT_FALSE(c.x == 2 && c.y < 2) << "entered the rocks at " << c.x << "," << c.y;
  // a step after the end changes nothing
  const uint64_t end = env->StateDigest();
  EXPECT_TRUE(env->Step({0, {}}).done);
  EXPECT_EQ(env->StateDigest(), end);
}

TEST(GridExpert, FailsClearlyWithoutTrueWeights) {
  GridWorld w = DetourWorld();
  w.true_weights.resize(0);
  auto expert = GridExpert::Make(w);
  ASSERT_FALSE(expert.ok());
  EXPECT_NE(expert.error().message.find("no true weights"), std::string::npos) << expert.error().message;
}

TEST(GridEnvironment, SeededRolloutsRepeatAndClonesContinue) {
  GridWorld w = AbbeelNgWorld(3, 16, 4, 0.3, 0.99);
  auto env = MakeEnv(w);
  auto policy = [](const im::Environment& e) {
    const auto& g = static_cast<const GridEnvironment&>(e);
    return im::Action{(g.state() * 7 + g.steps()) % 4, {}};
  };
  const auto a = im::RolloutDigests(*env, 42, policy);
  const auto b = im::RolloutDigests(*env, 42, policy);
  const auto c = im::RolloutDigests(*env, 43, policy);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_EQ(static_cast<int>(a.size()), env->MaxSteps() + 1);

  env->Reset(5);
  for (int t = 0; t < 5; ++t) env->Step(policy(*env));
  std::unique_ptr<im::Environment> copy = env->Clone();
  EXPECT_EQ(copy->StateDigest(), env->StateDigest());
  for (int t = 0; t < 30; ++t) {
    const im::Action act = policy(*env);
    const im::StepOutcome o1 = env->Step(act), o2 = copy->Step(act);
    ASSERT_EQ(env->StateDigest(), copy->StateDigest()) << "step " << t;
    EXPECT_EQ(o1.done, o2.done);
  }
}

TEST(GridEnvironment, SeedPicksAmongSeveralStarts) {
  GridWorld w = DetourWorld();
  w.starts = {{0, 0}, {0, 2}, {4, 2}};
  auto env = MakeEnv(w);
  std::set<int> seen;
  for (uint64_t seed = 0; seed < 20; ++seed) {
    env->Reset(seed);
    seen.insert(env->state());
    env->Reset(seed);
    EXPECT_EQ(*seen.find(env->state()), env->state());
  }
  EXPECT_EQ(seen, (std::set<int>{w.StateOf({0, 0}), w.StateOf({0, 2}), w.StateOf({4, 2})}));
}

TEST(GridEnvironment, SlipFrequencyMatchesTheMdp) {
  const GridWorld w = AbbeelNgWorld(11, 16, 4, 0.3, 0.99);
  auto env = MakeEnv(w);
  const engine::TabularMdp& mdp = env->mdp();
  engine::Rng pick(99);
  double expected = 0.0, variance = 0.0;
  int slips = 0, steps = 0;
  env->Reset(2024);
  for (int n = 0; n < 20000; ++n) {
    if (env->done()) env->Reset(2024 + n);
    const engine::StateId s = env->state();
    const int a = static_cast<int>(pick.UniformInt(4));
    const engine::StateId intended = w.StateOf(w.Move(env->cell(), a));
    double p = 0.0;  // P(s' = intended | s, a)
    const auto succ = mdp.transitions.Successors(s);
    for (int j = 0; j < static_cast<int>(succ.size()); ++j)
      if (succ[j] == intended) p = mdp.transitions.Probability(s, a, j);
    env->Step({a, {}});
    slips += env->state() != intended;
    expected += 1.0 - p;
    variance += p * (1.0 - p);
    ++steps;
  }
  // in the interior, 1 − p = 0.3 · 3/4 = 0.225
  EXPECT_NEAR(expected / steps, 0.225, 0.02);
  EXPECT_LT(std::abs(slips - expected), 3.0 * std::sqrt(variance)) << slips << " slips, expected " << expected;
}

TEST(GridHumanControl, ArrowsAndLettersArePressesNotHolds) {
  auto env = MakeEnv(DetourWorld());
  GridHumanControl human;
  auto press = [](int key) {
    engine::KeyInput k;
    k.pressed = {key};
    return k;
  };
  namespace keys = engine::keys;
  const std::pair<int, int> cases[] = {{keys::kRight, 0}, {keys::kUp, 1}, {keys::kLeft, 2}, {keys::kDown, 3},
                                       {'D', 0},          {'W', 1},       {'A', 2},         {'S', 3}};
  for (const auto& [key, action] : cases) {
    const auto a = human.FromKeys(press(key), *env);
    ASSERT_TRUE(a.has_value()) << key;
    EXPECT_EQ(a->index, action) << key;
  }
  EXPECT_FALSE(human.FromKeys(engine::KeyInput{}, *env).has_value());
  engine::KeyInput held;
  held.up = held.right = true;  // held, not pressed this frame: no step
  EXPECT_FALSE(human.FromKeys(held, *env).has_value());
  EXPECT_FALSE(human.FromKeys(press(keys::kSpace), *env).has_value());  // no "stay" with four actions
  EXPECT_FALSE(human.KeyHelp().empty());
}

// Space is the takeover key of every imitation run: in a world with five actions, X stays
TEST(GridHumanControl, XStaysAndSpaceIsLeftToTheTakeover) {
  GridWorld w = DetourWorld();
  w.num_actions = 5;
  auto env = MakeEnv(w);
  ASSERT_EQ(env->Actions().discrete, 5);
  GridHumanControl human;
  engine::KeyInput k;
  k.pressed = {'X'};
  const auto stay = human.FromKeys(k, *env);
  ASSERT_TRUE(stay.has_value());
  EXPECT_EQ(stay->index, 4);
  k.pressed = {engine::keys::kSpace};
  EXPECT_FALSE(human.FromKeys(k, *env).has_value());
}

// The distribution-shift picture's data (PlacedEnvironment::Position, Sample::position) on a
// seeded DAgger run: the expert demonstrates from one start, the learner then drives
// from all three; every recorded state is placed at its cell's centre, and the learner's own
// states include cells the expert never visited.
TEST(GridEnvironment, DaggerRecordsWhereTheExpertAndTheLearnerDrove) {
  GridWorld w = DetourWorld();
  w.starts = {{0, 0}, {0, 2}, {3, 2}};
  auto env = MakeEnv(w);
  EXPECT_EQ(env->Position(), Eigen::Vector2d(0.5 + env->cell().x, 0.5 + env->cell().y));
  EXPECT_TRUE(im::PositionOf(*env).has_value());
  im::ImitationProblem p;
  p.environment = std::move(env);
  auto expert = GridExpert::Make(w);
  ASSERT_TRUE(expert.ok()) << expert.error().message;
  p.expert = std::move(*expert);
  p.policy.kind = "knn";
  p.policy.k = 1;
  p.seed = 3;
  im::ImitationOptions o;
  o.iterations = 3;  // β_1 = 1 (the expert drives), then the learner
  o.episodes = 1;
  o.eval_episodes = 1;
  auto dagger = im::MakeImitationLearner(im::Variant::kDagger, o, std::move(p));
  ASSERT_TRUE(dagger.ok()) << dagger.error().message;
  while (!(*dagger)->Done()) ASSERT_TRUE((*dagger)->Step({}).ok());

  std::set<std::pair<int, int>> expert_cells, robot_cells;
  for (const im::Sample& s : (*dagger)->LatestDataset()->samples) {
    const Eigen::Vector2d c = s.position - Eigen::Vector2d(0.5, 0.5);
    const Eigen::Vector2d rounded = c.array().round().matrix();
    ASSERT_EQ(c, rounded) << "a cell centre";
    ASSERT_TRUE(c.x() >= 0 && c.x() < w.width && c.y() >= 0 && c.y() < w.height);
    // the position is where the observation was taken: its normalised x, y are the cell's
    EXPECT_DOUBLE_EQ(s.observation[3], c.x() / (w.width - 1));
    EXPECT_DOUBLE_EQ(s.observation[4], c.y() / (w.height - 1));
    (s.actor == im::Actor::kRobot ? robot_cells : expert_cells).insert({int(c.x()), int(c.y())});
  }
  ASSERT_FALSE(expert_cells.empty());
  ASSERT_FALSE(robot_cells.empty());
  int learner_only = 0;
  for (const auto& c : robot_cells) learner_only += expert_cells.count(c) ? 0 : 1;
  EXPECT_GT(learner_only, 0) << "the learner drove where the expert never was";
}

// A person who takes over for the first two steps of every episode and drives as the expert, and
// counts the visits of the newest live frame after every step (the learner thread's own view).
class FirstStepsPerson final : public im::Person {
 public:
  explicit FirstStepsPerson(std::unique_ptr<im::Expert> expert) : expert_(std::move(expert)) {}
  bool WantsControl(const im::Environment&) override { return step_ < 2; }
  std::optional<im::Action> Act(const im::Environment& env) override {
    Result<im::Action> a = expert_->Act(env);
    return a ? std::optional<im::Action>(*a) : std::nullopt;
  }
  void NewEpisode(const im::Environment&) override { step_ = 0; }
  void Saw(const im::Environment&, const im::Action&, im::Actor) override {
    ++step_;
    if (learner) seen.push_back(VisitCount(*learner->Live()));
  }
  static size_t VisitCount(const im::LiveFrame& f) {
    size_t n = 0;
    for (const auto& chunk : f.visits) n += chunk->size();
    return n;
  }
  const im::ImitationLearner* learner = nullptr;
  std::vector<size_t> seen;

 private:
  std::unique_ptr<im::Expert> expert_;
  int step_ = 0;
};

// The picture is live for a gated learner (LiveFrame::visits): HG-DAgger records only the
// person's segments in D, yet the frame holds every state of its training roll-outs, the robot's
// own included, one more after every step (D is published once per iteration).
TEST(GridEnvironment, HgDaggersLiveVisitsHoldTheRobotsOwnStatesStepByStep) {
  GridWorld w = DetourWorld();
  w.starts = {{0, 0}, {0, 2}, {3, 2}};
  im::ImitationProblem p;
  p.environment = MakeEnv(w);
  auto expert = GridExpert::Make(w), person_expert = GridExpert::Make(w);
  ASSERT_TRUE(expert.ok() && person_expert.ok());
  p.expert = std::move(*expert);
  FirstStepsPerson person(std::move(*person_expert));
  p.person = &person;
  p.policy.kind = "knn";
  p.policy.k = 1;
  p.policy.members = 2;
  p.seed = 3;
  im::ImitationOptions o;
  o.iterations = 2;
  o.episodes = 2;
  o.eval_episodes = 1;
  auto hg = im::MakeImitationLearner(im::Variant::kHgDagger, o, std::move(p));
  ASSERT_TRUE(hg.ok()) << hg.error().message;
  person.learner = hg->get();
  EXPECT_EQ(FirstStepsPerson::VisitCount(*(*hg)->Live()), 0u) << "no demonstrations: nothing visited yet";
  while (!(*hg)->Done()) ASSERT_TRUE((*hg)->Step({}).ok());

  const im::LiveFrame& f = *(*hg)->Live();
  int robot = 0, person_visits = 0, expert_visits = 0;
  for (const auto& chunk : f.visits)
    for (const im::Visit& v : *chunk) {
      const Eigen::Vector2f c = v.position - Eigen::Vector2f(0.5f, 0.5f);
      ASSERT_EQ(c, Eigen::Vector2f(c.array().round().matrix())) << "a cell centre";
      robot += v.actor == im::Actor::kRobot;
      person_visits += v.actor == im::Actor::kPerson;
      expert_visits += v.actor == im::Actor::kExpert;
    }
  EXPECT_EQ(robot, f.autonomous_steps) << "every state the robot drove itself";
  EXPECT_GT(robot, 0);
  EXPECT_GT(person_visits, 0);
  int robot_in_d = 0;
  for (const im::Sample& s : (*hg)->LatestDataset()->samples) robot_in_d += s.actor == im::Actor::kRobot;
  EXPECT_EQ(robot_in_d, 0) << "HG-DAgger's D holds no robot state: only the picture shows them";
  EXPECT_EQ(robot + person_visits + expert_visits, f.autonomous_steps + f.supervised_steps)
      << "every training step (the expert's first demonstrations included), none of the evaluation's";
  // live: the person (on the learner thread, after each step) saw the count grow by one a training
  // step (evaluation steps add none), not once an iteration
  ASSERT_GT(person.seen.size(), 4u);
  EXPECT_TRUE(std::is_sorted(person.seen.begin(), person.seen.end()));
  const std::set<size_t> distinct(person.seen.begin(), person.seen.end());
  EXPECT_GE(static_cast<int>(distinct.size()), f.autonomous_steps + f.supervised_steps - 1);
}

}  // namespace
}  // namespace apprentice::tasks::gridworld
