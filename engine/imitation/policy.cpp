// What every policy kind shares: the Fit checks, the held-out split, standardisation, the loss
// FitReport states, JSON helpers, MakePolicy / LoadPolicy (docs/imitation.md, "Policies").
#include "engine/imitation/policy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "engine/imitation/policy_parts.h"
#include "engine/rng.h"

namespace apprentice::imitation {

using engine::Json;
using engine::JsonCursor;
using engine::JsonFormatError;

namespace detail {

namespace {
constexpr const char* kPolicyFormat = "apprentice-policy";
constexpr int kPolicyVersion = 1;

bool SameSpace(const ActionSpace& a, const ActionSpace& b) {
  return a.discrete == b.discrete && a.names == b.names && a.low.size() == b.low.size() &&
         a.high.size() == b.high.size() && a.low == b.low && a.high == b.high;
}
}  // namespace

Status CheckFitData(const std::string& kind, const Dataset& data, const ActionSpace& space, int observation_size) {
  const std::string what = "cannot fit the " + kind + " policy: ";
  if (data.empty()) return Error{what + "the data set is empty (record a demonstration or load a data set first)"};
  if (!SameSpace(data.actions, space)) return Error{what + "the data set's action space differs from the policy's"};
  for (int i = 0; i < data.size(); ++i) {
    const Sample& s = data.samples[static_cast<size_t>(i)];
    const std::string at = what + "sample " + std::to_string(i) + " ";
    if (s.observation.size() != observation_size)
      return Error{at + "has " + std::to_string(s.observation.size()) + " observation components, the policy takes " +
                   std::to_string(observation_size)};
    if (!s.observation.allFinite()) return Error{at + "has an observation that is not finite"};
    if (space.Discrete()) {
      if (s.action.index < 0 || s.action.index >= space.discrete)
        return Error{at + "is labelled with action " + std::to_string(s.action.index) + ", outside [0, " +
                     std::to_string(space.discrete - 1) + "]"};
    } else if (s.action.value.size() != space.Dimensions() || !s.action.value.allFinite()) {
      return Error{at + "has an action label that is not " + std::to_string(space.Dimensions()) + " finite numbers"};
    }
  }
  return Status::Ok();
}

Split SplitSamples(int n, double validation_fraction, uint64_t seed) {
  std::vector<int> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  Split split;
  const double f = std::clamp(std::isfinite(validation_fraction) ? validation_fraction : 0.0, 0.0, 1.0);
  const int held = std::min(n - 1, static_cast<int>(std::lround(f * n)));
  if (held <= 0) {
    split.train = std::move(order);
    return split;
  }
  engine::Rng rng(seed ^ 0x9e3779b97f4a7c15ull);
  for (int i = n - 1; i > 0; --i) std::swap(order[static_cast<size_t>(i)], order[static_cast<size_t>(rng.UniformInt(i + 1))]);
  split.validation.assign(order.begin(), order.begin() + held);
  split.train.assign(order.begin() + held, order.end());
  std::sort(split.validation.begin(), split.validation.end());
  std::sort(split.train.begin(), split.train.end());
  return split;
}

Eigen::MatrixXd ObservationRows(const Dataset& data, const std::vector<int>& rows) {
  const int d = rows.empty() ? 0 : static_cast<int>(data.samples[static_cast<size_t>(rows[0])].observation.size());
  Eigen::MatrixXd m(static_cast<int>(rows.size()), d);
  for (size_t i = 0; i < rows.size(); ++i) m.row(static_cast<int>(i)) = data.samples[static_cast<size_t>(rows[i])].observation.transpose();
  return m;
}

Eigen::MatrixXd LabelRows(const Dataset& data, const std::vector<int>& rows) {
  const int a = data.actions.Discrete() ? data.actions.discrete : data.actions.Dimensions();
  Eigen::MatrixXd m(static_cast<int>(rows.size()), a);
  for (size_t i = 0; i < rows.size(); ++i)
    m.row(static_cast<int>(i)) = ActionVector(data.samples[static_cast<size_t>(rows[i])].action, data.actions).transpose();
  return m;
}

double MeanSquaredError(const Policy& policy, const Dataset& data, const std::vector<int>& rows) {
  if (rows.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0.0;
  for (int i : rows) {
    const Sample& s = data.samples[static_cast<size_t>(i)];
    sum += (policy.Output(s.observation) - ActionVector(s.action, data.actions)).squaredNorm();
  }
  return sum / static_cast<double>(rows.size());
}

Standardizer Standardizer::Fit(const Eigen::MatrixXd& rows) {
  Standardizer s;
  const double n = std::max<Eigen::Index>(rows.rows(), 1);
  s.mean = rows.colwise().sum().transpose() / n;
  s.scale = ((rows.rowwise() - s.mean.transpose()).array().square().colwise().sum() / n).sqrt().transpose();
  for (Eigen::Index j = 0; j < s.scale.size(); ++j)
    if (!(s.scale[j] > 1e-12)) s.scale[j] = 1.0;
  return s;
}

Eigen::MatrixXd Standardizer::ApplyRows(const Eigen::MatrixXd& rows) const {
  return (rows.rowwise() - mean.transpose()).array().rowwise() / scale.transpose().array();
}

Json Standardizer::Save() const { return Json{{"mean", VectorJson(mean)}, {"scale", VectorJson(scale)}}; }

Standardizer Standardizer::Load(const JsonCursor& json, int size) {
  Standardizer s;
  s.mean = LoadVector(json["mean"], size);
  s.scale = LoadVector(json["scale"], size);
  for (int j = 0; j < size; ++j)
    if (!(s.scale[j] > 0)) json["scale"].At(static_cast<size_t>(j)).Fail("a positive scale");
  return s;
}

Eigen::VectorXd UntrainedOutput(const ActionSpace& space) {
  if (space.Discrete()) return Eigen::VectorXd::Constant(space.discrete, 1.0 / space.discrete);
  if (space.low.size() == space.high.size()) return 0.5 * (space.low + space.high);
  return Eigen::VectorXd::Zero(space.Dimensions());
}

Eigen::VectorXd Softmax(const Eigen::VectorXd& logits) {
  const Eigen::ArrayXd e = (logits.array() - logits.maxCoeff()).exp();
  return (e / e.sum()).matrix();
}

Json VectorJson(const Eigen::VectorXd& v) {
  Json j = Json::array();
  for (double x : v) j.push_back(x);
  return j;
}

Json MatrixJson(const Eigen::MatrixXd& m) {
  Json j = Json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) j.push_back(VectorJson(m.row(r).transpose()));
  return j;
}

Eigen::VectorXd LoadVector(const JsonCursor& json, int size) {
  if (!json.raw().is_array() || json.raw().size() != static_cast<size_t>(size))
    json.Fail("an array of " + std::to_string(size) + " numbers");
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v[i] = json.At(static_cast<size_t>(i)).Number();
  return v;
}

Eigen::MatrixXd LoadMatrix(const JsonCursor& json, int rows, int cols) {
  if (!json.raw().is_array() || json.raw().size() != static_cast<size_t>(rows))
    json.Fail("an array of " + std::to_string(rows) + " rows of " + std::to_string(cols) + " numbers");
  // every row's length is checked before the matrix is allocated: sizes come from the file
  for (int r = 0; r < rows; ++r) {
    const JsonCursor row = json.At(static_cast<size_t>(r));
    if (!row.raw().is_array() || row.raw().size() != static_cast<size_t>(cols))
      row.Fail("an array of " + std::to_string(cols) + " numbers");
  }
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r) m.row(r) = LoadVector(json.At(static_cast<size_t>(r)), cols).transpose();
  return m;
}

Json ActionSpaceJson(const ActionSpace& space) {
  Json j;
  j["discrete"] = space.discrete;
  j["names"] = space.names;
  if (!space.Discrete()) {
    j["low"] = VectorJson(space.low);
    j["high"] = VectorJson(space.high);
  }
  return j;
}

ActionSpace LoadActionSpace(const JsonCursor& json) {
  ActionSpace space;
  space.discrete = static_cast<int>(json["discrete"].Int(0, kMaxDiscreteActions));
  const JsonCursor names = json["names"];
  const size_t n = names.ArraySize();
  if (n > static_cast<size_t>(std::max(kMaxDiscreteActions, kMaxActionDimensions))) names.Fail("fewer names");
  for (size_t i = 0; i < n; ++i) space.names.push_back(names.At(i).String());
  if (space.Discrete()) {
    if (static_cast<int>(n) != space.discrete && n != 0)
      names.Fail("one name per action (" + std::to_string(space.discrete) + ")");
    return space;
  }
  const JsonCursor low = json["low"];
  const size_t dims = low.ArraySize();
  if (dims == 0 || dims > static_cast<size_t>(kMaxActionDimensions))
    low.Fail("between 1 and " + std::to_string(kMaxActionDimensions) + " components");
  space.low = LoadVector(low, static_cast<int>(dims));
  space.high = LoadVector(json["high"], static_cast<int>(dims));
  for (size_t i = 0; i < dims; ++i)
    if (space.high[static_cast<Eigen::Index>(i)] < space.low[static_cast<Eigen::Index>(i)])
      json["high"].At(i).Fail("a bound no lower than low[" + std::to_string(i) + "]");
  return space;
}

Json PolicyHeader(const std::string& kind, const ActionSpace& space, int observation_size) {
  Json j;
  j["format"] = kPolicyFormat;
  j["version"] = kPolicyVersion;
  j["kind"] = kind;
  j["actions"] = ActionSpaceJson(space);
  j["observation_size"] = observation_size;
  return j;
}

Error Stopped(const std::string& kind) { return Error{"fitting the " + kind + " policy was stopped"}; }

std::unique_ptr<Policy> LoadAnyPolicy(const JsonCursor& json) {
  engine::CheckHeader(json, kPolicyFormat, kPolicyVersion);
  const ActionSpace space = LoadActionSpace(json["actions"]);
  const int d = static_cast<int>(json["observation_size"].Int(1, kMaxObservationSize));
  const std::string kind = json["kind"].String();
  if (kind == "tabular") return LoadTabular(json, space, d);
  if (kind == "linear-softmax") return LoadLinear(json, space, d);
  if (kind == "knn") return LoadKnn(json, space, d);
  if (kind == "mlp") return LoadMlp(json, space, d);
  if (kind == "ensemble") return LoadEnsemble(json, space, d);
  throw JsonFormatError{json["kind"].pointer(), "unknown policy kind \"" + kind + "\" (expected " + PolicyKinds() +
                                                    " or ensemble)"};
}

}  // namespace detail

