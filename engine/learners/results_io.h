#pragma once
// The versioned result file of a learning run ("apprentice.learning_result", version 1): μ_E and
// its bookkeeping, every iteration record, the final weights, the mixture λ and its policies.
// Saved atomically (engine::SaveJson); loading errors name the file and the JSON pointer.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "engine/json_io.h"
#include "engine/learners/learner.h"
#include "engine/result.h"

namespace apprentice::learners {

inline constexpr const char* kLearningResultFormat = "apprentice.learning_result";
inline constexpr int kLearningResultVersion = 1;

/// Everything a result file holds. Thread contract: a value.
struct LearningRun {
  std::string algorithm;           ///< Learner::Name()
  engine::Json options = engine::Json::object();  ///< the options the run used
  std::string scenario;            ///< scenario name
  std::string scenario_digest;     ///< the task's digest of the scenario (hex), "" when unknown
  std::vector<std::string> feature_names;
  double gamma = 0.99;
  bool scaled = true;              ///< μ (and μ_E, t, ε) multiplied by (1−γ)
  Eigen::VectorXd mu_expert;       ///< μ̂_E of the demonstrations
  engine::Json demonstrations = engine::Json::object();  ///< count, lengths, truncation flags
  std::vector<std::shared_ptr<const IterationRecord>> history;
  LearnedResult learned;
  double seconds = 0.0;            ///< wall time of the whole run
};

/// The JSON document of a run.
engine::Json LearningRunToJson(const LearningRun& run);
/// Writes the run atomically.
Status SaveLearningRun(const std::string& path, const LearningRun& run);
/// Reads a run; every malformed value fails with "<path>: <json pointer>: expected ...".
Result<LearningRun> LoadLearningRun(const std::string& path);

/// One record as JSON (also the CLI's per-iteration progress object).
engine::Json IterationRecordToJson(const IterationRecord& record);

/// The iteration records as CSV, one row per iteration: iteration, objective_name, objective,
/// mu_distance (‖μ_E − μ_i‖₂), seconds, converged (1/0), one column per extra (every name any
/// record carries, in order of first appearance), then w_<feature>, mu_<feature>,
/// mu_bar_<feature> columns; empty cells where a record has no such value. A header row names
/// every column. Numbers are the shortest text that reads back as the same double
/// (std::to_chars); fields holding a comma, quote or line break are quoted (RFC 4180); lines end
/// with LF. An empty history gives the header alone.
std::string IterationRecordsCsv(const std::vector<std::string>& feature_names,
                                const Eigen::VectorXd& mu_expert,
                                const std::vector<std::shared_ptr<const IterationRecord>>& history);
/// Writes IterationRecordsCsv atomically.
Status SaveIterationRecordsCsv(const std::string& path, const std::vector<std::string>& feature_names,
                               const Eigen::VectorXd& mu_expert,
                               const std::vector<std::shared_ptr<const IterationRecord>>& history);

}  // namespace apprentice::learners
