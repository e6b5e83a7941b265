// The terrain's planner, stepping, demonstrations, hierarchical learner and execution: A* against
// an independent Bellman-Ford on a tiny lattice, footstep choice, demonstration files and their
// bad cases, the learner's invariants on the shipped training board, an end-to-end crossing, and
// the shipped presets equal to the generator's output.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>

#include "engine/learners/learner_runner.h"
#include "engine/rng.h"
#include "tasks/terrain/hal.h"
#include "tasks/terrain/hal_learners.h"
#include "tasks/terrain/presets.h"

namespace apprentice::tasks::terrain {
namespace {

const std::string kAssets = APPRENTICE_ASSETS_DIR "/terrain";

// a lattice with given per-cell costs (phi is unused by the planner)
BodyGrid TinyGrid(int w, int h) {
  BodyGrid g;
  g.width = w;
  g.height = h;
  g.stride = 4;
  g.spacing = 0.08;
  g.phi = Eigen::MatrixXd::Zero(kNumFootFeatures, w * h);
  return g;
}

// independent reference: Bellman-Ford over (cell, incoming heading) with the same edge model
double BellmanFord(const BodyGrid& g, const std::vector<double>& cost, double turn, int start, int goal) {
  const int n = g.width * g.height;
  std::vector<double> d(static_cast<size_t>(n) * 9, std::numeric_limits<double>::infinity());
  d[static_cast<size_t>(start) * 9 + 8] = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int c = 0; c < n; ++c)
      for (int h0 = 0; h0 < 9; ++h0) {
        const double base = d[static_cast<size_t>(c) * 9 + h0];
        if (!std::isfinite(base)) continue;
        for (int h = 0; h < 8; ++h) {
          const double ang = h * std::numbers::pi / 4;
          const int da = static_cast<int>(std::lround(std::cos(ang))), db = static_cast<int>(std::lround(std::sin(ang)));
          const int a = c % g.width + da, b = c / g.width + db;
          if (!g.Inside(a, b)) continue;
          double t = 0;
          if (h0 < 8) {
            double diff = std::abs(h - h0) * std::numbers::pi / 4;
            if (diff > std::numbers::pi) diff = 2 * std::numbers::pi - diff;
            t = diff;
          }
          const double nd = base + g.spacing * std::hypot(da, db) * cost[static_cast<size_t>(g.Index(a, b))] + turn * t;
          double& target = d[static_cast<size_t>(g.Index(a, b)) * 9 + h];
          if (nd < target - 1e-12) {
            target = nd;
            changed = true;
          }
        }
      }
  }
  double best = std::numeric_limits<double>::infinity();
  for (int h = 0; h < 9; ++h) best = std::min(best, d[static_cast<size_t>(goal) * 9 + h]);
  return best;
}

TEST(TerrainPlanner, AStarMatchesBellmanFordOnRandomTinyLattices) {
  engine::Rng rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    const BodyGrid g = TinyGrid(6, 5);
    std::vector<double> cost(30);
    for (double& c : cost) c = 0.2 + 3.0 * rng.Uniform();
    const double turn = trial % 2 ? 0.0 : 0.3 * rng.Uniform();
    const int start = static_cast<int>(rng.UniformInt(30)), goal = static_cast<int>(rng.UniformInt(30));
    Result<BodyPlan> astar = PlanBodyPath(g, cost, turn, start, goal);
    Result<BodyPlan> dijkstra = PlanBodyPath(g, cost, turn, start, goal, false);
    ASSERT_TRUE(astar && dijkstra);
    const double ref = BellmanFord(g, cost, turn, start, goal);
    EXPECT_NEAR(astar->cost, ref, 1e-9) << trial;
    EXPECT_NEAR(dijkstra->cost, ref, 1e-9) << trial;
    EXPECT_NEAR(PathCost(g, cost, turn, astar->path), astar->cost, 1e-9);
    EXPECT_EQ(astar->path.front(), start);
    EXPECT_EQ(astar->path.back(), goal);
    EXPECT_LE(astar->expanded, dijkstra->expanded);
  }
}