Action Policy::Act(const Eigen::VectorXd& observation) const {
  const Eigen::VectorXd out = Output(observation);
  Action a;
  if (actions_.Discrete()) {
    Eigen::Index best = 0;
    out.maxCoeff(&best);  // the first maximum: ties go to the lowest index
    a.index = static_cast<int>(best);
    return a;
  }
  a.value = out;
  if (actions_.low.size() == out.size() && actions_.high.size() == out.size())
    a.value = out.cwiseMax(actions_.low).cwiseMin(actions_.high);
  return a;
}

std::string PolicyKinds() { return "tabular, linear-softmax, knn, mlp"; }

Result<std::unique_ptr<Policy>> MakePolicy(const PolicySpec& spec, const ActionSpace& space, int observation_size) {
  using namespace detail;
  if (observation_size < 1 || observation_size > kMaxObservationSize)
    return Error{"a policy needs between 1 and " + std::to_string(kMaxObservationSize) +
                 " observation components, got " + std::to_string(observation_size)};
  if (space.Discrete() ? space.discrete > kMaxDiscreteActions
                       : (space.low.size() == 0 || space.low.size() > kMaxActionDimensions ||
                          space.high.size() != space.low.size()))
    return Error{"the action space is not one a policy can serve (discrete ≤ " + std::to_string(kMaxDiscreteActions) +
                 " actions, or 1 to " + std::to_string(kMaxActionDimensions) + " continuous components with low and high)"};
  if (spec.members < 1 || spec.members > kMaxMembers)
    return Error{"members must be in [1, " + std::to_string(kMaxMembers) + "], got " + std::to_string(spec.members)};
  if (spec.epochs < 0 || spec.epochs > kMaxEpochs)
    return Error{"epochs must be in [0, " + std::to_string(kMaxEpochs) + "], got " + std::to_string(spec.epochs)};
  if (!(spec.l2 >= 0) || !std::isfinite(spec.l2)) return Error{"l2 must be a finite number ≥ 0"};
  std::unique_ptr<Policy> policy;
  if (spec.kind == "tabular") {
    policy = MakeTabular(space, observation_size);
  } else if (spec.kind == "linear-softmax") {
    policy = MakeLinear(space, observation_size, spec.l2, spec.epochs);
  } else if (spec.kind == "knn") {
    if (spec.k < 1 || spec.k > kMaxK) return Error{"k must be in [1, " + std::to_string(kMaxK) + "], got " + std::to_string(spec.k)};
    policy = MakeKnn(space, observation_size, spec.k);
  } else if (spec.kind == "mlp") {
    if (spec.hidden < 1 || spec.hidden > kMaxHidden)
      return Error{"hidden must be in [1, " + std::to_string(kMaxHidden) + "], got " + std::to_string(spec.hidden)};
    if (!(spec.learning_rate > 0) || !std::isfinite(spec.learning_rate))
      return Error{"learning_rate must be a finite number > 0"};
    policy = MakeMlp(space, observation_size, spec.hidden, spec.learning_rate, spec.l2, spec.epochs);
  } else {
    return Error{"unknown policy kind \"" + spec.kind + "\" (expected one of " + PolicyKinds() + ")"};
  }
  if (spec.members > 1) return std::unique_ptr<Policy>(MakeEnsembleOf(std::move(policy), spec.members, observation_size));
  return policy;
}

