// libapprentice_torch.so: the MLP policy's training in libtorch (see torch_trainer.h for why it is
// a separately loaded module). The network is Linear(d, h) → ReLU → Linear(h, h) → ReLU →
// Linear(h, out); continuous actions: mean squared error; discrete: cross-entropy on the logits.
// Adam (Kingma & Ba 2015) with weight decay l2 over seeded minibatches, torch's default
// initialisation drawn after torch::manual_seed(seed). <torch/torch.h> is included here only
// (it costs ≈ 25 s to compile).
#include <torch/torch.h>

#include <algorithm>
#include <exception>
#include <mutex>

#include "engine/imitation/torch_trainer.h"

namespace {

using apprentice::imitation::torch_module::MlpTrainRequest;
using apprentice::imitation::torch_module::MlpTrainResult;

// torch::manual_seed sets the global generator that module initialisation draws from, so
// seeding and constructing happen under one lock: two trainings on two threads stay reproducible.
std::mutex& TorchSeedMutex() {
  static std::mutex m;
  return m;
}

void UseOneTorchThread() {
  static std::once_flag once;
  // the learner thread is the parallelism; intra-op threads would only contend on 2 cores
  std::call_once(once, [] { torch::set_num_threads(1); });
}

std::vector<double> ToDoubles(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kFloat64).contiguous();
  const double* p = c.data_ptr<double>();
  return std::vector<double>(p, p + c.numel());
}

void Train(const MlpTrainRequest& request, MlpTrainResult& result) {
  UseOneTorchThread();
  const int64_t n = request.rows;
  // from_blob does not copy: the request outlives every use below
  const torch::Tensor x =
      torch::from_blob(const_cast<float*>(request.x.data()), {n, request.inputs}, torch::kFloat32);
  const torch::Tensor y =
      request.discrete
          ? torch::from_blob(const_cast<int64_t*>(request.labels.data()), {n}, torch::kInt64)
          : torch::from_blob(const_cast<float*>(request.targets.data()), {n, request.outputs}, torch::kFloat32);

  torch::nn::Sequential net;
  {
    std::lock_guard<std::mutex> lock(TorchSeedMutex());
    torch::manual_seed(request.seed);
    net = torch::nn::Sequential(torch::nn::Linear(request.inputs, request.hidden), torch::nn::ReLU(),
                                torch::nn::Linear(request.hidden, request.hidden), torch::nn::ReLU(),
                                torch::nn::Linear(request.hidden, request.outputs));
  }
  torch::optim::Adam adam(net->parameters(),
                          torch::optim::AdamOptions(request.learning_rate).weight_decay(request.l2));

  std::vector<int64_t> order(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
  for (int epoch = 0; epoch < request.epochs; ++epoch) {
    if (request.stop.stop_requested()) {
      result.stopped = true;
      return;
    }
    request.shuffle(order);
    const torch::Tensor permutation = torch::from_blob(order.data(), {n}, torch::kInt64);
    double sum = 0.0;
    for (int64_t begin = 0; begin < n; begin += request.batch) {
      const torch::Tensor rows = permutation.slice(0, begin, std::min(n, begin + request.batch));
      const torch::Tensor out = net->forward(x.index_select(0, rows));
      const torch::Tensor target = y.index_select(0, rows);
      const torch::Tensor loss = request.discrete ? torch::nn::functional::cross_entropy(out, target)
                                                  : torch::mse_loss(out, target);
      adam.zero_grad();
      loss.backward();
      adam.step();
      sum += loss.item<double>() * static_cast<double>(rows.size(0));
    }
    if (request.progress) request.progress(static_cast<double>(epoch + 1) / request.epochs, sum / static_cast<double>(n));
  }

  for (const auto& module : net->children()) {
    if (auto* linear = module->as<torch::nn::LinearImpl>()) {
      result.weights.push_back(ToDoubles(linear->weight));
      result.biases.push_back(ToDoubles(linear->bias));
      result.layer_outputs.push_back(linear->weight.size(0));
      result.layer_inputs.push_back(linear->weight.size(1));
    }
  }
}

}  // namespace

// The entry point torch_trainer.cpp looks up; no exception leaves the module.
extern "C" __attribute__((visibility("default"))) void apprentice_torch_train_mlp(const MlpTrainRequest& request,
                                                                                  MlpTrainResult& result) {
  try {
    Train(request, result);
  } catch (const std::exception& e) {  // c10::Error derives from std::exception
    result.error = "libtorch: " + std::string(e.what()).substr(0, 300);
  } catch (...) {
    result.error = "libtorch: an unknown exception";
  }
}