TEST(TerrainPlanner, PathCostIsLinearInTheWeights) {
  const TerrainModel m = TerrainModel::Build(*MakePreset("test-mixed"));
  Eigen::VectorXd w = FlatWeights();
  w[kEdge4] = 2.0;
  w[kRough3] = 1.0;
  w[kTurn] = 0.2;
  Result<BodyPlan> plan = PlanBodyPath(m.grid, CellCosts(m.grid, w), w[kTurn], m.grid.CellOf({0.3, 1.0}), m.grid.CellOf({4.8, 4.0}));
  ASSERT_TRUE(plan);
  EXPECT_NEAR(w.dot(PathFeatures(m.grid, plan->path)), plan->cost, 1e-9 * plan->cost);
  EXPECT_FALSE(PlanBodyPath(m.grid, std::vector<double>(3, 1.0), 0, 0, 1));
  std::vector<double> zero(static_cast<size_t>(m.grid.width * m.grid.height), 0.0);
  EXPECT_FALSE(PlanBodyPath(m.grid, zero, 0, 0, 1));
}

TEST(TerrainStepping, GaitOrderAndNominalPlacements) {
  const QuadrupedParams q;
  const HeightMap flat = HeightMap::Flat(128, 64, 0.02);
  const BodyPath path({{0.4, 0.64}, {2.0, 0.64}});
  const auto steps = SteppingSequence(q, flat, path);
  // 1.6 m at 6 cm per step, then four steps to the end pose
  ASSERT_GE(steps.size(), 27u + 4u);
  EXPECT_EQ(steps[0].leg, kLF);
  EXPECT_EQ(steps[1].leg, kRH);
  EXPECT_EQ(steps[2].leg, kRF);
  EXPECT_EQ(steps[3].leg, kLH);
  // step 4 (LF) lands at its hip 12 cm ahead of the body at s = 0.24 m: x = 0.4 + 0.24 + 0.12 + 0.25
  EXPECT_EQ(steps[4].nominal.i, static_cast<int>(std::floor((0.4 + 0.36 + 0.25) / 0.02)));
  EXPECT_EQ(steps[4].nominal.j, static_cast<int>(std::floor((0.64 + 0.15) / 0.02)));
  EXPECT_NEAR(steps[4].pose.position.x, 0.64, 1e-12);
  for (size_t k = steps.size() - 4; k < steps.size(); ++k) EXPECT_NEAR(steps[k].s, 1.6, 1e-12);
}

TEST(TerrainFootstep, ChoiceAvoidsAnEdgeAndPrefersTheNominal) {
  const QuadrupedParams q;
  HeightMap m = HeightMap::Flat(64, 64, 0.02);
  for (int j = 0; j < 64; ++j)
    for (int i = 30; i < 64; ++i) m.At(i, j) = 0.1f;  // edge cells: columns 29, 30
  const TerrainModel model = TerrainModel::Build(m);
  NominalStep st;
  st.leg = kLF;
  st.nominal = {31, 32};
  st.pose.position = {m.CenterOf(st.nominal).x - q.hip_x, m.CenterOf(st.nominal).y - q.hip_y};
  Eigen::VectorXd w = FlatWeights();
  EXPECT_EQ(ChooseFoothold(model, q, w, st), st.nominal);  // all equal: the nominal
  w[kEdge4] = 1.0;                                          // ≥ 4 cells from columns 29/30: i ≤ 25 or i ≥ 34
  const CellIndex c = ChooseFoothold(model, q, w, st);
  EXPECT_EQ(c, (CellIndex{34, 32}));
  EXPECT_FALSE(JudgeFoothold(q, model.map, st.pose, st.leg, c).bad);
  EXPECT_TRUE(JudgeFoothold(q, model.map, st.pose, st.leg, st.nominal).bad);
}

