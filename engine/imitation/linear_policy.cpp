// Linear policies over the (standardised) features z = (o − mean) / scale, with a bias.
//
// Discrete actions: multinomial logistic regression, p(a | o) = softmax(W [z; 1])_a, minimising
//   f(W) = (1/n) Σ_i −log p(a_i | o_i) + (l2/2) ‖W without its bias column‖²_F,
// a convex objective, by full-batch L-BFGS (Nocedal & Wright 2006, Algorithm 7.4/7.5, memory 10)
// with a backtracking Armijo line search. Each iteration counts as one epoch.
// Continuous actions: ridge regression, min (1/n) Σ_i ‖W [z_i; 1] − a_i‖² + l2 ‖W without bias‖²_F,
// solved exactly from the normal equations.
#include <chrono>
#include <cmath>
#include <Eigen/Cholesky>
#include <deque>

#include "engine/assert.h"
#include "engine/imitation/policy_parts.h"

namespace apprentice::imitation::detail {
namespace {

using engine::Json;
using engine::JsonCursor;

constexpr int kDefaultIterations = 500;
constexpr int kMemory = 10;
constexpr double kGradientTolerance = 1e-7;

// Mean cross-entropy with L2 (bias column unpenalised) and its gradient; `x` has a trailing 1s column.
double SoftmaxLoss(const Eigen::MatrixXd& w, const Eigen::MatrixXd& x, const Eigen::MatrixXd& y, double l2,
                   Eigen::MatrixXd* gradient) {
  const double n = static_cast<double>(x.rows());
  Eigen::MatrixXd logits = x * w.transpose();  // n × K
  double loss = 0.0;
  for (Eigen::Index i = 0; i < logits.rows(); ++i) {
    Eigen::Index label = 0;
    y.row(i).maxCoeff(&label);  // y is one-hot
    const double m = logits.row(i).maxCoeff();
    const Eigen::ArrayXd e = (logits.row(i).array() - m).exp();
    const double z = e.sum();
    loss -= logits(i, label) - m - std::log(z);  // −log softmax, without underflow
    logits.row(i) = (e / z).matrix().transpose();  // now the probabilities
  }
  Eigen::MatrixXd penalised = w;
  penalised.col(w.cols() - 1).setZero();
  loss = loss / n + 0.5 * l2 * penalised.squaredNorm();
  *gradient = (logits - y).transpose() * x / n + l2 * penalised;
  return loss;
}

class LinearPolicy final : public Policy {
 public:
  LinearPolicy(ActionSpace space, int observation_size, double l2, int iterations)
      : Policy(std::move(space)), observation_size_(observation_size), l2_(l2), iterations_(iterations) {}

  std::string Kind() const override { return "linear-softmax"; }
  bool Fitted() const override { return fitted_; }
  std::unique_ptr<Policy> Fresh() const override {
    return std::make_unique<LinearPolicy>(actions_, observation_size_, l2_, iterations_);
  }

  Result<FitReport> Fit(const Dataset& data, const FitOptions& options) override {
    const auto start = std::chrono::steady_clock::now();
    if (Status s = CheckFitData(Kind(), data, actions_, observation_size_); !s) return s.error();
    const Split split = SplitSamples(data.size(), options.validation_fraction, options.seed);
    const Eigen::MatrixXd raw = ObservationRows(data, split.train);
    Standardizer standardizer = Standardizer::Fit(raw);
    Eigen::MatrixXd x(raw.rows(), raw.cols() + 1);
    x << standardizer.ApplyRows(raw), Eigen::VectorXd::Ones(raw.rows());
    const Eigen::MatrixXd y = LabelRows(data, split.train);
    const int max_iterations = options.epochs > 0 ? options.epochs : (iterations_ > 0 ? iterations_ : kDefaultIterations);
    FitReport report;
    Eigen::MatrixXd w = Eigen::MatrixXd::Zero(y.cols(), x.cols());
    if (actions_.Discrete()) {
      Result<int> done = MinimiseSoftmax(x, y, max_iterations, options, &w);
      if (!done) return done.error();
      report.epochs = *done;
    } else {
      if (options.stop.stop_requested()) return Stopped(Kind());
      const double n = static_cast<double>(x.rows());
      Eigen::MatrixXd a = x.transpose() * x / n;
      for (Eigen::Index j = 0; j + 1 < a.rows(); ++j) a(j, j) += l2_;
      a.diagonal().array() += 1e-12;  // keeps l2 = 0 with a constant feature solvable
      w = a.ldlt().solve(x.transpose() * y / n).transpose();
      report.epochs = 1;
    }
    standardizer_ = std::move(standardizer);
    weights_ = std::move(w);
    fitted_ = true;
    report.samples = static_cast<int>(split.train.size());
    report.training_loss = MeanSquaredError(*this, data, split.train);
    report.validation_loss = MeanSquaredError(*this, data, split.validation);
    if (options.progress) options.progress(1.0, report.training_loss);
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  }

