// Tabular policy for discrete observations: the observation vector, compared exactly, is the key
// of a table. Discrete actions: the action counts seen in that state, normalised (Act takes the
// majority, ties to the lowest index). Continuous actions: the mean label in that state.
// Unseen state: the whole data set's action frequencies (continuous: its mean action), the
// maximum-likelihood guess without the state; so a policy never fails to answer.
#include <chrono>
#include <map>

#include "engine/assert.h"
#include "engine/imitation/policy_parts.h"

namespace apprentice::imitation::detail {
namespace {

using engine::Json;
using engine::JsonCursor;

class TabularPolicy final : public Policy {
 public:
  TabularPolicy(ActionSpace space, int observation_size) : Policy(std::move(space)), observation_size_(observation_size) {}

  std::string Kind() const override { return "tabular"; }
  bool Fitted() const override { return fitted_; }
  std::unique_ptr<Policy> Fresh() const override { return std::make_unique<TabularPolicy>(actions_, observation_size_); }

  Result<FitReport> Fit(const Dataset& data, const FitOptions& options) override {
    const auto start = std::chrono::steady_clock::now();
    if (Status s = CheckFitData(Kind(), data, actions_, observation_size_); !s) return s.error();
    if (options.stop.stop_requested()) return Stopped(Kind());
    const Split split = SplitSamples(data.size(), options.validation_fraction, options.seed);
    const int width = actions_.Discrete() ? actions_.discrete : actions_.Dimensions();
    std::map<Key, Entry> table;
    Eigen::VectorXd total = Eigen::VectorXd::Zero(width);
    for (int i : split.train) {
      const Sample& s = data.samples[static_cast<size_t>(i)];
      Entry& e = table[Key(s.observation.data(), s.observation.data() + s.observation.size())];
      if (e.sum.size() == 0) e.sum = Eigen::VectorXd::Zero(width);
      const Eigen::VectorXd label = ActionVector(s.action, actions_);
      e.sum += label;
      e.count += 1;
      total += label;
    }
    table_.clear();
    for (auto& [key, e] : table) table_.emplace(key, e.sum / e.count);
    fallback_ = total / static_cast<double>(split.train.size());
    fitted_ = true;
    FitReport report;
    report.epochs = 1;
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
    if (!observation.allFinite()) return fallback_;
    const auto it = table_.find(Key(observation.data(), observation.data() + observation.size()));
    return it == table_.end() ? fallback_ : it->second;
  }

  /// Number of states in the table (tests and the explanation text).
  int States() const { return static_cast<int>(table_.size()); }

  Json Save() const override {
    Json j = PolicyHeader(Kind(), actions_, observation_size_);
    j["trained"] = fitted_;
    if (!fitted_) return j;
    j["fallback"] = VectorJson(fallback_);
    Json states = Json::array();
    for (const auto& [key, out] : table_)
      states.push_back(Json{{"observation", Json(key)}, {"output", VectorJson(out)}});
    j["states"] = std::move(states);
    return j;
  }

  void Load(const JsonCursor& json) {
    if (!json["trained"].Bool()) return;
    const int width = actions_.Discrete() ? actions_.discrete : actions_.Dimensions();
    fallback_ = LoadVector(json["fallback"], width);
    const JsonCursor states = json["states"];
    const size_t n = states.ArraySize();
    if (n > static_cast<size_t>(kMaxStoredSamples)) states.Fail("at most " + std::to_string(kMaxStoredSamples) + " states");
    for (size_t i = 0; i < n; ++i) {
      const JsonCursor s = states.At(i);
      const Eigen::VectorXd o = LoadVector(s["observation"], observation_size_);
      if (!table_.emplace(Key(o.data(), o.data() + o.size()), LoadVector(s["output"], width)).second)
        s["observation"].Fail("a state not listed before");
    }
    fitted_ = true;
  }

 private:
  using Key = std::vector<double>;
  struct Entry {
    Eigen::VectorXd sum;
    double count = 0;
  };
  int observation_size_;
  bool fitted_ = false;
  std::map<Key, Eigen::VectorXd> table_;
  Eigen::VectorXd fallback_;
};

}  // namespace

std::unique_ptr<Policy> MakeTabular(const ActionSpace& space, int observation_size) {
  return std::make_unique<TabularPolicy>(space, observation_size);
}

std::unique_ptr<Policy> LoadTabular(const JsonCursor& json, const ActionSpace& space, int observation_size) {
  auto policy = std::make_unique<TabularPolicy>(space, observation_size);
  policy->Load(json);
  return policy;
}

}  // namespace apprentice::imitation::detail