TEST(TerrainDemonstration, RoundTripAndBadInput) {
  const HeightMap m = HeightMap::Flat(64, 64, 0.02);
  Demonstration d;
  d.terrain = "flat";
  d.body_path = {{0.1, 0.2}, {1.0, 0.8}};
  d.labels = {{3, kRH, {10, 10}, {12, 9}}};
  Result<Demonstration> back = ParseDemonstration(SerializeDemonstration(d), "demo.json", m);
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->labels[0].chosen, (CellIndex{12, 9}));
  EXPECT_EQ(back->labels[0].leg, kRH);
  EXPECT_NEAR(back->body_path[1].x, 1.0, 1e-12);

  Demonstration off = d;
  off.body_path.push_back({1.5, 0.8});  // the map is 1.28 m wide
  {
    Status st = ValidateDemonstration(off, m);
    ASSERT_FALSE(st);
    EXPECT_NE(st.error().message.find("off the map"), std::string::npos) << st.error().message;
    Result<Demonstration> r = ParseDemonstration(SerializeDemonstration(off), "demo.json", m);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("/body_path/2"), std::string::npos) << r.error().message;
  }
  Demonstration outside = d;
  outside.labels[0].chosen = {15, 9};  // 5 cells from the nominal, radius 4
  {
    Result<Demonstration> r = ParseDemonstration(SerializeDemonstration(outside), "demo.json", m);
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("/labels/0"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find("outside its search area"), std::string::npos) << r.error().message;
    const std::string path = ::testing::TempDir() + "/terrain-demo-keep.json";
    ASSERT_TRUE(SaveDemonstration(path, d, m));
    EXPECT_FALSE(SaveDemonstration(path, outside, m));
    EXPECT_TRUE(LoadDemonstration(path, m));  // the good file is untouched
  }
  EXPECT_FALSE(ParseDemonstration(R"({"format": "apprentice.terrain-demo", "version": 1, "search_radius": 4, "body_path": [[0.1, 0.1]], "labels": []})", "one.json", m));
}

TEST(TerrainDemonstration, LabelSessionLabelsSkipsAndUndoes) {
  const QuadrupedParams q;
  const HeightMap m = HeightMap::Flat(128, 64, 0.02);
  LabelSession s(q, m, {{0.4, 0.64}, {1.6, 0.64}});
  ASSERT_GT(s.Steps().size(), 10u);
  const CellIndex n0 = s.Current().nominal;
  Status st = s.Label({n0.i + 5, n0.j});  // outside ± 4
  ASSERT_FALSE(st);
  EXPECT_NE(st.error().message.find("outside its search area"), std::string::npos) << st.error().message;
  EXPECT_EQ(s.Index(), 0u);  // nothing lost, still at the first step
  ASSERT_TRUE(s.Label({n0.i + 2, n0.j - 1}));
  EXPECT_TRUE(s.Skip());
  const CellIndex n2 = s.Current().nominal;
  ASSERT_TRUE(s.Label(n2));
  EXPECT_EQ(s.NumLabels(), 2u);
  EXPECT_TRUE(s.Undo());  // drops step 2's label
  EXPECT_EQ(s.NumLabels(), 1u);
  EXPECT_EQ(s.Index(), 2u);
  const Demonstration d = s.ToDemonstration("flat");
  ASSERT_EQ(d.labels.size(), 1u);
  EXPECT_EQ(d.labels[0].chosen, (CellIndex{n0.i + 2, n0.j - 1}));
  EXPECT_EQ(d.labels[0].leg, kLF);
  EXPECT_TRUE(ValidateDemonstration(d, m));
  while (s.Skip()) {}
  EXPECT_TRUE(s.Finished());
  EXPECT_FALSE(s.Label(n0));
}

class TrainingBoard : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    training_ = new TerrainModel(TerrainModel::Build(*LoadTerrain(kAssets + "/training.json")));
    demo_ = new Demonstration(*LoadDemonstration(kAssets + "/training-demo.json", training_->map));
  }
  static void TearDownTestSuite() {
    delete demo_;
    delete training_;
  }
  static TerrainModel* training_;
  static Demonstration* demo_;
};
TerrainModel* TrainingBoard::training_ = nullptr;
Demonstration* TrainingBoard::demo_ = nullptr;

TEST_F(TrainingBoard, ShippedDemonstrationHasTwentyLabelsInTheirAreas) {
  EXPECT_EQ(demo_->labels.size(), 20u);
  EXPECT_TRUE(ValidateDemonstration(*demo_, training_->map));
  EXPECT_GE(demo_->body_path.size(), 2u);
}

