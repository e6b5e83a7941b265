// Policies: each kind learns small problems a constant policy cannot solve, kNN against a
// brute-force neighbour search, ensemble doubt against a hand computation, seeded bootstraps,
// Save → Load identity for every kind, and the failures a user can meet (empty data, stop).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <unistd.h>

#include <Eigen/QR>

#include "engine/imitation/policy.h"
#include "engine/rng.h"

namespace apprentice::imitation {
namespace {

const std::vector<std::string> kKinds{"tabular", "linear-softmax", "knn", "mlp"};

ActionSpace DiscreteSpace(int n) {
  ActionSpace s;
  s.discrete = n;
  for (int i = 0; i < n; ++i) s.names.push_back("a" + std::to_string(i));
  return s;
}

ActionSpace ContinuousSpace(int dims) {
  ActionSpace s;
  for (int i = 0; i < dims; ++i) s.names.push_back("u" + std::to_string(i));
  s.low = Eigen::VectorXd::Constant(dims, -100);
  s.high = Eigen::VectorXd::Constant(dims, 100);
  return s;
}

Dataset Empty(const ActionSpace& space, int d) {
  Dataset data;
  data.actions = space;
  for (int i = 0; i < d; ++i) data.observation_names.push_back("o" + std::to_string(i));
  return data;
}

void AddDiscrete(Dataset* data, Eigen::VectorXd o, int a) {
  Sample s;
  s.observation = std::move(o);
  s.action.index = a;
  data->samples.push_back(s);
}

void AddContinuous(Dataset* data, Eigen::VectorXd o, Eigen::VectorXd a) {
  Sample s;
  s.observation = std::move(o);
  s.action.value = std::move(a);
  data->samples.push_back(s);
}

// Three bands along x (class 0 left, 1 middle, 2 right), y is noise; the bands are separated
// by gaps of 0.4 so every kind, linear included, can be exact. The observations repeat on a grid,
// so the tabular policy sees each state several times.
Dataset Bands() {
  Dataset data = Empty(DiscreteSpace(3), 2);
  for (int rep = 0; rep < 3; ++rep)
    for (int i = 0; i < 12; ++i)
      for (int j = 0; j < 4; ++j) {
        const int band = i / 4;
        const double x = band * 1.4 + (i % 4) * 0.2;  // 0, .2, .4, .6 | 1.4 … | 2.8 …
        AddDiscrete(&data, Eigen::Vector2d(x, 0.3 * j), band);
      }
  return data;
}

// XOR of the signs of x and y: no linear policy can get it right, an MLP and kNN can.
Dataset Xor(int n, uint64_t seed) {
  Dataset data = Empty(DiscreteSpace(2), 2);
  engine::Rng rng(seed);
  for (int i = 0; i < n; ++i) {
    double x = rng.Uniform() * 2 - 1, y = rng.Uniform() * 2 - 1;
    x += x > 0 ? 0.2 : -0.2;
    y += y > 0 ? 0.2 : -0.2;
    AddDiscrete(&data, Eigen::Vector2d(x, y), (x > 0) != (y > 0) ? 1 : 0);
  }
  return data;
}

// a = (2x − y + 0.5, x + 3y) on random points: linear, 2 action components.
Dataset LinearTarget(int n, uint64_t seed) {
  Dataset data = Empty(ContinuousSpace(2), 2);
  engine::Rng rng(seed);
  for (int i = 0; i < n; ++i) {
    const double x = rng.Uniform() * 4 - 2, y = rng.Uniform() * 10;
    AddContinuous(&data, Eigen::Vector2d(x, y), Eigen::Vector2d(2 * x - y + 0.5, x + 3 * y));
  }
  return data;
}

// a = sin(2x) + y² on [-1.5, 1.5] × [-1, 1]: smooth, non-linear.
Dataset CurvedTarget(int n, uint64_t seed) {
  Dataset data = Empty(ContinuousSpace(1), 2);
  engine::Rng rng(seed);
  for (int i = 0; i < n; ++i) {
    const double x = rng.Uniform() * 3 - 1.5, y = rng.Uniform() * 2 - 1;
    AddContinuous(&data, Eigen::Vector2d(x, y), Eigen::VectorXd::Constant(1, std::sin(2 * x) + y * y));
  }
  return data;
}

std::unique_ptr<Policy> Make(const std::string& kind, const Dataset& data, PolicySpec spec = {}) {
  spec.kind = kind;
  Result<std::unique_ptr<Policy>> p = MakePolicy(spec, data.actions, static_cast<int>(data.observation_names.size()));
  EXPECT_TRUE(p.ok()) << (p.ok() ? "" : p.error().message);
  return p.ok() ? std::move(*p) : nullptr;
}

std::unique_ptr<Policy> Trained(const std::string& kind, const Dataset& data, PolicySpec spec = {}, uint64_t seed = 1) {
  std::unique_ptr<Policy> p = Make(kind, data, spec);
  FitOptions options;
  options.seed = seed;
  Result<FitReport> r = p->Fit(data, options);
  EXPECT_TRUE(r.ok()) << kind << ": " << (r.ok() ? "" : r.error().message);
  return p;
}

double Accuracy(const Policy& p, const Dataset& data) {
  int right = 0;
  for (const Sample& s : data.samples) right += p.Act(s.observation).index == s.action.index;
  return static_cast<double>(right) / data.size();
}

double MeanSquared(const Policy& p, const Dataset& data) {
  double sum = 0;
  for (const Sample& s : data.samples) sum += (p.Output(s.observation) - s.action.value).squaredNorm();
  return sum / data.size();
}

// What the best constant policy scores (the labels' total variance).
double ConstantMeanSquared(const Dataset& data) {
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(data.samples[0].action.value.size());
  for (const Sample& s : data.samples) mean += s.action.value;
  mean /= data.size();
  double sum = 0;
  for (const Sample& s : data.samples) sum += (s.action.value - mean).squaredNorm();
  return sum / data.size();
}

TEST(ImitationPolicy, EveryKindIsExactOnSeparableBands) {
  const Dataset data = Bands();
  for (const std::string& kind : kKinds) {
    PolicySpec spec;
    spec.k = 3;
    spec.learning_rate = 1e-2;
    const auto p = Trained(kind, data, spec);
    EXPECT_EQ(Accuracy(*p, data), 1.0) << kind;  // a constant policy gets 1/3
    const Eigen::VectorXd probabilities = p->Output(data.samples[5].observation);
    EXPECT_NEAR(probabilities.sum(), 1.0, 1e-9) << kind;
    EXPECT_TRUE((probabilities.array() >= 0).all()) << kind;
  }
}

TEST(ImitationPolicy, MlpAndKnnLearnXorAndLinearCannot) {
  const Dataset train = Xor(400, 3), test = Xor(200, 4);
  PolicySpec spec;
  spec.learning_rate = 1e-2;
  spec.epochs = 200;
  EXPECT_GE(Accuracy(*Trained("mlp", train, spec), test), 0.97);
  EXPECT_GE(Accuracy(*Trained("knn", train, spec), test), 0.97);
  EXPECT_LE(Accuracy(*Trained("linear-softmax", train, spec), test), 0.8);
}

TEST(ImitationPolicy, TabularCountsAndFallsBackToTheDataSetFrequencies) {
  Dataset data = Empty(DiscreteSpace(3), 2);
  const Eigen::Vector2d a(0, 0), b(1, 0);
  for (int i : {0, 0, 2}) AddDiscrete(&data, a, i);   // state a: 2/3 for action 0
  for (int i : {1, 2, 2, 2}) AddDiscrete(&data, b, i);  // state b: 3/4 for action 2
  const auto p = Trained("tabular", data);
  EXPECT_TRUE(p->Output(a).isApprox(Eigen::Vector3d(2.0 / 3, 0, 1.0 / 3)));
  EXPECT_TRUE(p->Output(b).isApprox(Eigen::Vector3d(0, 0.25, 0.75)));
  EXPECT_EQ(p->Act(a).index, 0);
  // unseen: the frequencies over all 7 samples
  EXPECT_TRUE(p->Output(Eigen::Vector2d(5, 5)).isApprox(Eigen::Vector3d(2.0 / 7, 1.0 / 7, 4.0 / 7)));
}

TEST(ImitationPolicy, LinearRidgeMatchesLeastSquares) {
  const Dataset data = LinearTarget(60, 5);
  PolicySpec spec;
  spec.l2 = 0;
  const auto p = Trained("linear-softmax", data, spec);
  // reference: ordinary least squares on the raw [x, y, 1] by QR (standardising does not change it)
  Eigen::MatrixXd x(data.size(), 3), y(data.size(), 2);
  for (int i = 0; i < data.size(); ++i) {
    x.row(i) << data.samples[i].observation.transpose(), 1.0;
    y.row(i) = data.samples[i].action.value.transpose();
  }
  const Eigen::MatrixXd beta = x.colPivHouseholderQr().solve(y);
  for (const Eigen::Vector2d& o : {Eigen::Vector2d(0.3, 4), Eigen::Vector2d(-5, 20)}) {
    const Eigen::Vector3d row(o.x(), o.y(), 1);
    EXPECT_TRUE(p->Output(o).isApprox(beta.transpose() * row, 1e-8)) << p->Output(o).transpose();
  }
  EXPECT_LT(MeanSquared(*p, data), 1e-12 * ConstantMeanSquared(data));
}

// Softmax regression is convex: at its minimum the gradient of
//   f(W) = (1/n) Σ −log softmax(W [z_i; 1])_{a_i} + (l2/2) ‖W without bias‖²
// vanishes. The gradient is recomputed here from the saved weights and standardisation.
TEST(ImitationPolicy, LinearSoftmaxReachesTheRegularisedOptimum) {
  Dataset data = Empty(DiscreteSpace(3), 2);
  engine::Rng rng(21);
  for (int i = 0; i < 300; ++i) {  // overlapping classes: the optimum is finite and unique
    const int a = static_cast<int>(rng.UniformInt(3));
    AddDiscrete(&data, Eigen::Vector2d(a + 2 * rng.Uniform(), 5 * rng.Uniform() - a), a);
  }
  PolicySpec spec;
  spec.l2 = 1e-2;
  const auto p = Trained("linear-softmax", data, spec);
  const engine::Json json = p->Save();
  Eigen::MatrixXd w(3, 3);
  Eigen::Vector2d mean, scale;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) w(r, c) = json["weights"][r][c].get<double>();
  for (int c = 0; c < 2; ++c) {
    mean[c] = json["standardize"]["mean"][c].get<double>();
    scale[c] = json["standardize"]["scale"][c].get<double>();
  }
  Eigen::MatrixXd gradient = Eigen::MatrixXd::Zero(3, 3);
  for (const Sample& s : data.samples) {
    Eigen::Vector3d x;
    x << (s.observation - mean).cwiseQuotient(scale), 1.0;
    Eigen::Vector3d logits = w * x;
    Eigen::Vector3d prob = (logits.array() - logits.maxCoeff()).exp();
    prob /= prob.sum();
    prob[s.action.index] -= 1;
    gradient += prob * x.transpose() / data.size();
  }
  gradient.leftCols(2) += spec.l2 * w.leftCols(2);
  EXPECT_LT(gradient.cwiseAbs().maxCoeff(), 1e-6) << gradient;
  EXPECT_GT(w.leftCols(2).norm(), 0.1);  // not the zero start
}

TEST(ImitationPolicy, EveryKindFitsARegressionTargetBetterThanAConstant) {
  const Dataset train = CurvedTarget(600, 7), test = CurvedTarget(200, 8);
  const double constant = ConstantMeanSquared(test);
  PolicySpec spec;
  spec.learning_rate = 1e-2;
  spec.epochs = 300;
  // a smooth target: the MLP and kNN get close; the linear policy fits the linear part only
  EXPECT_LT(MeanSquared(*Trained("mlp", train, spec), test), 0.02 * constant);
  EXPECT_LT(MeanSquared(*Trained("knn", train, spec), test), 0.05 * constant);
  EXPECT_LT(MeanSquared(*Trained("linear-softmax", train, spec), test), 0.6 * constant);  // measured 0.50
  // tabular: exact on repeated states, the mean label per state
  Dataset grid = Empty(ContinuousSpace(1), 1);
  for (int i = 0; i < 5; ++i)
    for (double noise : {-0.5, 0.5}) AddContinuous(&grid, Eigen::VectorXd::Constant(1, i), Eigen::VectorXd::Constant(1, i * i + noise));
  const auto tabular = Trained("tabular", grid);
  for (int i = 0; i < 5; ++i) EXPECT_DOUBLE_EQ(tabular->Output(Eigen::VectorXd::Constant(1, i))[0], i * i);
}

// Brute force: standardise with the population standard deviation, sort all distances.
Eigen::VectorXd BruteForceKnn(const Dataset& data, const Eigen::VectorXd& query, int k) {
  const Eigen::MatrixXd x = data.Observations();
  const Eigen::RowVectorXd mean = x.colwise().mean();
  const Eigen::RowVectorXd sd = ((x.rowwise() - mean).array().square().colwise().sum() / x.rows()).sqrt();
  std::vector<std::pair<double, int>> d;
  for (int i = 0; i < x.rows(); ++i) {
    const Eigen::RowVectorXd zi = (x.row(i) - mean).cwiseQuotient(sd);
    const Eigen::RowVectorXd zq = (query.transpose() - mean).cwiseQuotient(sd);
    d.emplace_back((zi - zq).squaredNorm(), i);
  }
  std::sort(d.begin(), d.end());
  Eigen::VectorXd sum = ActionVector(data.samples[0].action, data.actions) * 0;
  for (int j = 0; j < k; ++j) sum += ActionVector(data.samples[d[j].second].action, data.actions);
  return sum / k;
}

TEST(ImitationPolicy, KnnAgreesWithBruteForceNeighbours) {
  engine::Rng rng(11);
  Dataset continuous = Empty(ContinuousSpace(2), 3), discrete = Empty(DiscreteSpace(4), 3);
  for (int i = 0; i < 300; ++i) {
    // components on very different scales: without standardisation the neighbours would differ
    const Eigen::Vector3d o(rng.Uniform(), 1000 * rng.Uniform(), 0.001 * rng.Uniform());
    AddContinuous(&continuous, o, Eigen::Vector2d(rng.Uniform(), rng.Uniform() * 5));
    AddDiscrete(&discrete, o, static_cast<int>(rng.UniformInt(4)));
  }
  PolicySpec spec;
  spec.k = 7;
  const auto pc = Trained("knn", continuous, spec), pd = Trained("knn", discrete, spec);
  for (int q = 0; q < 100; ++q) {
    const Eigen::Vector3d o(rng.Uniform() * 1.2 - 0.1, 1000 * rng.Uniform(), 0.001 * rng.Uniform());
    EXPECT_TRUE(pc->Output(o).isApprox(BruteForceKnn(continuous, o, 7), 1e-12)) << "query " << q;
    EXPECT_TRUE(pd->Output(o).isApprox(BruteForceKnn(discrete, o, 7), 1e-12)) << "query " << q;
  }
}

TEST(ImitationPolicy, EnsembleDoubtIsTheNormOfTheMembersVariances) {
  const Dataset data = LinearTarget(40, 9);
  PolicySpec spec;
  spec.kind = "knn";
  spec.k = 3;
  spec.members = 4;
  Result<std::unique_ptr<EnsemblePolicy>> made = MakeEnsemble(spec, data.actions, 2);
  ASSERT_TRUE(made.ok()) << made.error().message;
  EnsemblePolicy& e = **made;
  ASSERT_TRUE(e.Fit(data, {}).ok());
  ASSERT_EQ(e.Members(), 4);
  const Eigen::Vector2d o(0.1, 3.0);
  // by hand from the members' outputs: mean, variances with divisor M, Euclidean norm
  std::vector<Eigen::VectorXd> y;
  for (int j = 0; j < 4; ++j) y.push_back(e.Member(j).Output(o));
  Eigen::Vector2d mean = (y[0] + y[1] + y[2] + y[3]) / 4;
  double v0 = 0, v1 = 0;
  for (const auto& yj : y) {
    v0 += (yj[0] - mean[0]) * (yj[0] - mean[0]) / 4;
    v1 += (yj[1] - mean[1]) * (yj[1] - mean[1]) / 4;
  }
  EXPECT_GT(v0 + v1, 0.0);  // bootstraps differ
  EXPECT_TRUE(e.Output(o).isApprox(mean, 1e-14));
  EXPECT_NEAR(e.Doubt(o), std::sqrt(v0 * v0 + v1 * v1), 1e-14);
}

TEST(ImitationPolicy, EnsembleDoubtOfHandWrittenMembers) {
  // three tabular members that answer [1, 0], [0, 1] and [1, 1] in the one state
  engine::Json member = {{"format", "apprentice-policy"}, {"version", 1}, {"kind", "tabular"},
                         {"actions", {{"discrete", 0}, {"names", {"u", "v"}}, {"low", {-9, -9}}, {"high", {9, 9}}}},
                         {"observation_size", 1}, {"trained", true}, {"fallback", {0, 0}}};
  engine::Json ensemble = member;
  ensemble["kind"] = "ensemble";
  ensemble["member_count"] = 3;
  ensemble["prototype"] = member;
  ensemble["prototype"]["trained"] = false;
  ensemble["trained"] = true;
  for (const auto& out : {std::vector<double>{1, 0}, {0, 1}, {1, 1}}) {
    member["states"] = engine::Json::array({{{"observation", {0.0}}, {"output", out}}});
    ensemble["members"].push_back(member);
  }
  Result<std::unique_ptr<Policy>> loaded = LoadPolicy(ensemble);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  const auto* e = dynamic_cast<const EnsemblePolicy*>(loaded->get());
  ASSERT_NE(e, nullptr);
  // mean (2/3, 2/3); each variance ((1/3)² + (2/3)² + (1/3)²) / 3 = 2/9; ‖(2/9, 2/9)‖ = 2√2/9
  const Eigen::VectorXd o = Eigen::VectorXd::Zero(1);
  EXPECT_TRUE(e->Output(o).isApprox(Eigen::Vector2d(2.0 / 3, 2.0 / 3), 1e-15));
  EXPECT_NEAR(e->Doubt(o), 2 * std::sqrt(2.0) / 9, 1e-15);
}

TEST(ImitationPolicy, BootstrapsAreDeterministicBySeed) {
  const Dataset data = Bands();
  for (const std::string kind : {"linear-softmax", "mlp"}) {
    PolicySpec spec;
    spec.kind = kind;
    spec.members = 3;
    spec.epochs = 20;
    auto make = [&](uint64_t seed) {
      Result<std::unique_ptr<EnsemblePolicy>> e = MakeEnsemble(spec, data.actions, 2);
      FitOptions options;
      options.seed = seed;
      EXPECT_TRUE((*e)->Fit(data, options).ok());
      return std::move(*e);
    };
    const auto a = make(5), b = make(5), c = make(6);
    const Eigen::Vector2d o(1.0, 0.5);
    for (int j = 0; j < 3; ++j) EXPECT_EQ(a->Member(j).Output(o), b->Member(j).Output(o)) << kind;
    EXPECT_EQ(a->Save().dump(), b->Save().dump()) << kind;
    EXPECT_NE(a->Member(0).Output(o), c->Member(0).Output(o)) << kind;
    EXPECT_NE(a->Member(0).Output(o), a->Member(1).Output(o)) << kind;  // different resamples
  }
}

TEST(ImitationPolicy, SaveThenLoadAnswersIdenticallyForEveryKind) {
  const std::string dir = (std::filesystem::temp_directory_path() / ("apprentice_policy_" + std::to_string(::getpid()))).string();
  std::filesystem::create_directories(dir);
  engine::Rng rng(13);
  for (const Dataset& data : {Bands(), CurvedTarget(100, 2)}) {
    for (int members : {1, 3}) {
      for (const std::string& kind : kKinds) {
        PolicySpec spec;
        spec.members = members;
        spec.epochs = 10;
        spec.hidden = 8;
        const auto p = Trained(kind, data, spec);
        const std::string path = dir + "/" + kind + std::to_string(members) + ".json";
        ASSERT_TRUE(SavePolicyFile(*p, path).ok());
        Result<std::unique_ptr<Policy>> back = LoadPolicyFile(path);
        ASSERT_TRUE(back.ok()) << back.error().message;
        EXPECT_EQ((*back)->Kind(), members > 1 ? "ensemble" : kind);
        for (int q = 0; q < 20; ++q) {
          // training points (tabular hits) and random points (tabular falls back)
          const Eigen::VectorXd o =
              q % 2 ? data.samples[q].observation : Eigen::VectorXd(Eigen::Vector2d(rng.Uniform() * 3, rng.Uniform()));
          EXPECT_EQ(p->Output(o), (*back)->Output(o)) << kind << " × " << members;
        }
        if (members > 1) {
          const auto& e = dynamic_cast<const EnsemblePolicy&>(**back);
          const Eigen::Vector2d o(0.5, 0.5);
          EXPECT_EQ(dynamic_cast<const EnsemblePolicy&>(*p).Doubt(o), e.Doubt(o));
        }
      }
    }
  }
}

TEST(ImitationPolicy, EmptyDataSetFailsClearlyForEveryKind) {
  const Dataset empty = Empty(DiscreteSpace(3), 2);
  for (const std::string& kind : kKinds) {
    for (int members : {1, 2}) {
      PolicySpec spec;
      spec.members = members;
      auto p = Make(kind, empty, spec);
      Result<FitReport> r = p->Fit(empty, {});
      ASSERT_FALSE(r.ok()) << kind;
      EXPECT_NE(r.error().message.find("empty"), std::string::npos) << r.error().message;
      EXPECT_NE(r.error().message.find(kind), std::string::npos) << r.error().message;
      EXPECT_FALSE(p->Fitted());
    }
  }
}

TEST(ImitationPolicy, MismatchedDataIsRefused) {
  Dataset data = Bands();
  auto p = Make("mlp", data);
  data.samples[4].observation = Eigen::Vector3d(1, 2, 3);
  Result<FitReport> r = p->Fit(data, {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("sample 4"), std::string::npos) << r.error().message;
  data = Bands();
  data.samples[2].action.index = 7;
  r = p->Fit(data, {});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("sample 2"), std::string::npos) << r.error().message;
}

TEST(ImitationPolicy, StopRequestAbortsFit) {
  const Dataset data = Bands();
  std::stop_source source;
  source.request_stop();
  for (const std::string& kind : kKinds) {
    for (int members : {1, 3}) {
      PolicySpec spec;
      spec.members = members;
      auto p = Make(kind, data, spec);
      FitOptions options;
      options.stop = source.get_token();
      Result<FitReport> r = p->Fit(data, options);
      ASSERT_FALSE(r.ok()) << kind;
      EXPECT_NE(r.error().message.find("stopped"), std::string::npos) << r.error().message;
    }
  }
}

TEST(ImitationPolicy, ValidationFractionHoldsOutAndReportsProgress) {
  const Dataset data = CurvedTarget(200, 3);
  for (const std::string kind : {"linear-softmax", "knn", "mlp"}) {
    PolicySpec spec;
    spec.epochs = 5;
    auto p = Make(kind, data, spec);
    FitOptions options;
    options.validation_fraction = 0.25;
    std::vector<double> fractions;
    options.progress = [&](double f, double loss) {
      fractions.push_back(f);
      EXPECT_TRUE(std::isfinite(loss));
    };
    Result<FitReport> r = p->Fit(data, options);
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(r->samples, 150) << kind;
    EXPECT_TRUE(std::isfinite(r->validation_loss)) << kind;
    EXPECT_GT(r->validation_loss, 0.0) << kind;
    ASSERT_FALSE(fractions.empty()) << kind;
    EXPECT_DOUBLE_EQ(fractions.back(), 1.0) << kind;
    EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end())) << kind;
    Result<FitReport> all = p->Fit(data, {});
    ASSERT_TRUE(all.ok());
    EXPECT_TRUE(std::isnan(all->validation_loss)) << kind;
    EXPECT_EQ(all->samples, 200);
  }
}

