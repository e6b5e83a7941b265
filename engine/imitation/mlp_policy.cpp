// A small multilayer perceptron, trained with libtorch: standardised input → Linear(d, h) → ReLU →
// Linear(h, h) → ReLU → Linear(h, out). Continuous actions: mean squared error on the action
// vector; discrete actions: cross-entropy on the logits, Output = softmax probabilities. Adam
// (Kingma & Ba 2015) with weight decay l2, minibatches of 64 in a seeded shuffle, torch's default
// initialisation drawn after torch::manual_seed(seed).
//
// Queries do not go through torch: after training, the weights (trained in float32, so exactly
// representable as doubles) are copied into Eigen matrices and Output evaluates the same network
// in double precision. A query is then a few microseconds, allocation-light, safe to call from any
// thread (the Policy contract), and a reloaded policy (weights saved as doubles) answers
// bit-identically. <torch/torch.h> is included in this file only (it costs ≈ 25 s to compile).
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>

#include "engine/assert.h"
#include "engine/imitation/policy_parts.h"
#include "engine/rng.h"

namespace apprentice::imitation::detail {
namespace {

using engine::Json;
using engine::JsonCursor;

constexpr int kBatch = 64;
// Default length of training: about 1,000 Adam steps whatever the data set's size (at least 5 and
// at most 200 epochs), so retraining in a DAgger loop costs about the same each iteration. For an
// ensemble of 5 on 2,000 samples of 16 rays that is ≈ 3 s on this machine (bench/imitation_bench).
constexpr int kDefaultSteps = 1000;
constexpr int kMinDefaultEpochs = 5, kMaxDefaultEpochs = 200;

int DefaultEpochs(int64_t samples) {
  const int64_t batches = (samples + kBatch - 1) / kBatch;
  return static_cast<int>(std::clamp<int64_t>((kDefaultSteps + batches - 1) / batches, kMinDefaultEpochs, kMaxDefaultEpochs));
}

// torch::manual_seed sets the global generator that module initialisation draws from, so
// seeding and constructing happen under one lock: two Fits on two threads stay reproducible.
std::mutex& TorchSeedMutex() {
  static std::mutex m;
  return m;
}

void UseOneTorchThread() {
  static std::once_flag once;
  // the learner thread is the parallelism; intra-op threads would only contend on 2 cores
  std::call_once(once, [] { torch::set_num_threads(1); });
}

Eigen::MatrixXd ToEigen(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kFloat64).contiguous();
  const int64_t rows = c.size(0), cols = c.dim() > 1 ? c.size(1) : 1;
  Eigen::MatrixXd m(rows, cols);
  const double* p = c.data_ptr<double>();
  for (int64_t r = 0; r < rows; ++r)
    for (int64_t k = 0; k < cols; ++k) m(r, k) = p[r * cols + k];
  return m;
}

torch::Tensor ToTorch(const Eigen::MatrixXd& m) {
  torch::Tensor t = torch::empty({m.rows(), m.cols()}, torch::kFloat32);
  float* p = t.data_ptr<float>();
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index k = 0; k < m.cols(); ++k) p[r * m.cols() + k] = static_cast<float>(m(r, k));
  return t;
}

class MlpPolicy final : public Policy {
 public:
  MlpPolicy(ActionSpace space, int observation_size, int hidden, double learning_rate, double l2, int epochs)
      : Policy(std::move(space)),
        observation_size_(observation_size),
        hidden_(hidden),
        learning_rate_(learning_rate),
        l2_(l2),
        epochs_(epochs) {}

  std::string Kind() const override { return "mlp"; }
  bool Fitted() const override { return fitted_; }
  std::unique_ptr<Policy> Fresh() const override {
    return std::make_unique<MlpPolicy>(actions_, observation_size_, hidden_, learning_rate_, l2_, epochs_);
  }

  Result<FitReport> Fit(const Dataset& data, const FitOptions& options) override {
    if (Status s = CheckFitData(Kind(), data, actions_, observation_size_); !s) return s.error();
    try {
      return Train(data, options);
    } catch (const std::exception& e) {  // c10::Error derives from std::exception
      return Error{"fitting the mlp policy failed in libtorch: " + std::string(e.what()).substr(0, 300)};
    }
  }

  Eigen::VectorXd Output(const Eigen::VectorXd& observation) const override {
    APPRENTICE_ASSERT(observation.size() == observation_size_);
    if (!fitted_) return UntrainedOutput(actions_);
    const Eigen::VectorXd z = standardizer_.Apply(observation);
    const Eigen::VectorXd h1 = (w_[0] * z + b_[0]).cwiseMax(0.0);
    const Eigen::VectorXd h2 = (w_[1] * h1 + b_[1]).cwiseMax(0.0);
    const Eigen::VectorXd out = w_[2] * h2 + b_[2];
    return actions_.Discrete() ? Softmax(out) : out;
  }

  Json Save() const override {
    Json j = PolicyHeader(Kind(), actions_, observation_size_);
    j["hidden"] = hidden_;
    j["learning_rate"] = learning_rate_;
    j["l2"] = l2_;
    j["epochs"] = epochs_;
    j["trained"] = fitted_;
    if (!fitted_) return j;
    j["standardize"] = standardizer_.Save();
    Json layers = Json::array();
    for (int l = 0; l < 3; ++l) layers.push_back(Json{{"weight", MatrixJson(w_[l])}, {"bias", VectorJson(b_[l])}});
    j["layers"] = std::move(layers);
    return j;
  }