Result<std::unique_ptr<EnsemblePolicy>> MakeEnsemble(const PolicySpec& spec, const ActionSpace& space,
                                                     int observation_size) {
  if (spec.members < 2)
    return Error{"an ensemble needs at least 2 members to have a doubt (members = " + std::to_string(spec.members) + ")"};
  PolicySpec one = spec;
  one.members = 1;
  Result<std::unique_ptr<Policy>> prototype = MakePolicy(one, space, observation_size);
  if (!prototype) return prototype.error();
  if (spec.members > detail::kMaxMembers)
    return Error{"members must be in [2, " + std::to_string(detail::kMaxMembers) + "], got " + std::to_string(spec.members)};
  return detail::MakeEnsembleOf(std::move(*prototype), spec.members, observation_size);
}

Result<std::unique_ptr<Policy>> LoadPolicy(const Json& json) {
  std::unique_ptr<Policy> policy;
  try {
    policy = detail::LoadAnyPolicy(JsonCursor(json, ""));
  } catch (const JsonFormatError& e) {
    return Error{"policy: at " + (e.pointer.empty() ? std::string("/") : e.pointer) + ": " + e.message};
  } catch (const Json::exception& e) {
    return Error{std::string("policy: ") + e.what()};
  } catch (const std::bad_alloc&) {
    return Error{"policy: out of memory while loading"};
  }
  return policy;
}

Status SavePolicyFile(const Policy& policy, const std::string& path) {
  if (!policy.Fitted()) return Error{path + ": not saved: the " + policy.Kind() + " policy is not trained"};
  return engine::SaveJson(path, policy.Save());
}

Result<std::unique_ptr<Policy>> LoadPolicyFile(const std::string& path) {
  std::unique_ptr<Policy> policy;
  Status s = engine::LoadJsonDocument(path, [&](const JsonCursor& root) { policy = detail::LoadAnyPolicy(root); });
  if (!s) return s.error();
  return policy;
}

}  // namespace apprentice::imitation