TEST(ImitationPolicy, BadSpecsAndFilesAreRefused) {
  const ActionSpace space = DiscreteSpace(3);
  PolicySpec spec;
  spec.kind = "forest";
  EXPECT_FALSE(MakePolicy(spec, space, 2).ok());
  spec.kind = "knn";
  spec.k = 0;
  EXPECT_FALSE(MakePolicy(spec, space, 2).ok());
  spec.k = 3;
  spec.members = 1;
  EXPECT_FALSE(MakeEnsemble(spec, space, 2).ok());

  const auto p = Trained("linear-softmax", Bands());
  engine::Json json = p->Save();
  json["weights"][1] = engine::Json::array({1.0});
  Result<std::unique_ptr<Policy>> r = LoadPolicy(json);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("/weights/1"), std::string::npos) << r.error().message;
  json = p->Save();
  json["kind"] = "forest";
  r = LoadPolicy(json);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("/kind"), std::string::npos) << r.error().message;
}

TEST(ImitationPolicy, UntrainedPolicyAnswersUniformly) {
  const auto p = Make("mlp", Bands());
  EXPECT_FALSE(p->Fitted());
  EXPECT_TRUE(p->Output(Eigen::Vector2d(1, 1)).isApprox(Eigen::Vector3d::Constant(1.0 / 3)));
}

}  // namespace
}  // namespace apprentice::imitation
