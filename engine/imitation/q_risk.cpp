// ThriftyDAgger's Q_G critic (q_risk.h): twin sigmoid MLPs trained by TD with Polyak targets.

#include "engine/imitation/q_risk.h"

#include <algorithm>
#include <cmath>

#include "engine/rng.h"

namespace apprentice::imitation {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using Net = QRisk::Net;

// torch's default Linear initialisation: U(−1/√fan_in, 1/√fan_in)
void InitLayer(MatrixXd& w, VectorXd& b, int out, int in, engine::Rng& rng) {
  const double bound = 1.0 / std::sqrt(static_cast<double>(in));
  w.resize(out, in);
  b.resize(out);
  for (int i = 0; i < w.size(); ++i) w.data()[i] = (2.0 * rng.Uniform() - 1.0) * bound;
  for (int i = 0; i < b.size(); ++i) b[i] = (2.0 * rng.Uniform() - 1.0) * bound;
}

Net InitNet(int in, int hidden, engine::Rng& rng) {
  Net n;
  InitLayer(n.w1, n.b1, hidden, in, rng);
  InitLayer(n.w2, n.b2, hidden, hidden, rng);
  InitLayer(n.w3, n.b3, 1, hidden, rng);
  return n;
}

Net ZerosLike(const Net& n) {
  Net z;
  z.w1 = MatrixXd::Zero(n.w1.rows(), n.w1.cols());
  z.w2 = MatrixXd::Zero(n.w2.rows(), n.w2.cols());
  z.w3 = MatrixXd::Zero(n.w3.rows(), n.w3.cols());
  z.b1 = VectorXd::Zero(n.b1.size());
  z.b2 = VectorXd::Zero(n.b2.size());
  z.b3 = VectorXd::Zero(n.b3.size());
  return z;
}

// inputs as columns (d × B) → outputs in (0, 1) (1 × B)
Eigen::RowVectorXd Forward(const Net& n, const MatrixXd& x) {
  const MatrixXd a1 = ((n.w1 * x).colwise() + n.b1).cwiseMax(0.0);
  const MatrixXd a2 = ((n.w2 * a1).colwise() + n.b2).cwiseMax(0.0);
  const Eigen::RowVectorXd z3 = (n.w3 * a2).array() + n.b3[0];
  return (1.0 / (1.0 + (-z3.array()).exp())).matrix();
}

// one Adam step (Kingma & Ba 2015) on the mean squared error against `y`; returns the loss
struct Adam {
  Net m, v;
  int t = 0;
};

template <typename P>
void AdamUpdate(P& param, const P& grad, P& m, P& v, double lr, int t) {
  constexpr double kB1 = 0.9, kB2 = 0.999, kEps = 1e-8;
  m = kB1 * m + (1 - kB1) * grad;
  v = kB2 * v + (1 - kB2) * grad.cwiseProduct(grad);
  const double c1 = 1 - std::pow(kB1, t), c2 = 1 - std::pow(kB2, t);
  param.array() -= lr * (m.array() / c1) / ((v.array() / c2).sqrt() + kEps);
}

double TrainStep(Net& n, Adam& opt, const MatrixXd& x, const Eigen::RowVectorXd& y, double lr) {
  const double batch = static_cast<double>(x.cols());
  const MatrixXd z1 = (n.w1 * x).colwise() + n.b1;
  const MatrixXd a1 = z1.cwiseMax(0.0);
  const MatrixXd z2 = (n.w2 * a1).colwise() + n.b2;
  const MatrixXd a2 = z2.cwiseMax(0.0);
  const Eigen::RowVectorXd z3 = (n.w3 * a2).array() + n.b3[0];
  const Eigen::RowVectorXd q = (1.0 / (1.0 + (-z3.array()).exp())).matrix();
  const Eigen::RowVectorXd err = q - y;
  const double loss = err.squaredNorm() / batch;
  // back-propagation through sigmoid, two ReLU layers
  const Eigen::RowVectorXd dz3 = (2.0 / batch) * err.array() * q.array() * (1.0 - q.array());
  Net g;
  g.w3 = dz3 * a2.transpose();
  g.b3 = VectorXd::Constant(1, dz3.sum());
  const MatrixXd dz2 = (n.w3.transpose() * dz3).cwiseProduct((z2.array() > 0).cast<double>().matrix());
  g.w2 = dz2 * a1.transpose();
  g.b2 = dz2.rowwise().sum();
  const MatrixXd dz1 = (n.w2.transpose() * dz2).cwiseProduct((z1.array() > 0).cast<double>().matrix());
  g.w1 = dz1 * x.transpose();
  g.b1 = dz1.rowwise().sum();
  ++opt.t;
  AdamUpdate(n.w1, g.w1, opt.m.w1, opt.v.w1, lr, opt.t);
  AdamUpdate(n.b1, g.b1, opt.m.b1, opt.v.b1, lr, opt.t);
  AdamUpdate(n.w2, g.w2, opt.m.w2, opt.v.w2, lr, opt.t);
  AdamUpdate(n.b2, g.b2, opt.m.b2, opt.v.b2, lr, opt.t);
  AdamUpdate(n.w3, g.w3, opt.m.w3, opt.v.w3, lr, opt.t);
  AdamUpdate(n.b3, g.b3, opt.m.b3, opt.v.b3, lr, opt.t);
  return loss;
}

void Polyak(Net& target, const Net& net, double rho) {
  target.w1 = rho * target.w1 + (1 - rho) * net.w1;
  target.w2 = rho * target.w2 + (1 - rho) * net.w2;
  target.w3 = rho * target.w3 + (1 - rho) * net.w3;
  target.b1 = rho * target.b1 + (1 - rho) * net.b1;
  target.b2 = rho * target.b2 + (1 - rho) * net.b2;
  target.b3 = rho * target.b3 + (1 - rho) * net.b3;
}

}  // namespace