TEST_F(TrainingBoard, LearnerHingeDecreasesAndLabelsAreRespected) {
  HalOptions o;
  o.iterations = 60;
  auto learner = HalLearner::Create(*BuildProblem(*training_, *demo_, o.path_loss), o);
  ASSERT_TRUE(learner);
  std::vector<double> objective;
  ASSERT_TRUE(learners::RunToCompletion(**learner, std::stop_token{}, [&](const learners::IterationRecord& r) {
    EXPECT_EQ(r.objective_name, "hinge");
    EXPECT_EQ(r.weights.size(), kNumWeights);
    EXPECT_GE(r.Extra("body_hinge", -1), 0.0);
    EXPECT_GE(r.Extra("footstep_hinge", -1), 0.0);
    EXPECT_TRUE((r.weights.array() >= 0).all());
    objective.push_back(r.objective);
  }));
  ASSERT_EQ(objective.size(), 60u);
  EXPECT_TRUE((*learner)->Done());
  // the hinge objective decreases overall: the last ten average well below the first
  double tail = 0;
  for (size_t k = 50; k < 60; ++k) tail += objective[k] / 10;
  EXPECT_LT(tail, 0.9 * objective[0]);
  const Eigen::VectorXd w = (*learner)->BestWeights();
  EXPECT_GT(w[kBias], 0.0);
  // each label sits in the cheaper half of its area for most labels, and the learned choice in
  // every labelled area is a foothold the judge accepts
  const HalProblem p = *BuildProblem(*training_, *demo_, 0.5);
  const QuadrupedParams q;
  const auto steps = SteppingSequence(q, training_->map, BodyPath(demo_->body_path));
  int cheaper_half = 0, judged_good = 0, nominal_bad = 0, flat_good = 0;
  for (size_t n = 0; n < p.labels.size(); ++n) {
    const Eigen::VectorXd costs = p.labels[n].candidates.transpose() * w;
    const double label = w.dot(p.labels[n].label);
    cheaper_half += (costs.array() < label - 1e-12).count() <= costs.size() / 2 ? 1 : 0;
    const NominalStep& st = steps[static_cast<size_t>(demo_->labels[n].step)];
    judged_good += JudgeFoothold(q, training_->map, st.pose, st.leg, ChooseFoothold(*training_, q, w, st)).bad ? 0 : 1;
    nominal_bad += JudgeFoothold(q, training_->map, st.pose, st.leg, st.nominal).bad ? 1 : 0;
    flat_good += JudgeFoothold(q, training_->map, st.pose, st.leg, ChooseFoothold(*training_, q, FlatWeights(), st)).bad ? 0 : 1;
  }
  EXPECT_GE(cheaper_half, 12);
  EXPECT_EQ(judged_good, 20);
  EXPECT_GE(nominal_bad, 5);                 // the labels matter: flat weights take the nominal
  EXPECT_EQ(flat_good, 20 - nominal_bad);
}

TEST_F(TrainingBoard, HierarchicalCrossesGapsWhereFlatWeightsFall) {
  const Eigen::VectorXd w = *LearnVariant(*training_, *demo_, HalVariant::kHierarchical, 60);
  const TerrainModel gaps = TerrainModel::Build(*LoadTerrain(kAssets + "/test-gaps.json"));
  const QuadrupedParams q;
  const auto pair = EvaluationPairs(gaps.map)[2];
  const Execution learned = Execute(gaps, q, w, pair.first, pair.second);
  const Execution flat = Execute(gaps, q, FlatWeights(), pair.first, pair.second);
  EXPECT_TRUE(learned.success) << learned.failure;
  EXPECT_EQ(learned.bad_footholds, 0);
  EXPECT_FALSE(flat.success);
  EXPECT_TRUE(flat.fell) << flat.failure;
  engine::DrawList costs;
  DrawFootholdCost(gaps, w, 3, &costs);
  ASSERT_EQ(costs.fields.size(), 1u);
  EXPECT_EQ(costs.fields[0].colors.size(), 256u * 256u);
  // a trench edge is dearer (redder) than firm ground far from any trench
  const auto red = [&](int i, int j) { return costs.fields[0].colors[static_cast<size_t>(i + 256 * j)] & 0xff; };
  const auto blue = [&](int i, int j) { return (costs.fields[0].colors[static_cast<size_t>(i + 256 * j)] >> 16) & 0xff; };
  EXPECT_GT(red(59, 128), red(30, 128));  // column 59: next to the first trench (x = 1.2 m)
  EXPECT_LT(blue(59, 128), blue(30, 128));
  engine::DrawList dl;
  DrawExecution(gaps, q, learned, learned.steps.size() / 2, &dl);
  EXPECT_EQ(dl.polygons.size(), 1u);
  EXPECT_EQ(dl.polylines.size(), 1u);
  EXPECT_GE(dl.discs.size(), learned.steps.size() / 2);
}

