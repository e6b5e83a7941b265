// The script's JSON report (docs/workbench.md, "The JSON report"): the world, the plan, the
// demonstrations, the learner and its runs, timings, screenshots and — after `commands` — the
// general command table.

#include <imgui.h>

#include <cmath>
#include <cstdio>

#include "engine/json_io.h"
#include "gui/render/layer_cache.h"
#include "gui/script.h"
#include "tasks/registry.h"

namespace apprentice::gui {

using engine::Json;

namespace {


Json VectorJson(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

Json MetricsJson(const Result<learners::LearnedMetrics>& m) {
  if (!m) return Json{{"error", m.error().message}};
  Json j{{"mu_distance_l2", m->mu_distance_l2}, {"mu_distance_linf", m->mu_distance_linf}, {"has_truth", m->has_truth}};
  if (m->has_truth) {
    j["value_expert"] = m->value_expert;
    j["value_learned"] = m->value_learned;
    j["value_difference"] = m->value_difference;
    j["policy_agreement"] = m->policy_agreement;
  }
  return j;
}

Json RunJson(const Learning& L, const LearnerRun& run, bool iterations) {
  Json j;
  j["id"] = run.learner_id;
  if (const learners::LearnerInfo* info = L.Find(run.learner_id)) j["params"] = learners::ParamsJson(*info, run.params);
  j["state"] = run.snapshot ? learners::RunnerStateName(run.snapshot->state) : "waiting";
  j["features"] = run.feature_names;
  j["mu_expert"] = VectorJson(run.mu_expert);
  const auto& history = run.snapshot ? run.snapshot->history : std::vector<RecordPtr>{};
  j["iteration_count"] = history.size();
  if (iterations) {
    Json list = Json::array();
    for (const RecordPtr& r : history)
      list.push_back({{"iteration", r->iteration}, {"objective_name", r->objective_name}, {"objective", r->objective},
                      {"weights", VectorJson(r->weights)}, {"converged", r->converged}});
    j["iterations"] = list;
  }
  if (run.snapshot) {
    j["learned_weights"] = VectorJson(run.snapshot->learned.weights);
    j["converged"] = run.snapshot->learned.converged;
  }
  j["metrics"] = MetricsJson(L.Metrics(run));
  return j;
}

Json LearnerReport(const Workspace& ws) {
  const Learning& L = ws.learning();
  Json j;
  j["learner"] = L.info().id;
  j["params"] = learners::ParamsJson(L.info(), L.params());
  j["teach"] = L.teach();
  j["scene_follows"] = L.scene_follows();
  j["stale"] = L.stale();
  j["state"] = L.stale() ? "stale" : learners::RunnerStateName(L.state());
  j["status"] = L.StatusLine();
  if (const LearnerRun* run = L.run()) {
    j["run"] = RunJson(L, *run, true);
    j["selected_iteration"] = L.selected();
    j["selected_weights"] = VectorJson(L.SelectedWeights());
    if (RecordPtr shown = L.SceneRecord()) {  // what the scene shows: at a mixture's stop, its representative's
      j["scene_weights"] = VectorJson(shown->weights);
      j["scene_iteration"] = shown->iteration;
      j["scene_note"] = L.SceneNote();
    }
    const LearnedPath& path = L.SelectedPath();
    if (std::optional<Json> cells = ws.active().PathStatesJson(*run, path)) {
      j["selected_path"] = {{"cells", *cells}, {"policy_index", path.policy_index}, {"policy", path.policy},
                            {"reaches_goal", path.reaches_goal}};
    }
    if (L.teach()) {
      j["explanation"] = L.Explanation();
      j["caption"] = L.TeachCaption();
    }
  }
  Json compare = Json::array();
  for (const auto& run : L.compare()) {
    Json c = RunJson(L, *run, false);
    std::optional<Json> cells = run->path_done ? ws.active().PathStatesJson(*run, run->path) : std::nullopt;
    if (cells) {
      c["path"] = {{"cells", *cells}, {"policy_index", run->path.policy_index}, {"policy", run->path.policy},
                   {"reaches_goal", run->path.reaches_goal}};
    }
    compare.push_back(c);
  }
  j["compare"] = compare;
  return j;
}

Json RectJson(const ScreenRect& r) {
  if (r.w <= 0.0f || r.h <= 0.0f) return nullptr;  // not shown
  return Json::array({std::round(r.x), std::round(r.y), std::round(r.w), std::round(r.h)});
}

}  // namespace

Json ScriptRunner::LayoutJson() const {
  const LayoutGeometry& g = app_.Geometry();
  Json plots = Json::array();
  for (const ScreenRect& p : g.plots) plots.push_back(RectJson(p));
  const SceneGeometry& s = g.scene;
  return Json{{"window", RectJson(g.window)}, {"scene_pane", RectJson(g.scene_pane)}, {"panel", RectJson(g.panel)},
              {"plots_column", RectJson(g.plots_column)}, {"plots", plots}, {"plots_under", g.plots_under},
              {"scene", RectJson(s.scene)}, {"world", RectJson(s.world)}, {"caption", RectJson(s.caption)},
              {"banner", RectJson(s.banner)}, {"legend", RectJson(s.legend)}, {"scene_font", s.font},
              {"font", ImGui::GetCurrentContext() ? ImGui::GetFontSize() : 0.0f},
              {"present", app_.settings().present}, {"font_scale", app_.settings().font_scale},
              {"problems", app_.LayoutProblems()}};
}

Json ScriptRunner::StateAtScreenshot() const {
  Workspace& ws = const_cast<App&>(app_).workspace();
  Json section = ws.active().Report();
  if (section.contains("plan") && section["plan"].is_object()) section["plan"].erase("millis");
  const Learning& L = ws.learning();
  Json learner{{"learner", L.info().id}, {"state", L.stale() ? "stale" : learners::RunnerStateName(L.state())},
               {"iterations", L.records().size()}};
  if (L.run()) learner["selected_iteration"] = L.selected();
  return Json{{"task", ws.TaskId()}, {"dirty", ws.Dirty()}, {"can_undo", ws.CanUndo()}, {"can_redo", ws.CanRedo()},
              {"present", app_.settings().present}, {"font_scale", app_.settings().font_scale},
              {ws.TaskId(), section}, {"learner", learner}, {"layout", LayoutJson()}};
}

Json ScriptRunner::Report() const {
  App& app = const_cast<App&>(app_);
  Workspace& ws = app.workspace();
  Json r;
  r["format"] = "apprentice.workbench-report";
  r["version"] = 1;
  r["script"] = options_.script_path;
  r["ok"] = error_.empty();
  if (!error_.empty()) r["error"] = {{"line", error_line_}, {"message", error_}};
  r["platform"] = app.platform().Describe();
  const Int2 fb = app.platform().FramebufferSize();
  r["size"] = Json::array({fb.x, fb.y});
  r["frames"] = app.stats().frames;
  Json shots = Json::array();
  for (const Shot& s : shots_)
    shots.push_back({{"name", s.name}, {"file", s.file}, {"line", s.line}, {"frame", s.frame}, {"state", s.state}});
  r["screenshots"] = shots;
  r["task"] = ws.TaskId();
  // one section per visited task under its id, kept when another task is active; the first
  // registered task's fields also at the top level while it is active, as report.json had them
  // before there were other tasks
  const std::string first = tasks::Tasks().front().id;
  Json plan_ms = Json::object();
  for (const Task* task : ws.VisitedTasks()) {
    Json section = task->Report();
    // wall-clock times go to "timing", so two runs of a script give the same sections
    if (section.contains("plan") && section["plan"].is_object() && section["plan"].contains("millis")) {
      plan_ms[task->Id()] = section["plan"]["millis"];
      section["plan"].erase("millis");
    }
    if (task == ws.task() && task->Id() == first)
      for (const auto& item : section.items()) r[item.key()] = item.value();
    r[task->Id()] = std::move(section);
  }
  // the document fields of the active task, whichever it is
  r["dirty"] = ws.Dirty();
  r["can_undo"] = ws.CanUndo();
  r["can_redo"] = ws.CanRedo();
  if (ws.TaskId() != first) r.erase("undo_depth"), r.erase("redo_depth");  // only the gridworld counts them
  r["overlays"]["path"] = ws.overlays().learned_path;
  r["message"] = ws.message().text;
  r["last_error"] = app.last_error();
  r["asking"] = app.asking();
  if (!app.file_dialog().empty()) {
    FileBrowser& b = app.file_browser();
    Json entries = Json::array();
    for (const FileEntry& e : b.entries()) entries.push_back(e.folder ? e.name + "/" : e.name);
    r["file_dialog"] = {{"name", app.file_dialog()}, {"folder", b.folder()}, {"field", b.field()},
                        {"error", b.error()}, {"replacing", b.replacing()}, {"entries", entries}};
  } else {
    r["file_dialog"] = nullptr;
  }
  // a menu or dialog open after the last frame (ImGui's popup stack outlives the frame)
  r["popup_open"] = ImGui::GetCurrentContext() && ImGui::IsPopupOpen("", ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel);
  r["tried_failures"] = tried_failures_;
  // the texture cache (gui/render/layer_cache.h): how often a static layer was drawn into a texture
  r["renderer"] = {{"layer_renders", LayerRenders()}, {"cached_textures", CachedLayerTextures()}};
  Json timing;
  timing["startup_ms"] = app.stats().startup_ms;
  std::vector<double> ms = app.stats().frame_ms;
  if (!ms.empty()) ms.erase(ms.begin());  // frame 1 compiles shaders; startup_ms covers it
  double median, p99, max;
  Percentiles(ms, &median, &p99, &max);
  timing["frame_ms_median"] = median;
  timing["frame_ms_p99"] = p99;
  timing["frame_ms_max"] = max;
  timing["plan_ms"] = plan_ms;  // the newest plan's solve time, per task that plans (gridworld)
  Json benches = Json::array();
  for (const Bench& b : benches_)
  {
    Json jb{{"frames", b.frames}, {"variant", b.variant}, {"median_ms", b.median_ms}, {"p99_ms", b.p99_ms}, {"max_ms", b.max_ms},
            {"mean_ms", b.mean_ms}, {"ui_median_ms", b.ui_median_ms}, {"render_median_ms", b.render_median_ms}};
    if (b.variant == "learn") jb["learner"] = {{"id", b.learner}, {"iterations_during_bench", b.iterations}, {"state_after", b.learner_state}};
    benches.push_back(jb);
  }
  timing["bench"] = benches;
  r["timing"] = timing;
  if (list_commands_) {  // `commands`: the general table, then the active task's
    r["commands"] = commands_.HelpJson();
    if (const tasks::CommandTable* own = ws.task()->Commands())
      for (const Json& c : own->HelpJson()) r["commands"].push_back(c);
  }
  r["learner"] = LearnerReport(ws);
  r["layout"] = LayoutJson();  // the last frame's
  r["layouts"] = layouts_;     // `layout NAME`
  return r;
}

}  // namespace apprentice::gui
