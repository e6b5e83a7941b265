#pragma once
// The one place Apprentice calls libtorch: training the MLP policy's network (mlp_policy.cpp).
//
// Why a separately loaded module: linking libtorch into a program costs ≈ 0.6 s of start-up
// (its ≈ 280 shared libraries and their static initialisers run in every process, measured with
// `apprentice --help`), and the test suite starts ≈ 1,000 processes. So the code that includes
// <torch/torch.h> is built as libapprentice_torch.so, a CMake MODULE that links only libtorch, and
// is dlopen'ed the first time an MLP is trained (TrainMlp below). Programs that never train an MLP
// never load libtorch. Everything crossing the boundary is a plain standard-library type, so the
// module shares no code or static state with the program.

#include <cstdint>
#include <functional>
#include <stop_token>
#include <string>
#include <vector>

namespace apprentice::imitation::torch_module {

/// Training set and hyper-parameters, already standardised by the caller: `x` is rows × inputs,
/// row-major float32; discrete actions give class `labels` (rows), continuous ones `targets`
/// (rows × outputs, row-major).
struct MlpTrainRequest {
  int64_t rows = 0, inputs = 0, outputs = 0;
  bool discrete = false;
  std::vector<float> x;
  std::vector<int64_t> labels;
  std::vector<float> targets;
  int hidden = 64;
  double learning_rate = 1e-3, l2 = 0.0;
  int epochs = 1;
  int batch = 64;
  uint64_t seed = 1;
  std::stop_token stop;
  /// Reorders `order` (the rows of one epoch) in place; the caller owns the seeded generator.
  std::function<void(std::vector<int64_t>& order)> shuffle;
  std::function<void(double fraction, double loss)> progress;
};

/// Layer l of the trained network Linear(in_l, out_l): weights out_l × in_l row-major, biases out_l.
struct MlpTrainResult {
  bool stopped = false;
  std::string error;  ///< empty on success
  std::vector<std::vector<double>> weights, biases;
  std::vector<int64_t> layer_inputs, layer_outputs;
};

/// The module's one entry point, looked up with dlsym under kTrainSymbol.
using TrainMlpFunction = void (*)(const MlpTrainRequest& request, MlpTrainResult& result);
inline constexpr const char* kTrainSymbol = "apprentice_torch_train_mlp";

/// Loads the module on first use (thread-safe) and trains. Where the module cannot be loaded the
/// result's error says which paths were tried and why (dlerror), instead of failing at start-up.
/// Where: $APPRENTICE_TORCH_MODULE alone when it is set; else the running program's directory,
/// then the build tree's module directory (compiled in, so tests and benchmarks in sub-folders
/// find it).
MlpTrainResult TrainMlp(const MlpTrainRequest& request);

}  // namespace apprentice::imitation::torch_module
