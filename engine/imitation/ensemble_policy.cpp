// Bootstrapped ensembles (Efron 1979; as ThriftyDAgger §4.1 and HG-DAgger use them): M fresh
// copies of one policy, member j trained on n draws with replacement from the training samples,
// with its own seed. Output = the members' mean output; Doubt ξ(o) = ‖diag C(o)‖₂, where
//   C_kk(o) = (1/M) Σ_j (π_j(o)_k − π̄(o)_k)²
// is the covariance of the members' outputs with divisor M (the population variance, as the
// ThriftyDAgger authors' code computes it with np.std, ddof = 0).
#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/assert.h"
#include "engine/imitation/policy_parts.h"
#include "engine/rng.h"

namespace apprentice::imitation::detail {
namespace {

using engine::Json;
using engine::JsonCursor;

class BootstrapEnsemble final : public EnsemblePolicy {
 public:
  BootstrapEnsemble(std::unique_ptr<Policy> prototype, int members, int observation_size)
      : EnsemblePolicy(prototype->Actions()),
        prototype_(std::move(prototype)),
        count_(members),
        observation_size_(observation_size) {}

  std::string Kind() const override { return "ensemble"; }
  bool Fitted() const override { return !members_.empty(); }
  int Members() const override { return count_; }
  const Policy& Member(int index) const override {
    APPRENTICE_ASSERT(index >= 0 && index < static_cast<int>(members_.size()));
    return *members_[static_cast<size_t>(index)];
  }
  std::unique_ptr<Policy> Fresh() const override {
    return std::make_unique<BootstrapEnsemble>(prototype_->Fresh(), count_, observation_size_);
  }

  Result<FitReport> Fit(const Dataset& data, const FitOptions& options) override {
    const auto start = std::chrono::steady_clock::now();
    if (data.empty())
      return Error{"cannot fit the ensemble of " + prototype_->Kind() +
                   " policies: the data set is empty (record a demonstration or load a data set first)"};
    const Split split = SplitSamples(data.size(), options.validation_fraction, options.seed);
    std::vector<std::unique_ptr<Policy>> members;
    engine::Rng seeds(options.seed);
    FitReport report;
    Dataset resample;
    resample.actions = data.actions;
    resample.observation_names = data.observation_names;
    for (int j = 0; j < count_; ++j) {
      if (options.stop.stop_requested()) return Stopped(Kind());
      const uint64_t member_seed = seeds.Next();
      engine::Rng draw(member_seed);
      resample.samples.clear();
      const int64_t n = static_cast<int64_t>(split.train.size());
      for (int64_t i = 0; i < n; ++i)
        resample.samples.push_back(data.samples[static_cast<size_t>(split.train[static_cast<size_t>(draw.UniformInt(n))])]);
      FitOptions member_options;
      member_options.seed = member_seed;
      member_options.epochs = options.epochs;
      member_options.stop = options.stop;
      if (options.progress)
        member_options.progress = [&options, j, this](double fraction, double loss) {
          options.progress((j + fraction) / count_, loss);
        };
      std::unique_ptr<Policy> member = prototype_->Fresh();
      Result<FitReport> fitted = member->Fit(resample, member_options);
      if (!fitted) return Error{"ensemble member " + std::to_string(j + 1) + " of " + std::to_string(count_) + ": " +
                                fitted.error().message};
      report.epochs = std::max(report.epochs, fitted->epochs);
      members.push_back(std::move(member));
    }
    members_ = std::move(members);
    report.samples = static_cast<int>(split.train.size());
    report.training_loss = MeanSquaredError(*this, data, split.train);
    report.validation_loss = MeanSquaredError(*this, data, split.validation);
    if (options.progress) options.progress(1.0, report.training_loss);
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  }

  Eigen::VectorXd Output(const Eigen::VectorXd& observation) const override {
    if (members_.empty()) return prototype_->Output(observation);
    Eigen::VectorXd sum = members_[0]->Output(observation);
    for (size_t j = 1; j < members_.size(); ++j) sum += members_[j]->Output(observation);
    return sum / static_cast<double>(members_.size());
  }

  double Doubt(const Eigen::VectorXd& observation) const override {
    if (members_.size() < 2) return 0.0;
    const Eigen::Index m = static_cast<Eigen::Index>(members_.size());
    Eigen::MatrixXd outputs(members_[0]->Output(observation).size(), m);
    for (Eigen::Index j = 0; j < m; ++j) outputs.col(j) = members_[static_cast<size_t>(j)]->Output(observation);
    const Eigen::VectorXd mean = outputs.rowwise().mean();
    const Eigen::VectorXd variance = (outputs.colwise() - mean).array().square().rowwise().sum() / static_cast<double>(m);
    return variance.norm();
  }

  Json Save() const override {
    Json j = PolicyHeader(Kind(), actions_, observation_size_);
    j["member_count"] = count_;
    j["prototype"] = prototype_->Save();
    j["trained"] = Fitted();
    if (!Fitted()) return j;
    Json members = Json::array();
    for (const auto& m : members_) members.push_back(m->Save());
    j["members"] = std::move(members);
    return j;
  }

  void Load(const JsonCursor& json, int observation_size) {
    if (!json["trained"].Bool()) return;
    const JsonCursor members = json["members"];
    const size_t n = members.ArraySize();
    if (n != static_cast<size_t>(count_)) members.Fail("an array of " + std::to_string(count_) + " members");
    for (size_t i = 0; i < n; ++i) members_.push_back(LoadMember(members.At(i), observation_size));
  }

  std::unique_ptr<Policy> LoadMember(const JsonCursor& json, int observation_size) const {
    std::unique_ptr<Policy> member = LoadAnyPolicy(json);
    if (member->Kind() == "ensemble") json["kind"].Fail("a policy that is not itself an ensemble");
    if (member->Kind() != prototype_->Kind()) json["kind"].Fail("\"" + prototype_->Kind() + "\" as the prototype says");
    if (json["observation_size"].Int(0, kMaxObservationSize) != observation_size)
      json["observation_size"].Fail(std::to_string(observation_size) + " as the ensemble says");
    if (member->Actions().discrete != actions_.discrete || member->Actions().Dimensions() != actions_.Dimensions())
      json["actions"].Fail("the ensemble's action space");
    return member;
  }

 private:
  std::unique_ptr<Policy> prototype_;  ///< untrained; Fresh() gives each member
  int count_;
  int observation_size_;
  std::vector<std::unique_ptr<Policy>> members_;
};

}  // namespace

std::unique_ptr<EnsemblePolicy> MakeEnsembleOf(std::unique_ptr<Policy> prototype, int members, int observation_size) {
  return std::make_unique<BootstrapEnsemble>(std::move(prototype), members, observation_size);
}

std::unique_ptr<Policy> LoadEnsemble(const JsonCursor& json, const ActionSpace& space, int observation_size) {
  (void)space;
  const int count = static_cast<int>(json["member_count"].Int(2, kMaxMembers));
  const JsonCursor prototype_json = json["prototype"];
  std::unique_ptr<Policy> prototype = LoadAnyPolicy(prototype_json);
  if (prototype->Kind() == "ensemble") prototype_json["kind"].Fail("a policy that is not itself an ensemble");
  if (prototype_json["observation_size"].Int(0, kMaxObservationSize) != observation_size)
    prototype_json["observation_size"].Fail(std::to_string(observation_size) + " as the ensemble says");
  auto ensemble = std::make_unique<BootstrapEnsemble>(prototype->Fresh(), count, observation_size);
  ensemble->Load(json, observation_size);
  return ensemble;
}

}  // namespace apprentice::imitation::detail
