// A small multilayer perceptron: standardised input → Linear(d, h) → ReLU → Linear(h, h) → ReLU →
// Linear(h, out). Continuous actions: mean squared error on the action vector; discrete actions:
// cross-entropy on the logits, Output = softmax probabilities. Trained with libtorch (Adam with
// weight decay l2, minibatches of 64 in a seeded shuffle, torch's default initialisation drawn
// after torch::manual_seed(seed)) in the separately loaded module torch_module.cpp, so that only
// a process that trains an MLP pays libtorch's start-up (torch_trainer.h).
//
// Queries do not go through torch: after training, the weights (trained in float32, so exactly
// representable as doubles) are copied into Eigen matrices and Output evaluates the same network
// in double precision. A query is then a few microseconds, allocation-light, safe to call from any
// thread (the Policy contract), and a reloaded policy (weights saved as doubles) answers
// bit-identically.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/assert.h"
#include "engine/imitation/policy_parts.h"
#include "engine/imitation/torch_trainer.h"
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

std::vector<float> RowMajorFloats(const Eigen::MatrixXd& m) {
  std::vector<float> out(static_cast<size_t>(m.size()));
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index k = 0; k < m.cols(); ++k) out[static_cast<size_t>(r * m.cols() + k)] = static_cast<float>(m(r, k));
  return out;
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
    return Train(data, options);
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
    const Split split = SplitSamples(data.size(), options.validation_fraction, options.seed);
    const Eigen::MatrixXd raw = ObservationRows(data, split.train);
    Standardizer standardizer = Standardizer::Fit(raw);

    torch_module::MlpTrainRequest request;
    request.rows = static_cast<int64_t>(split.train.size());
    request.inputs = observation_size_;
    request.outputs = OutputSize();
    request.discrete = actions_.Discrete();
    request.x = RowMajorFloats(standardizer.ApplyRows(raw));
    if (request.discrete) {
      for (const int row : split.train) request.labels.push_back(data.samples[static_cast<size_t>(row)].action.index);
    } else {
      request.targets = RowMajorFloats(LabelRows(data, split.train));
    }
    request.hidden = hidden_;
    request.learning_rate = learning_rate_;
    request.l2 = l2_;
    const int epochs = options.epochs > 0 ? options.epochs : (epochs_ > 0 ? epochs_ : DefaultEpochs(request.rows));
    request.epochs = epochs;
    request.batch = kBatch;
    request.seed = options.seed;
    request.stop = options.stop;
    request.progress = options.progress;
    engine::Rng shuffle(options.seed ^ 0xa5a5a5a5a5a5a5a5ull);
    request.shuffle = [&shuffle](std::vector<int64_t>& order) {
      for (int64_t i = static_cast<int64_t>(order.size()) - 1; i > 0; --i)
        std::swap(order[static_cast<size_t>(i)], order[static_cast<size_t>(shuffle.UniformInt(i + 1))]);
    };

    const torch_module::MlpTrainResult trained = torch_module::TrainMlp(request);
    if (trained.stopped) return Stopped(Kind());
    if (!trained.error.empty()) return Error{"fitting the mlp policy failed: " + trained.error};
    APPRENTICE_ASSERT(trained.weights.size() == 3 && trained.biases.size() == 3);
    for (size_t l = 0; l < 3; ++l) {
      const Eigen::Index rows = trained.layer_outputs[l], cols = trained.layer_inputs[l];
      w_[l] = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          trained.weights[l].data(), rows, cols);
      b_[l] = Eigen::Map<const Eigen::VectorXd>(trained.biases[l].data(), rows);
    }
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