// ExplainFall (terrain-evaluate --explain-falls): the hole's learned cost against the cheapest
// foothold of the area that the judge accepts, feature by feature
TEST_F(TrainingBoard, AFallIsExplainedByTheFeaturesThatMadeTheHoleCheaper) {
  const TerrainModel gaps = TerrainModel::Build(*LoadTerrain(kAssets + "/test-gaps.json"));
  const QuadrupedParams q;
  const auto pair = EvaluationPairs(gaps.map)[2];
  // flat weights: every foothold costs the same, so the nominal cell is taken, and it is in a trench
  const Execution flat = Execute(gaps, q, FlatWeights(), pair.first, pair.second);
  ASSERT_TRUE(flat.fell);
  const auto why = ExplainFall(gaps, q, FlatWeights(), flat);
  ASSERT_TRUE(why);
  EXPECT_EQ(why->chosen, flat.steps.back().step.nominal);
  ASSERT_TRUE(why->has_good);  // a firm cell was within reach
  EXPECT_FALSE(JudgeFoothold(q, gaps.map, flat.steps.back().step.pose, why->leg, why->best_good).bad);
  EXPECT_DOUBLE_EQ(why->chosen_cost, why->good_cost);  // a tie, broken towards the nominal
  EXPECT_TRUE(why->contributions.empty());
  // a walk that did not fall has nothing to explain
  const Eigen::VectorXd w = *LearnVariant(*training_, *demo_, HalVariant::kHierarchical, 60);
  EXPECT_FALSE(ExplainFall(gaps, q, w, Execute(gaps, q, w, pair.first, pair.second)));
  // a learned fall: the hole was the cheapest cell in reach, and the parts add up to the difference
  Eigen::VectorXd tilted = w;
  tilted[static_cast<Eigen::Index>(std::find(FeatureNames().begin(), FeatureNames().end(), "below_body") - FeatureNames().begin())] = 0;
  tilted[static_cast<Eigen::Index>(std::find(FeatureNames().begin(), FeatureNames().end(), "drop_r5") - FeatureNames().begin())] += 2.0;
  const Execution fell = Execute(gaps, q, tilted, pair.first, pair.second);
  ASSERT_TRUE(fell.fell) << "standing above a drop made dearer than the trench floor";
  const auto x = ExplainFall(gaps, q, tilted, fell);
  ASSERT_TRUE(x && x->has_good);
  EXPECT_LE(x->chosen_cost, x->good_cost + 1e-12);
  double sum = 0;
  for (const auto& [name, part] : x->contributions) sum += part;
  EXPECT_NEAR(sum, x->chosen_cost - x->good_cost, 0.01 * kNumFootFeatures);
  ASSERT_FALSE(x->contributions.empty());
  EXPECT_EQ(x->contributions.front().first, "drop_r5");  // the largest part
  EXPECT_LT(x->contributions.front().second, 0.0);       // the firm cell is the one above a drop
}

TEST_F(TrainingBoard, RunsOnTheLearnerThreadForTheLiveViews) {
  HalOptions o;
  o.iterations = 12;
  auto learner = HalLearner::Create(*BuildProblem(*training_, *demo_, o.path_loss), o);
  ASSERT_TRUE(learner);
  learners::LearnerRunner runner;
  runner.Start(std::move(learner).value());
  std::shared_ptr<const learners::LearnerSnapshot> snap = runner.Latest();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (snap->state != learners::RunnerState::kFinished && snap->state != learners::RunnerState::kFailed &&
         std::chrono::steady_clock::now() < deadline)
    snap = runner.WaitForNewer(snap->version, std::chrono::milliseconds(500));
  ASSERT_EQ(snap->state, learners::RunnerState::kFinished) << snap->status;
  EXPECT_EQ(snap->learner, "hal");
  ASSERT_EQ(snap->history.size(), 12u);
  EXPECT_EQ(snap->history.back()->objective_name, "hinge");
  EXPECT_EQ(snap->learned.weights.size(), kNumWeights);
  runner.Stop();
}

