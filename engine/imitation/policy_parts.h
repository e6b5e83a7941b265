#pragma once
// Pieces the policy kinds share (private to engine/imitation/*.cpp): the checks every Fit makes,
// the held-out split, input standardisation, the common loss, JSON helpers for vectors and
// matrices, and the per-kind factories policy.cpp dispatches to. Not part of the contract.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "engine/imitation/dataset.h"
#include "engine/imitation/policy.h"
#include "engine/json_io.h"
#include "engine/result.h"

namespace apprentice::imitation::detail {

// Bounds on hyper-parameters and loaded sizes (a hostile file must not allocate without bound).
inline constexpr int kMaxMembers = 64;
inline constexpr int kMaxHidden = 4096;
inline constexpr int kMaxK = 1024;
inline constexpr int kMaxObservationSize = 1 << 16;
inline constexpr int kMaxActionDimensions = 1 << 12;
inline constexpr int kMaxDiscreteActions = 1 << 16;
inline constexpr int kMaxEpochs = 1'000'000;
inline constexpr int64_t kMaxStoredSamples = 10'000'000;

/// Fails (naming the kind) on an empty data set, a different action space, observations of the
/// wrong size, labels outside the space, or non-finite numbers.
Status CheckFitData(const std::string& kind, const Dataset& data, const ActionSpace& space,
                    int observation_size);

/// Sample indices split into training and held-out parts: a seeded shuffle, the first
/// round(fraction·n) held out (at least one sample stays for training).
struct Split {
  std::vector<int> train, validation;
};
Split SplitSamples(int n, double validation_fraction, uint64_t seed);

/// Rows of `data`'s observations / ActionVector labels at `rows`.
Eigen::MatrixXd ObservationRows(const Dataset& data, const std::vector<int>& rows);
Eigen::MatrixXd LabelRows(const Dataset& data, const std::vector<int>& rows);

/// The loss every FitReport states: the mean over `rows` of ‖Output(o) − ActionVector(a)‖²
/// (for discrete actions the Brier score of the probabilities). NaN when `rows` is empty.
double MeanSquaredError(const Policy& policy, const Dataset& data, const std::vector<int>& rows);

/// z = (x − mean) / scale per component; scale = the population standard deviation (divisor n),
/// or 1 where a component is constant (so a constant feature stays 0 instead of dividing by 0).
struct Standardizer {
  Eigen::VectorXd mean, scale;
  static Standardizer Fit(const Eigen::MatrixXd& rows);
  Eigen::VectorXd Apply(const Eigen::VectorXd& x) const { return (x - mean).cwiseQuotient(scale); }
  Eigen::MatrixXd ApplyRows(const Eigen::MatrixXd& rows) const;
  engine::Json Save() const;
  static Standardizer Load(const engine::JsonCursor& json, int size);
};

/// What an untrained policy answers: uniform probabilities (discrete), the middle of [low, high]
/// (continuous). Calling Output before Fit is allowed, so a host may roll out before training.
Eigen::VectorXd UntrainedOutput(const ActionSpace& space);

/// Softmax of a vector (shifted by its maximum, so large logits do not overflow).
Eigen::VectorXd Softmax(const Eigen::VectorXd& logits);

// JSON: vectors as arrays of numbers, matrices as arrays of rows. Doubles are written with 17
// significant digits by nlohmann, so a reload is bit-identical.
engine::Json VectorJson(const Eigen::VectorXd& v);
engine::Json MatrixJson(const Eigen::MatrixXd& m);
/// Throws engine::JsonFormatError naming the pointer when the size or a number is wrong.
Eigen::VectorXd LoadVector(const engine::JsonCursor& json, int size);
Eigen::MatrixXd LoadMatrix(const engine::JsonCursor& json, int rows, int cols);
engine::Json ActionSpaceJson(const ActionSpace& space);
ActionSpace LoadActionSpace(const engine::JsonCursor& json);

/// The JSON every policy's Save starts with: format, version, kind, action space, observation
/// size, the spec's hyper-parameters.
engine::Json PolicyHeader(const std::string& kind, const ActionSpace& space, int observation_size);

/// Reports stop requests the same way everywhere.
Error Stopped(const std::string& kind);

// Factories (one translation unit per kind). Load* read the JSON Save wrote and throw
// engine::JsonFormatError on anything malformed.
std::unique_ptr<Policy> MakeTabular(const ActionSpace& space, int observation_size);
std::unique_ptr<Policy> LoadTabular(const engine::JsonCursor& json, const ActionSpace& space, int observation_size);
std::unique_ptr<Policy> MakeLinear(const ActionSpace& space, int observation_size, double l2, int iterations);
std::unique_ptr<Policy> LoadLinear(const engine::JsonCursor& json, const ActionSpace& space, int observation_size);
std::unique_ptr<Policy> MakeKnn(const ActionSpace& space, int observation_size, int k);
std::unique_ptr<Policy> LoadKnn(const engine::JsonCursor& json, const ActionSpace& space, int observation_size);
std::unique_ptr<Policy> MakeMlp(const ActionSpace& space, int observation_size, int hidden, double learning_rate,
                                double l2, int epochs);
std::unique_ptr<Policy> LoadMlp(const engine::JsonCursor& json, const ActionSpace& space, int observation_size);
std::unique_ptr<EnsemblePolicy> MakeEnsembleOf(std::unique_ptr<Policy> prototype, int members, int observation_size);
std::unique_ptr<Policy> LoadEnsemble(const engine::JsonCursor& json, const ActionSpace& space, int observation_size);

/// Reads any policy JSON (dispatching on "kind"); throws engine::JsonFormatError.
std::unique_ptr<Policy> LoadAnyPolicy(const engine::JsonCursor& json);

}  // namespace apprentice::imitation::detail