  Eigen::VectorXd Output(const Eigen::VectorXd& observation) const override {
    APPRENTICE_ASSERT(observation.size() == observation_size_);
    if (!fitted_) return UntrainedOutput(actions_);
    const Eigen::Index d = observation_size_;
    const Eigen::VectorXd out = weights_.leftCols(d) * standardizer_.Apply(observation) + weights_.col(d);
    return actions_.Discrete() ? Softmax(out) : out;
  }

  Json Save() const override {
    Json j = PolicyHeader(Kind(), actions_, observation_size_);
    j["l2"] = l2_;
    j["iterations"] = iterations_;
    j["trained"] = fitted_;
    if (!fitted_) return j;
    j["standardize"] = standardizer_.Save();
    j["weights"] = MatrixJson(weights_);
    return j;
  }

  void Load(const JsonCursor& json) {
    if (!json["trained"].Bool()) return;
    standardizer_ = Standardizer::Load(json["standardize"], observation_size_);
    const int rows = actions_.Discrete() ? actions_.discrete : actions_.Dimensions();
    weights_ = LoadMatrix(json["weights"], rows, observation_size_ + 1);
    fitted_ = true;
  }

 private:
  // L-BFGS two-loop recursion; returns the iterations run, or an Error when stopped.
  Result<int> MinimiseSoftmax(const Eigen::MatrixXd& x, const Eigen::MatrixXd& y, int max_iterations,
                              const FitOptions& options, Eigen::MatrixXd* w) const {
    Eigen::MatrixXd g;
    double f = SoftmaxLoss(*w, x, y, l2_, &g);
    std::deque<std::pair<Eigen::MatrixXd, Eigen::MatrixXd>> history;  // (s, y) pairs
    int iteration = 0;
    for (; iteration < max_iterations; ++iteration) {
      if (options.stop.stop_requested()) return Stopped(Kind());
      if (g.cwiseAbs().maxCoeff() < kGradientTolerance) break;
      Eigen::MatrixXd q = g;
      std::vector<double> alpha(history.size());
      for (size_t k = history.size(); k-- > 0;) {
        const auto& [s, yk] = history[k];
        alpha[k] = s.cwiseProduct(q).sum() / yk.cwiseProduct(s).sum();
        q -= alpha[k] * yk;
      }
      if (!history.empty()) {
        const auto& [s, yk] = history.back();
        q *= s.cwiseProduct(yk).sum() / yk.squaredNorm();
      }
      for (size_t k = 0; k < history.size(); ++k) {
        const auto& [s, yk] = history[k];
        const double beta = yk.cwiseProduct(q).sum() / yk.cwiseProduct(s).sum();
        q += (alpha[k] - beta) * s;
      }
      Eigen::MatrixXd direction = -q;
      double slope = g.cwiseProduct(direction).sum();
      if (!(slope < 0)) {  // not a descent direction: restart from the gradient
        history.clear();
        direction = -g;
        slope = -g.squaredNorm();
      }
      double step = history.empty() ? 1.0 / std::max(1.0, g.norm()) : 1.0;
      Eigen::MatrixXd next, g_next;
      double f_next = 0;
      bool accepted = false;
      for (int tries = 0; tries < 40; ++tries, step *= 0.5) {
        next = *w + step * direction;
        f_next = SoftmaxLoss(next, x, y, l2_, &g_next);
        if (f_next <= f + 1e-4 * step * slope) {
          accepted = true;
          break;
        }
      }
      if (!accepted) break;  // no decrease at machine precision: converged
      Eigen::MatrixXd s = next - *w, yk = g_next - g;
      if (s.cwiseProduct(yk).sum() > 1e-12) {
        history.emplace_back(std::move(s), std::move(yk));
        if (history.size() > kMemory) history.pop_front();
      }
      const double change = f - f_next;
      *w = std::move(next);
      g = std::move(g_next);
      f = f_next;
      if (options.progress && iteration % 10 == 0) options.progress(static_cast<double>(iteration) / max_iterations, f);
      if (change < 1e-14 * std::max(1.0, std::abs(f))) {
        ++iteration;
        break;
      }
    }
    return iteration;
  }

  int observation_size_;
  double l2_;
  int iterations_;
  bool fitted_ = false;
  Standardizer standardizer_;
  Eigen::MatrixXd weights_;  ///< rows: actions (or components); columns: features, then the bias
};

}  // namespace

std::unique_ptr<Policy> MakeLinear(const ActionSpace& space, int observation_size, double l2, int iterations) {
  return std::make_unique<LinearPolicy>(space, observation_size, l2, iterations);
}

std::unique_ptr<Policy> LoadLinear(const JsonCursor& json, const ActionSpace& space, int observation_size) {
  const double l2 = json["l2"].Number(0, 1e12);
  const int iterations = static_cast<int>(json["iterations"].Int(0, kMaxEpochs));
  auto policy = std::make_unique<LinearPolicy>(space, observation_size, l2, iterations);
  policy->Load(json);
  return policy;
}

}  // namespace apprentice::imitation::detail
