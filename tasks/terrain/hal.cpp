#include "tasks/terrain/hal.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "engine/assert.h"

namespace apprentice::tasks::terrain {

TerrainModel TerrainModel::Build(HeightMap map) {
  TerrainModel m;
  m.map = std::move(map);
  m.features = ComputeFootholdFeatures(m.map);
  m.grid = ComputeBodyGrid(m.map, m.features);
  return m;
}

const char* VariantName(HalVariant v) {
  switch (v) {
    case HalVariant::kHierarchical: return "hierarchical";
    case HalVariant::kFootstepsOnly: return "footsteps-only";
    case HalVariant::kBodyOnly: return "body-only";
    case HalVariant::kFlat: return "flat";
  }
  return "?";
}

HalOptions HalOptions::For(HalVariant v) {
  HalOptions o;
  if (v == HalVariant::kFootstepsOnly) o.body_weight = 0.0;
  if (v == HalVariant::kBodyOnly) o.footstep_weight = 0.0;
  return o;
}

Eigen::VectorXd FlatWeights() {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(kNumWeights);
  w[kBias] = 1.0;
  return w;
}

Result<HalProblem> BuildProblem(const TerrainModel& model, const Demonstration& demo, double path_loss) {
  if (Status st = ValidateDemonstration(demo, model.map); !st) return st.error();
  if (!(path_loss >= 0)) return Error{"hal: the path loss must be >= 0"};
  HalProblem p;
  p.model = &model;
  const BodyGrid& g = model.grid;
  p.demo_path = RasterizePath(g, demo.body_path);
  if (p.demo_path.size() < 2) return Error{"demonstration: the body path is shorter than one lattice cell"};
  p.demo_phi = PathFeatures(g, p.demo_path);
  p.demo_length = p.demo_phi[kBias];
  p.path_loss.assign(static_cast<size_t>(g.width * g.height), path_loss);
  for (int c : p.demo_path)
    for (int db = -1; db <= 1; ++db)
      for (int da = -1; da <= 1; ++da) {
        const int a = c % g.width + da, b = c / g.width + db;
        if (g.Inside(a, b)) p.path_loss[static_cast<size_t>(g.Index(a, b))] = 0.0;
      }
  const int r = demo.search_radius;
  for (const FootstepLabel& l : demo.labels) {
    LabelCandidates lc;
    lc.label = model.features.Weighted(l.chosen.i, l.chosen.j);
    std::vector<CellIndex> cells;
    for (int dj = -r; dj <= r; ++dj)
      for (int di = -r; di <= r; ++di)
        if (model.map.Inside(l.nominal.i + di, l.nominal.j + dj)) cells.push_back({l.nominal.i + di, l.nominal.j + dj});
    lc.candidates.resize(kNumWeights, static_cast<Eigen::Index>(cells.size()));
    lc.loss.resize(static_cast<Eigen::Index>(cells.size()));
    for (size_t k = 0; k < cells.size(); ++k) {
      lc.candidates.col(static_cast<Eigen::Index>(k)) = model.features.Weighted(cells[k].i, cells[k].j);
      lc.loss[static_cast<Eigen::Index>(k)] =
          std::min(1.0, std::hypot(cells[k].i - l.chosen.i, cells[k].j - l.chosen.j) / 2.0);
    }
    p.labels.push_back(std::move(lc));
  }
  return p;
}

// ---- the learner ----

HalLearner::HalLearner(HalProblem problem, HalOptions options)
    : problem_(std::move(problem)), options_(options), w_(FlatWeights()), best_w_(w_) {}

Result<std::unique_ptr<HalLearner>> HalLearner::Create(HalProblem problem, HalOptions o) {
  if (!problem.model) return Error{"hal: no terrain"};
  if (!(o.body_weight >= 0) || !(o.footstep_weight >= 0) || o.body_weight + o.footstep_weight <= 0)
    return Error{"hal: the level weights must be >= 0 and not both 0"};
  if (!(o.regularization >= 0) || !(o.rate > 0) || o.iterations < 1 || !(o.min_bias > 0))
    return Error{"hal: regularization >= 0, rate > 0, iterations >= 1 and min_bias > 0 expected"};
  if (o.footstep_weight > 0 && o.body_weight == 0 && problem.labels.empty())
    return Error{"hal: footstep-only learning needs footstep labels"};
  return std::unique_ptr<HalLearner>(new HalLearner(std::move(problem), o));
}

Result<HalLearner::Evaluation> HalLearner::Evaluate(const Eigen::VectorXd& w) const {
  Evaluation e;
  e.gradient = options_.regularization * w;
  e.objective = 0.5 * options_.regularization * w.squaredNorm();
  e.plan_phi = Eigen::VectorXd::Zero(kNumWeights);
  if (options_.body_weight > 0) {
    const BodyGrid& g = problem_.model->grid;
    const std::vector<double> costs = CellCosts(g, w, &problem_.path_loss);
    Result<BodyPlan> plan = PlanBodyPath(g, costs, w[kTurn], problem_.demo_path.front(), problem_.demo_path.back());
    if (!plan) return plan.error();
    e.expanded = plan->expanded;
    e.plan_cost = plan->cost;
    e.demo_cost = w.dot(problem_.demo_phi);
    e.plan_phi = PathFeatures(g, plan->path);
    e.body_hinge = std::max(0.0, e.demo_cost - e.plan_cost) / problem_.demo_length;
    e.objective += options_.body_weight * e.body_hinge;
    if (e.body_hinge > 0) {
      const Eigen::VectorXd g_body = options_.body_weight * (problem_.demo_phi - e.plan_phi) / problem_.demo_length;
      e.body_gradient_norm = g_body.norm();
      e.gradient += g_body;
    }
  }
  if (options_.footstep_weight > 0 && !problem_.labels.empty()) {
    const double scale = options_.footstep_weight / static_cast<double>(problem_.labels.size());
    Eigen::VectorXd g_foot = Eigen::VectorXd::Zero(kNumWeights);
    for (const LabelCandidates& l : problem_.labels) {
      // one constraint (and slack) per candidate: w·ψ(label) + ℓ(j) ≤ w·ψ(j) + ξ_j, averaged over the area
      const double label_cost = w.dot(l.label);
      const Eigen::VectorXd costs = l.candidates.transpose() * w;
      const double m = static_cast<double>(costs.size());
      double hinge = 0;
      int cheaper = 0;
      for (Eigen::Index j = 0; j < costs.size(); ++j) {
        const double margin = label_cost - costs[j] + l.loss[j];
        if (costs[j] < label_cost - 1e-12) ++cheaper;
        if (margin <= 0) continue;
        hinge += margin / m;
        g_foot += (scale / m) * (l.label - l.candidates.col(j));
      }
      e.footstep_hinge += hinge / static_cast<double>(problem_.labels.size());
      if (cheaper > 0.1 * m) ++e.footstep_violations;
    }
    e.objective += options_.footstep_weight * e.footstep_hinge;
    e.footstep_gradient_norm = g_foot.norm();
    e.gradient += g_foot;
  }
  return e;
}

Result<std::shared_ptr<const learners::IterationRecord>> HalLearner::Step(std::stop_token stop) {
  APPRENTICE_ASSERT(!done_);
  if (stop.stop_requested()) return Error{"hal: cancelled"};
  const auto t0 = std::chrono::steady_clock::now();
  Result<Evaluation> ev = Evaluate(w_);
  if (!ev) return ev.error();
  const int t = static_cast<int>(history_.size()) + 1;
  const double alpha = options_.rate / std::sqrt(static_cast<double>(t));
  auto rec = std::make_shared<learners::IterationRecord>();
  rec->iteration = t;
  rec->weights = w_;
  rec->mu = ev->plan_phi / std::max(1e-12, ev->plan_phi[kBias]);
  rec->objective_name = "hinge";
  rec->objective = ev->objective;
  rec->extras = {{"body_hinge", ev->body_hinge},
                 {"footstep_hinge", ev->footstep_hinge},
                 {"footstep_violations", ev->footstep_violations},
                 {"alpha", alpha},
                 {"grad_norm", ev->gradient.norm()},
                 {"body_grad_norm", ev->body_gradient_norm},
                 {"footstep_grad_norm", ev->footstep_gradient_norm},
                 {"demo_cost", ev->demo_cost},
                 {"plan_cost", ev->plan_cost},
                 {"expanded", static_cast<double>(ev->expanded)}};
  if (history_.empty() || ev->objective < best_objective_) {
    best_objective_ = ev->objective;
    best_w_ = w_;
  }
  // projected subgradient step: w ≥ 0, w_bias ≥ min_bias
  w_ = (w_ - alpha * ev->gradient).cwiseMax(0.0);
  w_[kBias] = std::max(w_[kBias], options_.min_bias);
  done_ = t >= options_.iterations;
  rec->converged = ev->objective <= 0.5 * options_.regularization * w_.squaredNorm() + 1e-12;
  rec->planner.seconds = 0;
  rec->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  history_.push_back(rec);
  return std::shared_ptr<const learners::IterationRecord>(rec);
}

learners::LearnedResult HalLearner::Learned() const {
  return learners::SinglePolicyResult(best_w_, done_, nullptr, Eigen::VectorXd());
}

Result<Eigen::VectorXd> LearnWithOptions(const TerrainModel& training, const Demonstration& demo, HalVariant variant,
                                         const HalOptions& o) {
  if (variant == HalVariant::kFlat) return FlatWeights();
  Result<HalProblem> p = BuildProblem(training, demo, o.path_loss);
  if (!p) return p.error();
  Result<std::unique_ptr<HalLearner>> l = HalLearner::Create(std::move(p).value(), o);
  if (!l) return l.error();
  if (Status st = learners::RunToCompletion(**l, std::stop_token{}); !st) return st.error();
  return (*l)->BestWeights();
}

Result<Eigen::VectorXd> LearnVariant(const TerrainModel& training, const Demonstration& demo, HalVariant variant,
                                     int iterations) {
  HalOptions o = HalOptions::For(variant);
  o.iterations = iterations;
  return LearnWithOptions(training, demo, variant, o);
}

// ---- execution ----

CellIndex ChooseFoothold(const TerrainModel& model, const QuadrupedParams& q, const Eigen::VectorXd& w,
                         const NominalStep& step) {
  const Eigen::VectorXd wf = w.head(kNumFootFeatures);
  const Point hip = HipPosition(q, step.pose, step.leg);
  CellIndex best = step.nominal;
  double best_cost = std::numeric_limits<double>::infinity();
  int best_d2 = 0;
  const int r = q.search_radius;
  for (int dj = -r; dj <= r; ++dj)
    for (int di = -r; di <= r; ++di) {
      const CellIndex c{step.nominal.i + di, step.nominal.j + dj};
      if (!model.map.Inside(c.i, c.j)) continue;
      const Point p = model.map.CenterOf(c);
      if (std::hypot(p.x - hip.x, p.y - hip.y) > q.max_reach) continue;
      const double cost = model.features.psi.col(c.i + model.map.width * c.j).cast<double>().dot(wf);
      const int d2 = di * di + dj * dj;
      if (cost < best_cost - 1e-12 || (std::abs(cost - best_cost) <= 1e-12 && d2 < best_d2)) {
        best_cost = cost;
        best_d2 = d2;
        best = c;
      }
    }
  return best;
}

Execution Execute(const TerrainModel& model, const QuadrupedParams& q, const Eigen::VectorXd& w, Point start,
                  Point goal, int bad_limit) {
  Execution e;
  if (!model.map.Contains(start) || !model.map.Contains(goal)) {
    e.failure = "start or goal off the map";
    return e;
  }
  const BodyGrid& g = model.grid;
  Result<BodyPlan> plan = PlanBodyPath(g, CellCosts(g, w), std::max(0.0, w[kTurn]), g.CellOf(start), g.CellOf(goal));
  if (!plan) {
    e.failure = plan.error().message;
    return e;
  }
  e.planned = true;
  e.body_path.push_back(start);
  for (size_t k = 1; k + 1 < plan->path.size(); ++k) e.body_path.push_back(g.CenterOf(plan->path[k]));
  e.body_path.push_back(goal);
  for (const NominalStep& st : SteppingSequence(q, model.map, BodyPath(e.body_path))) {
    ExecutedStep ex{st, ChooseFoothold(model, q, w, st), {}};
    ex.verdict = JudgeFoothold(q, model.map, st.pose, st.leg, ex.foot);
    e.bad_footholds += ex.verdict.bad ? 1 : 0;
    e.steps.push_back(ex);
    if (ex.verdict.fall) {
      e.fell = true;
      e.failure = "fell at step " + std::to_string(st.index) + " (" + LegName(st.leg) + ")";
      break;
    }
  }
  if (!e.fell && e.bad_footholds > bad_limit)
    e.failure = std::to_string(e.bad_footholds) + " bad footholds (limit " + std::to_string(bad_limit) + ")";
  e.success = !e.fell && e.bad_footholds <= bad_limit;
  return e;
}

std::optional<FallExplanation> ExplainFall(const TerrainModel& model, const QuadrupedParams& q, const Eigen::VectorXd& w,
                                           const Execution& e) {
  if (!e.fell || e.steps.empty()) return std::nullopt;
  const ExecutedStep& fall = e.steps.back();
  const Eigen::VectorXd wf = w.head(kNumFootFeatures);
  auto psi = [&](CellIndex c) { return model.features.psi.col(c.i + model.map.width * c.j).cast<double>().eval(); };
  FallExplanation x;
  x.step = fall.step.index;
  x.leg = fall.step.leg;
  x.chosen = fall.foot;
  x.chosen_cost = psi(fall.foot).dot(wf);
  // the candidates ChooseFoothold weighed (the area, in reach), restricted to those the judge accepts
  const Point hip = HipPosition(q, fall.step.pose, fall.step.leg);
  const int r = q.search_radius;
  for (int dj = -r; dj <= r; ++dj)
    for (int di = -r; di <= r; ++di) {
      const CellIndex c{fall.step.nominal.i + di, fall.step.nominal.j + dj};
      if (!model.map.Inside(c.i, c.j)) continue;
      const Point p = model.map.CenterOf(c);
      if (std::hypot(p.x - hip.x, p.y - hip.y) > q.max_reach) continue;
      const FootholdVerdict v = JudgeFoothold(q, model.map, fall.step.pose, fall.step.leg, c);
      if (v.bad || v.fall) continue;
      const double cost = psi(c).dot(wf);
      if (!x.has_good || cost < x.good_cost) x.has_good = true, x.good_cost = cost, x.best_good = c;
    }
  if (x.has_good) {
    const Eigen::VectorXd d = wf.cwiseProduct(psi(x.chosen) - psi(x.best_good));
    for (int k = 0; k < kNumFootFeatures; ++k)
      if (std::abs(d[k]) >= 0.01) x.contributions.push_back({FeatureNames()[static_cast<size_t>(k)], d[k]});
    std::sort(x.contributions.begin(), x.contributions.end(),
              [](const auto& a, const auto& b) { return std::abs(a.second) > std::abs(b.second); });
  }
  return x;
}

void DrawExecution(const TerrainModel& model, const QuadrupedParams& q, const Execution& e, size_t k,
                   engine::DrawList* out) {
  DrawBodyPath(model.map, e.body_path, engine::PackRgba(255, 255, 255, 220), out);
  if (e.steps.empty()) return;
  k = std::min(k, e.steps.size() - 1);
  const BodyPose pose0 = e.steps.front().step.pose;
  std::array<Point, 4> feet;
  std::array<bool, 4> bad{};
  for (int leg = 0; leg < 4; ++leg) feet[static_cast<size_t>(leg)] = HipPosition(q, pose0, leg);
  const float r = static_cast<float>(0.012 / model.map.cell_size);
  for (size_t s = 0; s <= k; ++s) {
    const ExecutedStep& ex = e.steps[s];
    feet[static_cast<size_t>(ex.step.leg)] = model.map.CenterOf(ex.foot);
    bad[static_cast<size_t>(ex.step.leg)] = ex.verdict.bad;
    out->discs.push_back({{ex.foot.i + 0.5f, ex.foot.j + 0.5f}, r,
                          ex.verdict.bad ? engine::PackRgba(230, 40, 40, 200) : engine::PackRgba(40, 90, 230, 160), 0, 0});
  }
  DrawQuadruped(q, model.map, e.steps[k].step.pose, feet, bad, out);
}

void DrawFootholdCost(const TerrainModel& model, const Eigen::VectorXd& w, uint64_t version, engine::DrawList* out) {
  const Eigen::VectorXd cost = model.features.psi.cast<double>().transpose() * w.head(kNumFootFeatures);
  std::vector<double> sorted(cost.data(), cost.data() + cost.size());
  std::sort(sorted.begin(), sorted.end());
  const double lo = sorted[sorted.size() / 50], hi = sorted[sorted.size() - 1 - sorted.size() / 50];
  const double span = std::max(1e-12, hi - lo);
  engine::CellField field;
  field.width = model.map.width;
  field.height = model.map.height;
  field.version = version;
  field.colors.resize(static_cast<size_t>(cost.size()));
  for (Eigen::Index k = 0; k < cost.size(); ++k) {
    const double t = std::clamp((cost[k] - lo) / span, 0.0, 1.0);
    // 0: (20, 30, 90), 0.5: (240, 220, 60), 1: (200, 30, 30)
    const double u = t < 0.5 ? t * 2 : (t - 0.5) * 2;
    const double r = t < 0.5 ? 20 + u * 220 : 240 - u * 40, g = t < 0.5 ? 30 + u * 190 : 220 - u * 190,
                 b = t < 0.5 ? 90 - u * 30 : 60 - u * 30;
    field.colors[static_cast<size_t>(k)] =
        engine::PackRgba(static_cast<uint32_t>(r), static_cast<uint32_t>(g), static_cast<uint32_t>(b));
  }
  out->fields.push_back(std::move(field));
}

std::vector<std::pair<Point, Point>> EvaluationPairs(const HeightMap& map) {
  const double w = map.WidthMetres(), h = map.HeightMetres();
  constexpr double kStarts[5] = {0.2, 0.35, 0.5, 0.65, 0.8};
  constexpr double kGoals[5] = {0.3, 0.6, 0.5, 0.4, 0.75};
  std::vector<std::pair<Point, Point>> pairs;
  for (int k = 0; k < 5; ++k) pairs.push_back({{0.3, kStarts[k] * h}, {w - 0.3, kGoals[k] * h}});
  return pairs;
}

Result<EvaluationReport> EvaluateVariants(const TerrainModel& training, const Demonstration& demo,
                                          const std::vector<const TerrainModel*>& tests, const EvaluationOptions& options) {
  EvaluationReport report;
  const QuadrupedParams q;
  for (HalVariant v : {HalVariant::kHierarchical, HalVariant::kFootstepsOnly, HalVariant::kBodyOnly, HalVariant::kFlat}) {
    HalOptions o = HalOptions::For(v);
    o.iterations = options.iterations;
    if (v == HalVariant::kHierarchical) {
      o.body_weight = options.body_weight;
      o.footstep_weight = options.footstep_weight;
    }
    Result<Eigen::VectorXd> w = LearnWithOptions(training, demo, v, o);
    if (!w) return Error{std::string(VariantName(v)) + ": " + w.error().message};
    report.weights.push_back({VariantName(v), *w});
  }
  for (const TerrainModel* t : tests)
    for (const auto& [name, w] : report.weights) {
      EvaluationRow row;
      row.terrain = t->map.name;
      row.variant = name;
      const auto pairs = EvaluationPairs(t->map);
      for (size_t k = 0; k < pairs.size(); ++k) {
        const Execution e = Execute(*t, q, w, pairs[k].first, pairs[k].second);
        if (options.explain_falls)
          if (auto why = ExplainFall(*t, q, w, e)) report.falls.push_back({t->map.name, name, static_cast<int>(k), *why});
        ++row.crossings;
        row.successes += e.success ? 1 : 0;
        row.bad_footholds += e.bad_footholds;
        row.falls += e.fell ? 1 : 0;
        row.steps += static_cast<int>(e.steps.size());
      }
      report.rows.push_back(row);
    }
  return report;
}

}  // namespace apprentice::tasks::terrain
