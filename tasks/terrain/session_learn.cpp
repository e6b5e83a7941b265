// The terrain task's learning (the three HAL variants) and crossings of the open map with learned
// or flat weights (session.h).

#include "tasks/terrain/session.h"

#include "tasks/terrain/session_internal.h"
#include "engine/plural.h"

namespace apprentice::tasks::terrain {

namespace tr = tasks::terrain;
namespace ln = learners;
using engine::PackRgba;
using engine::Vec2;

using namespace detail;

// ---- learning ----

std::vector<ln::LearnerInfo> TerrainTask::Learners() const {
  // HAL's three variants, each explaining its own iterations (tasks/terrain/hal_learners.h)
  return tr::HalLearners().All();
}

std::shared_ptr<const tr::TerrainModel> TerrainTask::Model() {
  if (!model_ || model_version_ != map_version_) {
    model_ = std::make_shared<const tr::TerrainModel>(tr::TerrainModel::Build(map_));
    model_version_ = map_version_;
  }
  return model_;
}

Result<learners::BuiltRun> TerrainTask::BuildRun(const ln::LearnerInfo& info, const ln::ParamValues& params) {
  if (Status s = ln::CheckParams(info, params); !s) return s.error();
  const tr::HalVariant variant = tr::HalVariantOf(info.id);
  if (demo_.body_path.size() < 2)
    return Error{"no body path to learn from: draw one (Demonstrate tab, Path tool P), or open the training preset"};
  if (variant != tr::HalVariant::kBodyOnly && demo_.labels.empty())
    return Error{"no footstep labels to learn from: label some (Demonstrate tab ▸ Label footsteps), or choose hal-body"};
  auto param = [&](const char* name) {
    auto it = params.find(name);
    return it != params.end() ? it->second : info.Param(name)->default_value;
  };
  tr::HalOptions options = tr::HalOptions::For(variant);
  options.iterations = static_cast<int>(param("iterations"));
  options.rate = param("rate");
  options.regularization = param("regularization");
  options.path_loss = param("path_loss");
  auto data = std::make_shared<RunData>();
  data->model = Model();
  Result<tr::HalProblem> problem = tr::BuildProblem(*data->model, demo_, options.path_loss);
  if (!problem) return problem.error();
  const Eigen::VectorXd phi = problem->demo_phi;
  Result<std::unique_ptr<tr::HalLearner>> hal = tr::HalLearner::Create(std::move(*problem), options);
  if (!hal) return hal.error();
  learners::BuiltRun built;
  built.run = std::make_unique<learners::LearnerRun>();
  learners::LearnerRun& run = *built.run;
  run.learner_id = info.id;
  run.params = params;
  run.feature_names = tr::FeatureNames();
  // the records' μ is Φ(P*) / length (features per metre of the planned path): μ_E likewise
  run.mu_expert = phi / std::max(1e-12, phi[tr::kBias]);
  run.scaled = true;
  run.budget = options.iterations;
  run.document_version = version_;
  run.task_data = data;
  built.learner = std::make_unique<PublishingLearner>(std::move(*hal), info.id, map_.name, learned_);
  learned_cache_.record = nullptr;
  return built;
}

// ---- crossing ----

Eigen::VectorXd TerrainTask::LearnedWeights(std::string* name) const {
  const LearnedBox::Value v = learned_->Get();
  if (name)
    *name = "learned (" + v.learner + ", " + engine::Count(v.iterations, "iteration") + " on " + v.terrain + ")";
  return v.weights;
}

Status TerrainTask::Cross(bool learned, int pair) {
  std::string name = "flat";
  Eigen::VectorXd w = tr::FlatWeights();
  if (learned) {
    w = LearnedWeights(&name);
    if (w.size() != tr::kNumWeights) return Error{"nothing learned yet: learn on the training board first (Learn tab)"};
  }
  tr::Point start, goal;
  if (cross_start_ && cross_goal_) {
    start = *cross_start_, goal = *cross_goal_;
  } else {
    const auto pairs = tr::EvaluationPairs(map_);
    if (pair < 0 || pair >= static_cast<int>(pairs.size()))
      return Error{"start/goal pair " + std::to_string(pair) + " does not exist (0.." + std::to_string(pairs.size() - 1) + ")"};
    start = pairs[static_cast<size_t>(pair)].first, goal = pairs[static_cast<size_t>(pair)].second;
  }
  TerrainCrossing c;
  c.weights_name = name;
  c.weights = w;
  c.start = start, c.goal = goal;
  c.map_version = map_version_;
  // the plan and the footsteps on the worker (a crossing takes tens of milliseconds); the model and
  // the parameters are immutable values it shares
  cross_request_ = cross_worker_.Request([c, model = Model(), q = q_](uint64_t, std::stop_token) mutable {
    c.execution = tr::Execute(*model, q, c.weights, c.start, c.goal);
    c.playing = !c.execution.steps.empty();
    return std::make_shared<const TerrainCrossing>(std::move(c));
  });
  Say("crossing with the " + name + " weights…");
  return Status::Ok();
}

void TerrainTask::PollCrossings() {
  if (cross_worker_.LatestId() != cross_taken_) {
    cross_taken_ = cross_worker_.LatestId();
    TerrainCrossing c = *cross_worker_.Latest();
    if (CrossingCurrent() && crossing_->weights_name != c.weights_name) previous_ = std::move(crossing_);
    else if (!(previous_ && previous_->map_version == map_version_ && previous_->weights_name != c.weights_name)) previous_.reset();
    crossing_ = std::move(c);
    Say("crossing with the " + crossing_->weights_name + " weights: " + CrossingResult(), !crossing_->execution.success);
  }
  if (compare_worker_.LatestId() != compare_taken_) {
    compare_taken_ = compare_worker_.LatestId();
    comparison_ = compare_worker_.Latest()->rows;
    comparison_version_ = compare_worker_.Latest()->map_version;
  }
}

Status TerrainTask::WaitCrossings(double seconds) {
  const auto timeout = std::chrono::duration<double>(seconds);
  if ((cross_request_ && !cross_worker_.WaitFor(cross_request_, timeout)) ||
      (compare_request_ && !compare_worker_.WaitFor(compare_request_, timeout)))
    return Error{"the crossing did not finish within " + Fixed(seconds, 0) + " s"};
  PollCrossings();
  return Status::Ok();
}

Status TerrainTask::CompareCrossings() {
  std::string name;
  const Eigen::VectorXd learned = LearnedWeights(&name);
  std::vector<std::pair<std::string, Eigen::VectorXd>> sets;
  const LearnedBox::Value v = learned_->Get();
  if (learned.size() == tr::kNumWeights) sets.push_back({"learned (" + v.learner + ")", learned});
  sets.push_back({"flat", tr::FlatWeights()});
  compare_request_ = compare_worker_.Request([sets, pairs = tr::EvaluationPairs(map_), model = Model(), q = q_,
                                               version = map_version_](uint64_t, std::stop_token) {
    auto out = std::make_shared<Comparison>();
    out->map_version = version;
    for (const auto& [n, w] : sets) {
      CrossingSummary row{n};
      for (const auto& [s, g] : pairs) {
        const tr::Execution e = tr::Execute(*model, q, w, s, g);
        ++row.crossings;
        row.successes += e.success;
        row.bad_footholds += e.bad_footholds;
        row.falls += e.fell;
      }
      out->rows.push_back(row);
    }
    return std::shared_ptr<const Comparison>(std::move(out));
  });
  return Status::Ok();
}

void TerrainTask::SetCrossingPosition(double k) {
  if (!crossing_) return;
  crossing_->position = std::clamp(k, 0.0, static_cast<double>(crossing_->execution.steps.size()));
  crossing_->playing = false;
}

void TerrainTask::SetCrossingPlaying(bool on) {
  if (!crossing_) return;
  if (on && crossing_->position >= static_cast<double>(crossing_->execution.steps.size())) crossing_->position = 0;
  crossing_->playing = on;
}

void TerrainTask::FinishCrossingAnimation() {
  if (!crossing_) return;
  crossing_->position = static_cast<double>(crossing_->execution.steps.size());
  crossing_->playing = false;
}

void TerrainTask::ClearCrossEnds() { cross_start_.reset(), cross_goal_.reset(); }

std::string TerrainTask::PreviousResult() const {
  if (!previous_ || previous_->map_version != map_version_) return "";
  const tr::Execution& e = previous_->execution;
  if (!e.planned) return previous_->weights_name + ": no body path found";
  return previous_->weights_name + ": " + (e.success ? "crossed" : "failed") + ", " + (e.fell ? "fell, " : "") +
         std::to_string(e.bad_footholds) + " bad foothold" + (e.bad_footholds == 1 ? "" : "s");
}

std::string TerrainTask::CrossingResult() const {
  if (!crossing_) return "no crossing yet";
  const tr::Execution& e = crossing_->execution;
  std::string s;
  if (!e.planned) return "no body path found" + (e.failure.empty() ? "" : ": " + e.failure);
  s = e.success ? "crossed" : "failed";
  s += ": " + std::string(e.fell ? "fell" : "no fall") + ", " + std::to_string(e.bad_footholds) + " bad foothold" +
       (e.bad_footholds == 1 ? "" : "s") + " (2 allowed), " + engine::Count(static_cast<long long>(e.steps.size()), "step");
  if (e.fell && !e.failure.empty()) s += " — " + e.failure;  // where it fell
  return s;
}

}  // namespace apprentice::tasks::terrain
