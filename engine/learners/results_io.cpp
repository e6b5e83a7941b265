#include "engine/learners/results_io.h"

#include <algorithm>
#include <charconv>

namespace apprentice::learners {
namespace {

using engine::Json;
using engine::JsonCursor;

Json VectorJson(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

Eigen::VectorXd ReadVector(const JsonCursor& c, Eigen::Index expected = -1) {
  const size_t n = c.ArraySize();
  if (expected >= 0 && n != static_cast<size_t>(expected))
    c.Fail("an array of " + std::to_string(expected) + " numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(n));
  for (size_t i = 0; i < n; ++i) v[static_cast<Eigen::Index>(i)] = c.At(i).Number();
  return v;
}

Json PolicyJson(const engine::Policy& p) {
  if (p.IsDeterministic()) return Json{{"num_actions", p.num_actions()}, {"actions", p.Actions()}};
  Json rows = Json::array();
  for (int s = 0; s < p.num_states(); ++s) {
    const auto row = p.Probabilities().row(s);
    rows.push_back(std::vector<double>(row.data(), row.data() + row.size()));
  }
  return Json{{"num_actions", p.num_actions()}, {"probabilities", rows}};
}

engine::Policy ReadPolicy(const JsonCursor& c) {
  const int num_actions = static_cast<int>(c["num_actions"].Int(1, 1 << 20));
  if (auto actions = c.Find("actions")) {
    std::vector<engine::ActionId> a(actions->ArraySize());
    for (size_t s = 0; s < a.size(); ++s) a[s] = static_cast<engine::ActionId>(actions->At(s).Int(0, num_actions - 1));
    return engine::Policy::Deterministic(std::move(a), num_actions);
  }
  const JsonCursor rows = c["probabilities"];
  engine::PolicyTable table(static_cast<Eigen::Index>(rows.ArraySize()), num_actions);
  for (size_t s = 0; s < rows.ArraySize(); ++s) {
    const JsonCursor row = rows.At(s);
    if (row.ArraySize() != static_cast<size_t>(num_actions)) row.Fail(std::to_string(num_actions) + " probabilities");
    double sum = 0.0;
    for (int a = 0; a < num_actions; ++a) sum += table(static_cast<Eigen::Index>(s), a) = row.At(a).Number(0.0, 1.0);
    if (std::abs(sum - 1.0) > 1e-6) row.Fail("probabilities summing to 1 (sum " + std::to_string(sum) + ")");
    table.row(static_cast<Eigen::Index>(s)) /= sum;
  }
  return engine::Policy::Stochastic(std::move(table));
}

}  // namespace

Json IterationRecordToJson(const IterationRecord& r) {
  Json extras = Json::object();
  for (const auto& [k, v] : r.extras) extras[k] = v;
  Json j{{"iteration", r.iteration},
         {"weights", VectorJson(r.weights)},
         {"objective_name", r.objective_name},
         {"objective", r.objective},
         {"extras", extras}};
  if (r.mu.size()) j["mu"] = VectorJson(r.mu);
  if (r.mu_bar.size()) j["mu_bar"] = VectorJson(r.mu_bar);
  if (r.lambda.size()) j["lambda"] = VectorJson(r.lambda);
  j["planner"] = Json{{"sweeps", r.planner.sweeps},
                      {"residual", r.planner.residual},
                      {"converged", r.planner.converged},
                      {"seconds", r.planner.seconds}};
  j["seconds"] = r.seconds;
  j["converged"] = r.converged;
  return j;
}

Json LearningRunToJson(const LearningRun& run) {
  Json iterations = Json::array();
  for (const auto& r : run.history) iterations.push_back(IterationRecordToJson(*r));
  Json policies = Json::array();
  for (const auto& p : run.learned.policies) policies.push_back(PolicyJson(*p));
  Json policy_mu = Json::array();
  for (const auto& mu : run.learned.policy_mu) policy_mu.push_back(VectorJson(mu));
  return Json{{"format", kLearningResultFormat},
              {"version", kLearningResultVersion},
              {"algorithm", run.algorithm},
              {"options", run.options},
              {"scenario", run.scenario},
              {"scenario_digest", run.scenario_digest},
              {"feature_names", run.feature_names},
              {"gamma", run.gamma},
              {"scaled", run.scaled},
              {"mu_expert", VectorJson(run.mu_expert)},
              {"demonstrations", run.demonstrations},
              {"seconds", run.seconds},
              {"iterations", iterations},
              {"final",
               Json{{"weights", VectorJson(run.learned.weights)},
                    {"lambda", VectorJson(run.learned.lambda)},
                    {"mu_mix", VectorJson(run.learned.mu_mix)},
                    {"closest_single", run.learned.closest_single},
                    {"converged", run.learned.converged},
                    {"policy_mu", policy_mu},
                    {"policies", policies}}}};
}

Status SaveLearningRun(const std::string& path, const LearningRun& run) {
  return engine::SaveJson(path, LearningRunToJson(run));
}

Result<LearningRun> LoadLearningRun(const std::string& path) {
  LearningRun run;
  Status st = engine::LoadJsonDocument(path, [&](const JsonCursor& root) {
    engine::CheckHeader(root, kLearningResultFormat, kLearningResultVersion);
    run.algorithm = root["algorithm"].String();
    run.options = root["options"].raw();
    run.scenario = root["scenario"].String();
    run.scenario_digest = root["scenario_digest"].String();
    const JsonCursor names = root["feature_names"];
    for (size_t i = 0; i < names.ArraySize(); ++i) run.feature_names.push_back(names.At(i).String());
    const auto k = static_cast<Eigen::Index>(run.feature_names.size());
    run.gamma = root["gamma"].Number(0.0, 1.0);
    run.scaled = root["scaled"].Bool();
    run.mu_expert = ReadVector(root["mu_expert"], k);
    run.demonstrations = root["demonstrations"].raw();
    run.seconds = root["seconds"].Number();
    const JsonCursor its = root["iterations"];
    for (size_t i = 0; i < its.ArraySize(); ++i) {
      const JsonCursor c = its.At(i);
      auto r = std::make_shared<IterationRecord>();
      r->iteration = static_cast<int>(c["iteration"].Int(0, 1 << 30));
      r->weights = ReadVector(c["weights"], k);
      r->objective_name = c["objective_name"].String();
      r->objective = c["objective"].Number();
      const JsonCursor extras = c["extras"];
      if (!extras.raw().is_object()) extras.Fail("an object of named numbers");
      for (const auto& [name, value] : extras.raw().items()) r->extras.emplace_back(name, extras[name].Number());
      if (auto mu = c.Find("mu")) r->mu = ReadVector(*mu, k);
      if (auto mu_bar = c.Find("mu_bar")) r->mu_bar = ReadVector(*mu_bar, k);
      if (auto lambda = c.Find("lambda")) r->lambda = ReadVector(*lambda);
      const JsonCursor p = c["planner"];
      r->planner.sweeps = static_cast<int>(p["sweeps"].Int(0, INT32_MAX));
      r->planner.residual = p["residual"].Number();
      r->planner.converged = p["converged"].Bool();
      r->planner.seconds = p["seconds"].Number();
      r->seconds = c["seconds"].Number();
      r->converged = c["converged"].Bool();
      run.history.push_back(r);
    }
    const JsonCursor fin = root["final"];
    run.learned.weights = ReadVector(fin["weights"], k);
    run.learned.closest_single = static_cast<int>(fin["closest_single"].Int(-1, 1 << 30));
    run.learned.converged = fin["converged"].Bool();
    const JsonCursor policies = fin["policies"];
    int num_states = -1;
    for (size_t i = 0; i < policies.ArraySize(); ++i) {
      engine::Policy p = ReadPolicy(policies.At(i));
      if (num_states >= 0 && p.num_states() != num_states)
        policies.At(i).Fail("a policy over " + std::to_string(num_states) + " states, like the first");
      num_states = p.num_states();
      run.learned.policies.push_back(std::make_shared<const engine::Policy>(std::move(p)));
    }
    const JsonCursor policy_mu = fin["policy_mu"];
    if (policy_mu.ArraySize() != policies.ArraySize()) policy_mu.Fail("one μ per policy");
    for (size_t i = 0; i < policy_mu.ArraySize(); ++i) run.learned.policy_mu.push_back(ReadVector(policy_mu.At(i), k));
    const JsonCursor lambda = fin["lambda"];
    run.learned.lambda = ReadVector(lambda, static_cast<Eigen::Index>(policies.ArraySize()));
    if (run.learned.lambda.size() && ((run.learned.lambda.array() < -1e-12).any() ||
                                      std::abs(run.learned.lambda.sum() - 1.0) > 1e-9))
      lambda.Fail("mixture weights on the simplex (non-negative, summing to 1)");
    run.learned.mu_mix = ReadVector(fin["mu_mix"], run.learned.lambda.size() ? k : 0);
    if (run.learned.closest_single >= static_cast<int>(policies.ArraySize()))
      fin["closest_single"].Fail("an index below the number of policies");
  });
  if (!st) return st.error();
  return run;
}

namespace {

// RFC 4180: a field holding a comma, a quote or a line break is quoted, quotes doubled
std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

// the shortest text that reads back as the same double (std::to_chars round-trips exactly)
void AppendNumber(std::string& out, double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, ec == std::errc() ? end : buf);
}

// one cell per feature: the vector's values, or empty cells when it has none (or the wrong size)
void AppendVector(std::string& row, const Eigen::VectorXd& v, size_t k) {
  for (size_t i = 0; i < k; ++i) {
    row += ',';
    if (static_cast<size_t>(v.size()) == k) AppendNumber(row, v[static_cast<Eigen::Index>(i)]);
  }
}

}  // namespace

std::string IterationRecordsCsv(const std::vector<std::string>& feature_names, const Eigen::VectorXd& mu_expert,
                                const std::vector<std::shared_ptr<const IterationRecord>>& history) {
  // the extras' columns: every name any record carries, in order of first appearance
  std::vector<std::string> extras;
  for (const auto& r : history)
    for (const auto& [name, value] : r->extras)
      if (std::find(extras.begin(), extras.end(), name) == extras.end()) extras.push_back(name);
  const size_t k = feature_names.size();
  std::string csv = "iteration,objective_name,objective,mu_distance,seconds,converged";
  for (const std::string& name : extras) csv += ',' + CsvField(name);
  for (const char* prefix : {"w_", "mu_", "mu_bar_"})
    for (const std::string& f : feature_names) csv += ',' + CsvField(prefix + f);
  csv += '\n';
  for (const auto& r : history) {
    csv += std::to_string(r->iteration);
    csv += ',' + CsvField(r->objective_name) + ',';
    AppendNumber(csv, r->objective);
    csv += ',';
    if (r->mu.size() && r->mu.size() == mu_expert.size()) AppendNumber(csv, (mu_expert - r->mu).norm());
    csv += ',';
    AppendNumber(csv, r->seconds);
    csv += r->converged ? ",1" : ",0";
    for (const std::string& name : extras) {
      csv += ',';
      for (const auto& [key, value] : r->extras)
        if (key == name) {
          AppendNumber(csv, value);
          break;
        }
    }
    AppendVector(csv, r->weights, k);
    AppendVector(csv, r->mu, k);
    AppendVector(csv, r->mu_bar, k);
    csv += '\n';
  }
  return csv;
}

Status SaveIterationRecordsCsv(const std::string& path, const std::vector<std::string>& feature_names,
                               const Eigen::VectorXd& mu_expert,
                               const std::vector<std::shared_ptr<const IterationRecord>>& history) {
  return engine::WriteFileAtomic(path, IterationRecordsCsv(feature_names, mu_expert, history));
}

}  // namespace apprentice::learners