TEST_F(TrainingBoard, LearnerRejectsBadSetups) {
  HalOptions o;
  o.body_weight = 0;
  o.footstep_weight = 0;
  EXPECT_FALSE(HalLearner::Create(*BuildProblem(*training_, *demo_, 0.5), o));
  o = HalOptions{};
  o.rate = 0;
  EXPECT_FALSE(HalLearner::Create(*BuildProblem(*training_, *demo_, 0.5), o));
  Demonstration bad = *demo_;
  bad.body_path[0] = {-1.0, 2.0};
  EXPECT_FALSE(BuildProblem(*training_, bad, 0.5));
}

TEST(TerrainPresets, ShippedFilesEqualTheGenerator) {
  for (const std::string& name : PresetNames()) {
    SCOPED_TRACE(name);
    Result<HeightMap> shipped = LoadTerrain(kAssets + "/" + name + ".json");
    ASSERT_TRUE(shipped) << shipped.error().message;
    Result<HeightMap> generated = MakePreset(name);
    ASSERT_TRUE(generated);
    EXPECT_EQ(shipped->width, 256);
    EXPECT_EQ(shipped->heights, generated->heights);
    for (Protocol p : {Protocol::kLecture, Protocol::kWorstLabels}) {
      if (name != TrainingBoardOf(p)) continue;
      std::ifstream in(kAssets + "/" + DemonstrationFileOf(name));
      const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
      EXPECT_EQ(SerializeDemonstration(*MakeTrainingDemonstration(p, *generated, 1)), text);
    }
  }
  EXPECT_FALSE(MakePreset("moon"));
  EXPECT_EQ(TrainingPresetNames().size() + TestPresetNames().size(), PresetNames().size());
  // another seed draws another board
  EXPECT_NE(MakeTrainingBoard(Protocol::kLecture, 2)->heights, MakePreset("training-lecture")->heights);
  EXPECT_FALSE(MakeTrainingBoard(Protocol::kLecture, 0));
}

// The lecture's protocol (Kolter, Abbeel & Ng 2007; the lecture's "Experimental setup"): the robot
// walks straight across the board with fixed-spaced foot placements and about 20 of them are
// labelled, whatever their nominal foothold is; the body path is the teacher's best.
TEST(LectureProtocol, LabelsSitAtFixedSpacingAlongAStraightWalk) {
  const HeightMap board = *LoadTerrain(kAssets + "/training-lecture.json");
  const Demonstration demo = *LoadDemonstration(kAssets + "/training-lecture-demo.json", board);
  ASSERT_EQ(demo.labels.size(), 20u);
  ASSERT_EQ(demo.label_path.size(), 2u);
  EXPECT_EQ(demo.label_path[0].y, demo.label_path[1].y);  // straight across, west to east
  EXPECT_LT(demo.label_path[0].x, 0.5);
  EXPECT_GT(demo.label_path[1].x, 4.6);
  // the labels index the straight walk's stepping sequence, every 3rd step (76 walking steps), so
  // they go round the four legs
  const QuadrupedParams q;
  const auto steps = SteppingSequence(q, board, BodyPath(LabelWalk(demo)));
  std::array<int, 4> per_leg{};
  for (size_t n = 0; n < demo.labels.size(); ++n) {
    const FootstepLabel& l = demo.labels[n];
    ASSERT_LT(static_cast<size_t>(l.step), steps.size());
    EXPECT_EQ(steps[static_cast<size_t>(l.step)].nominal, l.nominal);
    EXPECT_EQ(steps[static_cast<size_t>(l.step)].leg, l.leg);
    ++per_leg[static_cast<size_t>(l.leg)];
    if (n > 0) EXPECT_EQ(l.step - demo.labels[n - 1].step, 3);
  }
  for (int count : per_leg) EXPECT_EQ(count, 5);
  // unlike the worst-labels protocol, most labelled nominal footholds are fine already
  int nominal_bad = 0;
  for (const FootstepLabel& l : demo.labels) {
    const NominalStep& st = steps[static_cast<size_t>(l.step)];
    nominal_bad += JudgeFoothold(q, board, st.pose, st.leg, st.nominal).bad ? 1 : 0;
  }
  EXPECT_LT(nominal_bad, 10);
  // the body path is the teacher's own, not the straight walk
  EXPECT_GT(demo.body_path.size(), 2u);
  // and survives a save and a load (label_path is optional in the file)
  const Result<Demonstration> again = ParseDemonstration(SerializeDemonstration(demo), "again.json", board);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->label_path.size(), 2u);
  Demonstration bad = demo;
  bad.label_path = {{1.0, 1.0}};
  EXPECT_FALSE(ValidateDemonstration(bad, board));
  bad.label_path = {{1.0, 1.0}, {99.0, 1.0}};
  EXPECT_FALSE(ValidateDemonstration(bad, board));
}