QRisk::QRisk(int observation_size, int action_size, const QRiskOptions& options)
    : input_size_(observation_size + action_size), options_(options) {
  Reset();
}

void QRisk::Reset() {
  engine::Rng rng(options_.seed * 7919 + resets_++);
  q1_ = InitNet(input_size_, options_.hidden, rng);
  q2_ = InitNet(input_size_, options_.hidden, rng);
  target1_ = q1_, target2_ = q2_;
  mean_ = VectorXd::Zero(input_size_);
  scale_ = VectorXd::Ones(input_size_);
  trained_ = false;
}

Result<double> QRisk::Train(const std::vector<QTransition>& data,
                            const std::function<VectorXd(const VectorXd&)>& robot_action, std::stop_token stop) {
  if (data.empty()) return Error{"Q_risk: no transitions to train on"};
  const int n = static_cast<int>(data.size());
  MatrixXd inputs(input_size_, n), next_inputs(input_size_, n);
  Eigen::RowVectorXd reward(n), not_done(n);
  std::vector<int> positives, others;
  for (int i = 0; i < n; ++i) {
    const QTransition& t = data[static_cast<size_t>(i)];
    const VectorXd next_action = robot_action(t.next_observation);
    if (t.observation.size() + t.action.size() != input_size_ || t.next_observation.size() != t.observation.size() ||
        next_action.size() != t.action.size())
      return Error{"Q_risk: transition " + std::to_string(i) + " has sizes that do not match the critic's"};
    inputs.col(i) << t.observation, t.action;
    next_inputs.col(i) << t.next_observation, next_action;
    reward[i] = t.reward;
    not_done[i] = t.done ? 0.0 : 1.0;
    (t.reward > 0 ? positives : others).push_back(i);
  }
  if (!trained_) {
    // standardise each input component on the first data set (a constant one keeps scale 1)
    mean_ = inputs.rowwise().mean();
    scale_ = ((inputs.colwise() - mean_).array().square().rowwise().mean().sqrt()).matrix();
    for (int k = 0; k < scale_.size(); ++k) scale_[k] = scale_[k] > 1e-9 ? 1.0 / scale_[k] : 1.0;
  }
  inputs = (inputs.colwise() - mean_).array().colwise() * scale_.array();
  next_inputs = (next_inputs.colwise() - mean_).array().colwise() * scale_.array();

  engine::Rng rng(options_.seed * 104729 + resets_ * 31 + static_cast<uint64_t>(n));
  Adam a1{ZerosLike(q1_), ZerosLike(q1_)}, a2{ZerosLike(q2_), ZerosLike(q2_)};
  const int batch = std::min(options_.batch, n);
  // the authors over-sample the rare successful transitions (pos_fraction); where successes are
  // not rare, a fixed share would under-sample them and bias Q low, so draw uniformly then
  const double natural = static_cast<double>(positives.size()) / n;
  const int n_pos = positives.empty() || others.empty() || natural >= options_.positive_fraction
                        ? 0
                        : std::max(1, static_cast<int>(std::lround(options_.positive_fraction * batch)));
  MatrixXd x(input_size_, batch), x_next(input_size_, batch);
  Eigen::RowVectorXd r(batch), nd(batch);
  double loss = 0.0;
  for (int step = 0; step < options_.steps; ++step) {
    if (step % 64 == 0 && stop.stop_requested()) return Error{"Q_risk: training stopped"};
    for (int b = 0; b < batch; ++b) {
      const int i = b < n_pos ? positives[static_cast<size_t>(rng.UniformInt(static_cast<int64_t>(positives.size())))]
                    : n_pos > 0 ? others[static_cast<size_t>(rng.UniformInt(static_cast<int64_t>(others.size())))]
                                : static_cast<int>(rng.UniformInt(n));
      x.col(b) = inputs.col(i);
      x_next.col(b) = next_inputs.col(i);
      r[b] = reward[i];
      nd[b] = not_done[i];
    }
    // the TD target from the Polyak copies, min of the twins (clipped double-Q, as TD3/SAC)
    const Eigen::RowVectorXd next_q = Forward(target1_, x_next).cwiseMin(Forward(target2_, x_next));
    const Eigen::RowVectorXd target = (r.array() + options_.gamma * nd.array() * next_q.array()).cwiseMin(1.0).matrix();
    loss = TrainStep(q1_, a1, x, target, options_.learning_rate) + TrainStep(q2_, a2, x, target, options_.learning_rate);
    if (step % 2 == 0) {
      Polyak(target1_, q1_, options_.polyak);
      Polyak(target2_, q2_, options_.polyak);
    }
  }
  trained_ = true;
  return loss;
}

double QRisk::Value(const VectorXd& observation, const VectorXd& action) const {
  if (!trained_ || observation.size() + action.size() != input_size_) return 0.5;
  VectorXd x(input_size_);
  x << observation, action;
  x = (x - mean_).cwiseProduct(scale_);
  return std::min(Forward(q1_, x)[0], Forward(q2_, x)[0]);
}

}  // namespace apprentice::imitation
