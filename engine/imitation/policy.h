#pragma once
// Policies an imitation learner trains: from an Environment's observation to an action
// (docs/imitation.md, "Policies"). Kinds: tabular (discrete observations), linear-softmax over
// features, k-nearest-neighbour (nanoflann), a small MLP (libtorch; kept behind this interface so
// torch headers stay in one translation unit), and bootstrapped ensembles of any of them, whose
// member spread is the doubt the gated learners threshold.
//
// Thread contract: Fit mutates and runs on one thread (a learner's or a worker's); once fitted a
// policy is read-only and Output/Act/Doubt may be called from any thread concurrently.

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <stop_token>
#include <string>

#include "engine/imitation/dataset.h"
#include "engine/imitation/environment.h"
#include "engine/json_io.h"
#include "engine/result.h"

namespace apprentice::imitation {

struct FitOptions {
  uint64_t seed = 1;
  int epochs = 0;                 ///< 0: the kind's default
  double validation_fraction = 0; ///< held out for FitReport::validation_loss (0: none)
  std::stop_token stop;           ///< polled between epochs; a stopped Fit returns an Error
  /// Called now and then with the fraction done and the current training loss.
  std::function<void(double fraction, double loss)> progress;
};

struct FitReport {
  double training_loss = 0.0;
  double validation_loss = 0.0;  ///< NaN when nothing was held out
  int epochs = 0;
  int samples = 0;
  double seconds = 0.0;
};

class Policy {
 public:
  virtual ~Policy() = default;
  /// "tabular", "linear-softmax", "knn", "mlp", "ensemble".
  virtual std::string Kind() const = 0;
  /// Trains on `data` from scratch (every sample's `action` is the label). Fails on an empty
  /// data set, mismatched spaces, or a stop request.
  virtual Result<FitReport> Fit(const Dataset& data, const FitOptions& options) = 0;
  virtual bool Fitted() const = 0;
  /// The policy's output in ActionVector terms: the action for a continuous space, the
  /// probabilities over the actions for a discrete one.
  virtual Eigen::VectorXd Output(const Eigen::VectorXd& observation) const = 0;
  /// The action to take: Output itself (clamped to the space) or its most probable index.
  Action Act(const Eigen::VectorXd& observation) const;
  /// An untrained copy with the same kind and hyper-parameters (for ensembles, bootstraps).
  virtual std::unique_ptr<Policy> Fresh() const = 0;
  /// Kind, hyper-parameters and trained parameters; LoadPolicy gives back a policy whose
  /// Output is identical.
  virtual engine::Json Save() const = 0;
  const ActionSpace& Actions() const { return actions_; }

 protected:
  explicit Policy(ActionSpace actions) : actions_(std::move(actions)) {}
  ActionSpace actions_;
};

/// A bootstrapped ensemble (ThriftyDAgger §4.1: members trained on resamples of the data set):
/// acts with the members' mean output and reports their spread.
class EnsemblePolicy : public Policy {
 public:
  /// Doubt ξ(o) = ‖diag C(o)‖₂, C the covariance of the members' outputs (HG-DAgger's doubt,
  /// ThriftyDAgger's novelty).
  virtual double Doubt(const Eigen::VectorXd& observation) const = 0;
  virtual int Members() const = 0;
  virtual const Policy& Member(int index) const = 0;

 protected:
  using Policy::Policy;
};

/// Hyper-parameters by name (hidden sizes, k, learning rate, …) for MakePolicy.
struct PolicySpec {
  std::string kind = "mlp";   ///< one of PolicyKinds()
  int members = 1;            ///< > 1 wraps it in a bootstrapped ensemble
  int hidden = 64;            ///< mlp: width of each of its two hidden layers
  int k = 5;                  ///< knn
  double learning_rate = 1e-3;
  double l2 = 1e-4;
  int epochs = 0;             ///< 0: the kind's default
};

/// "tabular, linear-softmax, knn, mlp".
std::string PolicyKinds();
/// A fresh policy for `space` and observations of `observation_size` components; fails on an
/// unknown kind or one that cannot serve the space (tabular needs discrete observations).
Result<std::unique_ptr<Policy>> MakePolicy(const PolicySpec& spec, const ActionSpace& space,
                                           int observation_size);
/// MakePolicy as an ensemble (members ≥ 2).
Result<std::unique_ptr<EnsemblePolicy>> MakeEnsemble(const PolicySpec& spec, const ActionSpace& space,
                                                     int observation_size);
Result<std::unique_ptr<Policy>> LoadPolicy(const engine::Json& json);
Status SavePolicyFile(const Policy& policy, const std::string& path);   ///< atomic
Result<std::unique_ptr<Policy>> LoadPolicyFile(const std::string& path);

}  // namespace apprentice::imitation