  void Load(const JsonCursor& json) {
    if (!json["trained"].Bool()) return;
    standardizer_ = Standardizer::Load(json["standardize"], observation_size_);
    const JsonCursor layers = json["layers"];
    if (layers.ArraySize() != 3) layers.Fail("an array of 3 layers");
    const int sizes[4] = {observation_size_, hidden_, hidden_, OutputSize()};
    for (int l = 0; l < 3; ++l) {
      const JsonCursor layer = layers.At(static_cast<size_t>(l));
      w_[l] = LoadMatrix(layer["weight"], sizes[l + 1], sizes[l]);
      b_[l] = LoadVector(layer["bias"], sizes[l + 1]);
    }
    fitted_ = true;
  }

 private:
  int OutputSize() const { return actions_.Discrete() ? actions_.discrete : actions_.Dimensions(); }

  Result<FitReport> Train(const Dataset& data, const FitOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    UseOneTorchThread();
    const Split split = SplitSamples(data.size(), options.validation_fraction, options.seed);
    const Eigen::MatrixXd raw = ObservationRows(data, split.train);
    Standardizer standardizer = Standardizer::Fit(raw);
    const torch::Tensor x = ToTorch(standardizer.ApplyRows(raw));
    torch::Tensor y;
    if (actions_.Discrete()) {
      y = torch::empty({static_cast<int64_t>(split.train.size())}, torch::kInt64);
      for (size_t i = 0; i < split.train.size(); ++i)
        y[static_cast<int64_t>(i)] = data.samples[static_cast<size_t>(split.train[i])].action.index;
    } else {
      y = ToTorch(LabelRows(data, split.train));
    }

    torch::nn::Sequential net;
    {
      std::lock_guard<std::mutex> lock(TorchSeedMutex());
      torch::manual_seed(options.seed);
      net = torch::nn::Sequential(torch::nn::Linear(observation_size_, hidden_), torch::nn::ReLU(),
                                  torch::nn::Linear(hidden_, hidden_), torch::nn::ReLU(),
                                  torch::nn::Linear(hidden_, OutputSize()));
    }
    torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(learning_rate_).weight_decay(l2_));

    const int64_t n = x.size(0);
    const int epochs = options.epochs > 0 ? options.epochs : (epochs_ > 0 ? epochs_ : DefaultEpochs(n));
    std::vector<int64_t> order(static_cast<size_t>(n));
    for (int64_t i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
    engine::Rng shuffle(options.seed ^ 0xa5a5a5a5a5a5a5a5ull);
    double epoch_loss = 0.0;
    for (int epoch = 0; epoch < epochs; ++epoch) {
      if (options.stop.stop_requested()) return Stopped(Kind());
      for (int64_t i = n - 1; i > 0; --i)
        std::swap(order[static_cast<size_t>(i)], order[static_cast<size_t>(shuffle.UniformInt(i + 1))]);
      const torch::Tensor permutation = torch::from_blob(order.data(), {n}, torch::kInt64);
      double sum = 0.0;
      for (int64_t begin = 0; begin < n; begin += kBatch) {
        const torch::Tensor rows = permutation.slice(0, begin, std::min(n, begin + kBatch));
        const torch::Tensor out = net->forward(x.index_select(0, rows));
        const torch::Tensor target = y.index_select(0, rows);
        const torch::Tensor loss = actions_.Discrete() ? torch::nn::functional::cross_entropy(out, target)
                                                       : torch::mse_loss(out, target);
        adam.zero_grad();
        loss.backward();
        adam.step();
        sum += loss.item<double>() * static_cast<double>(rows.size(0));
      }
      epoch_loss = sum / static_cast<double>(n);
      if (options.progress) options.progress(static_cast<double>(epoch + 1) / epochs, epoch_loss);
    }

    int layer = 0;
    for (const auto& module : net->children()) {
      if (auto* linear = module->as<torch::nn::LinearImpl>()) {
        w_[layer] = ToEigen(linear->weight);
        b_[layer] = ToEigen(linear->bias).col(0);
        ++layer;
      }
    }
    APPRENTICE_ASSERT(layer == 3);
    standardizer_ = std::move(standardizer);
    fitted_ = true;
    FitReport report;
    report.epochs = epochs;
    report.samples = static_cast<int>(split.train.size());
    report.training_loss = MeanSquaredError(*this, data, split.train);
    report.validation_loss = MeanSquaredError(*this, data, split.validation);
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  }

  int observation_size_;
  int hidden_;
  double learning_rate_;
  double l2_;
  int epochs_;
  bool fitted_ = false;
  Standardizer standardizer_;
  Eigen::MatrixXd w_[3];  ///< layer l: out × in
  Eigen::VectorXd b_[3];
};

}  // namespace

std::unique_ptr<Policy> MakeMlp(const ActionSpace& space, int observation_size, int hidden, double learning_rate,
                                double l2, int epochs) {
  return std::make_unique<MlpPolicy>(space, observation_size, hidden, learning_rate, l2, epochs);
}

std::unique_ptr<Policy> LoadMlp(const JsonCursor& json, const ActionSpace& space, int observation_size) {
  const int hidden = static_cast<int>(json["hidden"].Int(1, kMaxHidden));
  const double learning_rate = json["learning_rate"].Number(1e-12, 1e6);
  const double l2 = json["l2"].Number(0, 1e12);
  const int epochs = static_cast<int>(json["epochs"].Int(0, kMaxEpochs));
  auto policy = std::make_unique<MlpPolicy>(space, observation_size, hidden, learning_rate, l2, epochs);
  policy->Load(json);
  return policy;
}

}  // namespace apprentice::imitation::detail