// What the lecture's labels teach: learned on the simple board, the hierarchical weights cross the
// boulder field of test-rocks, where the flat weights' nominal footholds land on rock flanks.
TEST(LectureProtocol, HierarchicalWeightsCrossRocksWhereFlatWeightsDoNot) {
  const TerrainModel board = TerrainModel::Build(*LoadTerrain(kAssets + "/training-lecture.json"));
  const Demonstration demo = *LoadDemonstration(kAssets + "/training-lecture-demo.json", board.map);
  const Eigen::VectorXd w = *LearnVariant(board, demo, HalVariant::kHierarchical, 60);
  const TerrainModel rocks = TerrainModel::Build(*LoadTerrain(kAssets + "/test-rocks.json"));
  const QuadrupedParams q;
  int learned_bad = 0, flat_bad = 0;
  for (const auto& [start, goal] : EvaluationPairs(rocks.map)) {
    const Execution learned = Execute(rocks, q, w, start, goal);
    EXPECT_TRUE(learned.success) << learned.failure;
    learned_bad += learned.bad_footholds;
    const Execution flat = Execute(rocks, q, FlatWeights(), start, goal);
    EXPECT_FALSE(flat.success);
    flat_bad += flat.bad_footholds;
  }
  EXPECT_LE(learned_bad, 5);
  EXPECT_GE(flat_bad, 50);
}

// HAL as registry entries: three variants with the workbench's parameters, each explaining its
// own iterations (no factory: the session builds HAL from the terrain's demonstration)
TEST(HalLearners, RegistersThreeVariantsWithTheirOwnTeachWords) {
  const learners::LearnerRegistry r = HalLearners();
  EXPECT_EQ(r.Ids(), "hal, hal-footsteps, hal-body");
  EXPECT_EQ(HalVariantOf("hal-body"), HalVariant::kBodyOnly);
  EXPECT_EQ(HalVariantOf("hal-footsteps"), HalVariant::kFootstepsOnly);
  EXPECT_EQ(HalVariantOf("hal"), HalVariant::kHierarchical);
  learners::IterationRecord rec;
  rec.iteration = 4;
  rec.weights = Eigen::VectorXd::Zero(2);
  rec.extras = {{"body_hinge", 0.5}, {"footstep_hinge", 0.25}, {"footstep_violations", 3}, {"alpha", 1}, {"grad_norm", 2}};
  for (const learners::LearnerInfo& info : r.All()) {
    SCOPED_TRACE(info.id);
    EXPECT_FALSE(static_cast<bool>(info.make));
    EXPECT_EQ(info.Param("iterations")->default_value, 150);
    EXPECT_EQ(info.Param("rate")->default_value, 2.0);
    EXPECT_EQ(info.Param("path_loss")->default_value, 0.5);
    const std::string text = info.explain(rec, nullptr, {"a", "b"}, Eigen::VectorXd());
    EXPECT_NE(text.find("Iteration 4: under w = (a +0, b +0)"), std::string::npos) << text;
    EXPECT_EQ(text.find("body hinge 0.5") != std::string::npos, info.id != "hal-footsteps") << text;
    EXPECT_EQ(text.find("footstep hinge 0.25") != std::string::npos, info.id != "hal-body") << text;
    EXPECT_NE(info.caption(rec, nullptr).find("subgradient step α = 1"), std::string::npos);
    EXPECT_FALSE(info.random_first_iteration);
    EXPECT_EQ(info.step, learners::FeatureSpaceStep::kNewMu);
  }
  EXPECT_FALSE(learners::MakeLearner(*r.Find("hal"), {}, learners::LearningProblem{}).ok());
}

}  // namespace
}  // namespace apprentice::tasks::terrain
