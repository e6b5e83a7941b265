// The Learn tab (docs/workbench.md "Learning"): the learner and its declared parameters (the form
// is generated from engine/learners/registry.h), Run / Pause / Step / Reset / Cancel, progress,
// the timeline over iterations that every view follows, Teach mode's explanation, and inner tabs
// for the learned weights, the feature-space and convergence plots, and Compare. It reads the
// runner's newest snapshot through the workspace's Learning each frame and never waits on it.

#include <imgui.h>
#include <imgui_internal.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "engine/plural.h"
#include "gui/views/imitation_views.h"
#include "gui/views/learner_label.h"
#include "gui/views/learning_plots.h"
#include "gui/views/plots.h"
#include "gui/views/view.h"

namespace apprentice::gui {

namespace {

namespace ln = learners;

// Wrapped text that breaks only at spaces: ImGui's TextWrapped also breaks after '.', which splits
// numbers ("0.\n0257") in the middle.
void WrappedText(const std::string& text) {
  const float width = ImGui::GetContentRegionAvail().x;
  std::string line, word;
  auto flush_word = [&] {
    if (word.empty()) return;
    const std::string candidate = line.empty() ? word : line + " " + word;
    if (!line.empty() && ImGui::CalcTextSize(candidate.c_str()).x > width) {
      ImGui::TextUnformatted(line.c_str());
      line = word;
    } else {
      line = candidate;
    }
    word.clear();
  };
  for (char c : text) {
    if (c == ' ') flush_word();
    else if (c == '\n') flush_word(), ImGui::TextUnformatted(line.c_str()), line.clear();
    else word.push_back(c);
  }
  flush_word();
  if (!line.empty()) ImGui::TextUnformatted(line.c_str());
}

// A checkbox whose label wraps at the panel's edge (2× text in a narrow panel cut "Scene shows
// learned weights" off); a click on the label toggles it too, as on a checkbox's own label
bool WrappedCheckbox(const char* id, const std::string& label, bool* value) {
  bool changed = ImGui::Checkbox(id, value);
  ImGui::SameLine(0.0f, ImGui::GetStyle().ItemInnerSpacing.x);  // where the checkbox's own label goes
  ImGui::BeginGroup();
  ImGui::AlignTextToFramePadding();
  WrappedText(label);
  ImGui::EndGroup();
  if (ImGui::IsItemClicked()) *value = !*value, changed = true;
  return changed;
}

// SameLine when a button labelled `label` still fits on this row, else a new row (large text in a
// narrow panel: Reset is never cut off)
void SameLineIfFits(const char* label) {
  const ImGuiStyle& style = ImGui::GetStyle();
  const float w = ImGui::CalcTextSize(label, nullptr, true).x + style.FramePadding.x * 2.0f;
  const float right = ImGui::GetItemRectMax().x + style.ItemSpacing.x + w;
  if (right <= ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x) ImGui::SameLine();
}

// SameLine when a checkbox labelled `label` still fits on this row
void SameLineIfFitsCheckbox(const char* label) {
  const ImGuiStyle& style = ImGui::GetStyle();
  const float w = ImGui::GetFrameHeight() + style.ItemInnerSpacing.x + ImGui::CalcTextSize(label, nullptr, true).x;
  const float right = ImGui::GetItemRectMax().x + style.ItemSpacing.x + w;
  if (right <= ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x) ImGui::SameLine();
}

// a vector divided by its largest |component| (rewards are scale-free: w and 2w plan alike)
Eigen::VectorXd Normalized(const Eigen::VectorXd& v) {
  if (v.size() == 0) return v;
  const double m = v.cwiseAbs().maxCoeff();
  // w ≈ 0 stays 0: dividing round-off by itself would draw noise as full-height bars
  return m > 1e-12 ? Eigen::VectorXd(v / m) : Eigen::VectorXd(Eigen::VectorXd::Zero(v.size()));
}

// the engine's step of an iteration as the feature-space plot highlights it
StepHighlight Highlight(ln::FeatureSpaceStep step) {
  switch (step) {
    case ln::FeatureSpaceStep::kMuBarArrow: return StepHighlight::kMuBarArrow;
    case ln::FeatureSpaceStep::kNone: return StepHighlight::kNone;
    case ln::FeatureSpaceStep::kNewMu: return StepHighlight::kNewMu;
  }
  return StepHighlight::kNewMu;
}

// an imitation learner is chosen, or its run is shown
bool ImitationChosen(const Learning& L) { return L.info().requirements.environment || (L.run() && L.run()->imitation); }

class LearnerView final : public View {
 public:
  const char* Title() const override { return "Learn"; }
  PanelTab Tab() const override { return PanelTab::kLearn; }

  void Show(ViewContext& ctx) override {
    Workspace& ws = ctx.ws;
    Learning& L = ws.learning();
    ShowChooser(L);
    ShowControls(ctx, L);
    ShowTimeline(ws, L);
    if (ImitationChosen(L)) ShowImitationControls(ws);
    if (L.teach()) ShowTeach(L);
    ImGui::Spacing();
    // large text in a narrow panel: the inner tabs scroll (labels whole, with arrows) rather than
    // squeeze; the tabs scrolled out of view are laid out past the panel's edge, which is not
    // content cut off, so the panel's extent is taken back after the bar (gui/layout_check.h)
    ImGuiWindow* panel = ImGui::GetCurrentWindow();
    const float extent_x = std::max(panel->DC.CursorMaxPos.x, panel->WorkRect.Max.x);
    if (ImGui::BeginTabBar("learn-tabs", ImGuiTabBarFlags_FittingPolicyScroll)) {
      const LearnTab forced = ws.TakeForceLearnTab() ? ws.learn_tab() : LearnTab::kNone;
      auto tab = [&](const char* label, LearnTab t) {
        const bool open = ImGui::BeginTabItem(label, nullptr, forced == t ? ImGuiTabItemFlags_SetSelected : 0);
        panel->DC.CursorMaxPos.x = std::min(panel->DC.CursorMaxPos.x, extent_x);  // see above
        return open;
      };
      if (tab("Parameters", LearnTab::kParameters)) {
        ShowParameters(L);
        ImGui::EndTabItem();
      }
      if (tab("Weights", LearnTab::kWeights)) {
        ShowWeights(ws, L);
        ImGui::EndTabItem();
      }
      if (tab("Plots", LearnTab::kPlots)) {
        if (const auto live = LiveOf(L.run()); live && !L.stale()) {
          ShowSuccessEffort(ws, L);
          WrappedText("The imitation learner's gauges are under the scene: novelty and risk against their thresholds, "
                      "who was in control, interventions by cause, the intervention rate against α, the data set and "
                      "the loss.");
        } else if (const LearnerRun* run = L.run(); run && !run->imitation) {
          // feature space above convergence, both following the timeline
          // heights that leave each plot a readable canvas in the narrow panel (it scrolls): the
          // feature space's option rows and legend take about seven lines above its canvas
          const float font = ImGui::GetFontSize();
          const float h = (ImGui::GetContentRegionAvail().y - ImGui::GetFrameHeightWithSpacing() * 2.5f) * 0.5f;
          // Teach: the learner's own step (projection: μ̄ moving; max-margin, MWAL, MMP: a new μ_i;
          // MaxEnt's gradient step has no point of its own in this picture, the banner says it)
          fs_options_.highlight = L.teach() ? Highlight(L.RunInfo(*run).step) : StepHighlight::kNone;
          FeatureSpacePlot("feature-space", run->feature_names, run->mu_expert, L.records(), L.selected(), fs_options_,
                           std::max(font * 20, h));
          std::vector<RunSeries> series{{run->learner_id, &L.records(), run->mu_expert, 0}};
          ConvergencePlot("convergence", series, L.selected(), conv_options_, std::max(font * 14, h));
        } else {
          ImGui::TextWrapped("Run a learner to see μ_E and every μ_i in feature space, and its margin, gradient or loss "
                             "against iteration.");
        }
        ImGui::EndTabItem();
      }
      if (tab("Compare", LearnTab::kCompare)) {
        ShowCompare(ctx, L);
        ImGui::EndTabItem();
      }
      ImGui::EndTabBar();
    }
  }

 private:
  void ShowChooser(Learning& L) {
    // a narrow panel (1024 × 768, large text) cuts "Maximum entropy IRL (Ziebart et al. 2008)" off
    // mid-word: the closed combo shows the name without its citation when the whole does not fit
    // (the citation in its tooltip), and the open list is as wide as its longest label
    ImGui::SetNextItemWidth(-1);
    const ImGuiStyle& style = ImGui::GetStyle();
    const float room = ImGui::GetContentRegionAvail().x - ImGui::GetFrameHeight() - style.FramePadding.x * 2.0f;
    const std::string preview = FittingLearnerLabel(L.info().label, room);
    float widest = 0.0f;
    for (const ln::LearnerInfo& info : L.catalog()) widest = std::max(widest, ImGui::CalcTextSize(info.label.c_str()).x);
    ImGui::SetNextWindowSizeConstraints(
        ImVec2(widest + style.WindowPadding.x * 2.0f + style.ScrollbarSize + style.ItemSpacing.x, 0.0f), ImVec2(FLT_MAX, FLT_MAX));
    if (ImGui::BeginCombo("##learner", preview.c_str())) {
      for (const ln::LearnerInfo& info : L.catalog()) {
        // the catalog holds what the task offers (its Capabilities meet the learner's Requirements)
        if (ImGui::Selectable(info.label.c_str(), info.id == L.info().id)) (void)L.SelectLearner(info.id);
        Tooltip(info.description.c_str());
      }
      ImGui::EndCombo();
    }
    if (ImGui::IsItemHovered()) {  // wrapped: a tooltip as wide as the window leaves the display at large text
      ImGui::BeginTooltip();
      ImGui::PushTextWrapPos(ImGui::GetFontSize() * 22.0f);
      ImGui::TextUnformatted(L.info().label.c_str());
      ImGui::TextUnformatted("The learner: each one declares its parameters (Parameters tab).");
      ImGui::PopTextWrapPos();
      ImGui::EndTooltip();
    }
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextWrapped("%s", L.info().description.c_str());
    ImGui::PopStyleColor();
  }

  void ShowControls(ViewContext& ctx, Learning& L) {
    Workspace& ws = ctx.ws;
    const ln::RunnerState state = L.state();
    const bool running = state == ln::RunnerState::kRunning;
    const bool paused = state == ln::RunnerState::kPaused;
    const bool same_form = L.run() && L.run()->learner_id == L.info().id && L.run()->params == L.params();
    const char* run_label = L.teach() ? "Next step" : paused && !L.stale() && same_form ? "Resume" : "Run";
    if (ImGui::Button(run_label)) {
      if (Status s = ws.LearnRun(); !s) ctx.Fail(s.error().message);
    }
    Tooltip(L.teach() ? "Teach mode: run one iteration and explain it."
                      : "Learn from the demonstrations; you can keep working while it runs (L).");
    SameLineIfFits("Pause");
    ImGui::BeginDisabled(!running);
    if (ImGui::Button("Pause")) L.Pause();
    ImGui::EndDisabled();
    Tooltip("Pause after the current iteration.");
    SameLineIfFits("Step");
    if (ImGui::Button("Step")) {
      if (Status s = ws.LearnStep(); !s) ctx.Fail(s.error().message);
    }
    Tooltip("Run exactly one more iteration, then pause.");
    SameLineIfFits("Cancel");
    ImGui::BeginDisabled(!running && !paused);
    if (ImGui::Button("Cancel")) L.Cancel();
    ImGui::EndDisabled();
    Tooltip("Stop the learner now; its iterations so far stay on the timeline.");
    SameLineIfFits("Reset");
    ImGui::BeginDisabled(!L.HasRun());
    if (ImGui::Button("Reset")) L.Reset();
    ImGui::EndDisabled();
    Tooltip("Forget the run (and any comparison): the next Run starts from iteration 0.");

    bool teach = L.teach();
    if (ImGui::Checkbox("Teach", &teach)) L.SetTeach(teach);
    Tooltip("Classroom mode: Run steps one iteration at a time and explains what the algorithm just did.");
    SameLineIfFitsCheckbox("Auto-play");
    bool play = L.playing();
    if (ImGui::Checkbox("Auto-play", &play)) {
      if (Status s = ws.LearnAutoPlay(play); !s) ctx.Fail(s.error().message);
    }
    Tooltip("Runs one iteration after another at the pace below, so a class can follow each step (Teach's "
            "explanation and the banner change with every iteration). Off: pause.");
    float pace = static_cast<float>(L.pace());
    ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x);
    if (ImGui::SliderFloat("##pace", &pace, 0.0f, 10.0f, pace <= 0.0f ? "pace: full speed" : "pace: %.1f iterations/s"))
      L.SetPace(pace < 0.05f ? 0.0 : pace);
    Tooltip("How many iterations per second Run and Auto-play make, so the run can be watched; at the left end Run "
            "goes as fast as the learner can (Auto-play then makes 1 per second).");
    // an imitation learner learns a policy, not weights: the scene draws its run (no such choice),
    // and the row is left to the success plot at 1024×768
    if (!ImitationChosen(L)) {
      bool follow = L.scene_follows();
      if (WrappedCheckbox("##scene-follows", "Scene shows learned weights", &follow)) ws.SetSceneFollowsLearner(follow);
      Tooltip("On: the reward heatmap and the policy arrows show the learned weights of the timeline's iteration.\n"
              "Off: they show the what-if weights of the Weights tab (moving a what-if slider turns this off).");
    }

    const int budget = L.run() ? L.run()->budget : static_cast<int>(L.params().count("iterations") ? L.params().at("iterations") : 0);
    char progress[64];
    // a learner without an iteration budget (behavioural cloning fits once) has no "n of N" to show
    if (budget > 0)
      std::snprintf(progress, sizeof progress, "%d of %s", L.IterationsDone(), engine::Count(budget, "iteration").c_str());
    else
      std::snprintf(progress, sizeof progress, "%s", L.IterationsDone() > 0 ? "fitted" : "one fit, no iterations");
    ImGui::ProgressBar(L.Progress(), ImVec2(-1, 0), progress);
    Tooltip("Iterations done out of the number this run may take (Abbeel & Ng count the first policy, π(0), as iteration 0).");
    const std::string status = L.StatusLine();
    if (L.stale() || state == ln::RunnerState::kFailed) ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.8f, 0.05f, 0.05f, 1.0f));
    WrappedText(status);
    if (L.stale() || state == ln::RunnerState::kFailed) ImGui::PopStyleColor();
    if (L.run() && !same_form && !L.stale())
      ImGui::TextDisabled("The form differs from this run: Run starts a new one.");
  }

  void ShowTimeline(Workspace& ws, Learning& L) {
    const int n = static_cast<int>(L.records().size());
    ImGui::BeginDisabled(n == 0);
    int k = std::max(0, L.selected());
    char format[48];
    const RecordPtr rec = L.SelectedRecord();
    std::snprintf(format, sizeof format, "iteration %d", rec ? rec->iteration : 0);
    ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x - ImGui::GetFrameHeight() * 3.2f);
    if (ImGui::SliderInt("##timeline", &k, 0, std::max(0, n - 1), format, ImGuiSliderFlags_AlwaysClamp)) L.Select(k);
    Tooltip("The timeline: revisit any past iteration; the scene, the weights and the plots follow it.");
    ImGui::SameLine();
    if (ImGui::Button("Last")) L.SelectLast();
    Tooltip("Follow the newest iteration again.");
    ImGui::EndDisabled();
    (void)ws;
    // the newest iteration of an imitation run: the status line above already says its success rate
    if (rec && !(ImitationChosen(L) && rec == L.records().back())) {
      ImGui::Text("%s = %.4g%s", rec->objective_name.c_str(), rec->objective, rec->converged ? "   (converged)" : "");
    }
  }

  // the person at the keyboard and the rate the robot drives at
  void ShowImitationControls(Workspace& ws) {
    KeyboardPerson& person = ws.person();
    const bool active = ws.ImitationActive();
    ImGui::BeginDisabled(!active);
    const bool in_control = person.InControl();
    if (ImGui::Button(in_control ? "Hand back (Space)" : "Take over (Space)")) person.SetControl(!in_control);
    ImGui::EndDisabled();
    Tooltip("Space over the scene does the same: you drive with the task's keys until you hand back.");
    ImGui::SameLine();
    float rate = static_cast<float>(ws.steps_per_second());
    ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x);
    if (ImGui::SliderFloat("##speed", &rate, 1.0f, 60.0f, "%.0f steps/s", ImGuiSliderFlags_Logarithmic))
      ws.SetStepsPerSecond(rate);
    Tooltip("How fast the robot drives while you watch (environment steps per second); applies from the next Run.");
  }

  void ShowTeach(Learning& L) {
    const std::string text = L.Explanation();
    const float h = ImGui::GetTextLineHeightWithSpacing() * 7.5f;
    ImGui::PushStyleColor(ImGuiCol_ChildBg, ImGui::GetStyleColorVec4(ImGuiCol_FrameBg));
    if (ImGui::BeginChild("teach", ImVec2(0, h), true)) {
      WrappedText(text.empty() ? "Teach mode: press Next step to run one iteration; what the algorithm did appears here."
                               : text);
    }
    ImGui::EndChild();
    ImGui::PopStyleColor();
  }

  void ShowParameters(Learning& L) {
    const ln::LearnerInfo& info = L.info();
    for (const ln::ParamSpec& p : info.params) {
      ImGui::PushID(p.name.c_str());
      const double current = L.params().count(p.name) ? L.params().at(p.name) : p.default_value;
      ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.45f);
      Status s = Status::Ok();
      switch (p.kind) {
        case ln::ParamKind::kInt: {
          int v = static_cast<int>(current);
          if (ImGui::InputInt(p.label.c_str(), &v)) s = L.SetParam(p.name, v);
          break;
        }
        case ln::ParamKind::kDouble: {
          double v = current;
          const bool log = p.log_scale && p.min > 0;
          const bool changed = log ? ImGui::SliderScalar(p.label.c_str(), ImGuiDataType_Double, &v, &p.min, &p.max, "%.3g",
                                                         ImGuiSliderFlags_Logarithmic)
                                   : ImGui::InputDouble(p.label.c_str(), &v, 0.0, 0.0, "%.4g");
          if (changed) s = L.SetParam(p.name, v);
          break;
        }
        case ln::ParamKind::kBool: {
          bool v = current != 0.0;
          if (ImGui::Checkbox(p.label.c_str(), &v)) s = L.SetParam(p.name, v ? 1.0 : 0.0);
          break;
        }
        case ln::ParamKind::kChoice: {
          const int index = std::clamp(static_cast<int>(current), 0, static_cast<int>(p.choices.size()) - 1);
          if (ImGui::BeginCombo(p.label.c_str(), p.choices[static_cast<size_t>(index)].c_str())) {
            for (size_t c = 0; c < p.choices.size(); ++c)
              if (ImGui::Selectable(p.choices[c].c_str(), static_cast<int>(c) == index)) s = L.SetParam(p.name, static_cast<double>(c));
            ImGui::EndCombo();
          }
          break;
        }
      }
      Tooltip(p.tooltip.c_str());
      if (!s) param_error_ = s.error().message;
      else if (ImGui::IsItemEdited()) param_error_.clear();
      ImGui::PopID();
    }
    if (!param_error_.empty()) ImGui::TextColored(ImVec4(0.8f, 0.05f, 0.05f, 1.0f), "%s", param_error_.c_str());
    if (ImGui::Button("Defaults")) (void)L.SelectLearner(info.id), param_error_.clear();
    Tooltip("Every parameter back to the learner's declared default.");
    if (info.requirements.tabular_mdp) ImGui::TextDisabled("Needs a world of cells, each a state (the gridworld is one).");
    if (info.requirements.loss_augmented) ImGui::TextDisabled("Needs a planner that can add a margin to the reward (not every task has one).");
  }

  void ShowWeights(Workspace& ws, Learning& L) {
    const LearnerRun* run = L.run();
    if (run && run->imitation) {
      ImGui::TextWrapped("An imitation learner learns a policy from the actions shown, not reward weights: its "
                         "gauges are in the Plots tab.");
      return;
    }
    if (!run) {
      ImGui::TextWrapped("Run a learner: its weights at the timeline's iteration appear here beside the true weights.");
      return;
    }
    // at the iteration where a mixture learner stopped, its answer: the representative policy's weights
    const RecordPtr shown = L.SceneRecord();
    const Eigen::VectorXd w = shown ? shown->weights : Eigen::VectorXd();
    const Eigen::VectorXd truth = run->true_weights;
    if (const std::string note = L.SceneNote(); !note.empty()) WrappedText(note + ".");
    ImGui::TextWrapped("Both scaled so the largest |w| is 1 (a reward and any positive multiple of it plan alike).");
    WeightBars("learned-weights", run->feature_names, Normalized(w), Normalized(truth), ImGui::GetFontSize() * 10,
               "learned", truth.size() ? "true" : "");
    if (w.size() && w.cwiseAbs().maxCoeff() <= 1e-12)
      WrappedText("w ≈ 0 at this iteration: the learner's point already matches μ_E (the margin is 0), so no "
                  "feature is preferred. Earlier iterations show the weights that got it there.");
    else if (w.size())
      WrappedText("w = (" + FormatVector(run->feature_names, w) + ")");
    (void)ws;
  }

  void ShowCompare(ViewContext& ctx, Learning& L) {
    Workspace& ws = ctx.ws;
    // Compare sets reward learners side by side (their μ, weights and paths); the imitation
    // learners, which learn a policy in an environment, have no such result to compare
    std::vector<ln::LearnerInfo> all;
    for (const ln::LearnerInfo& info : L.catalog())
      if (!info.requirements.environment) all.push_back(info);
    if (compare_pick_.size() != all.size()) {
      compare_pick_.assign(all.size(), false);
      for (size_t i = 0; i < std::min<size_t>(2, all.size()); ++i) compare_pick_[i] = true;  // max-margin and projection
    }
    // the boxes show what the comparison below ran (a script or an earlier click may have chosen)
    if (!L.compare().empty() && L.compare().data() != synced_compare_) {
      synced_compare_ = L.compare().data();
      for (size_t i = 0; i < all.size(); ++i)
        compare_pick_[i] = std::any_of(L.compare().begin(), L.compare().end(),
                                       [&](const auto& run) { return run->learner_id == all[i].id; });
    }
    ImGui::TextWrapped("Run several learners on the same demonstrations, one after another.");
    for (size_t i = 0; i < all.size(); ++i) {
      bool on = compare_pick_[i];
      if (ImGui::Checkbox(all[i].id.c_str(), &on)) compare_pick_[i] = on;
      Tooltip(all[i].label.c_str());
      if (i % 3 != 2 && i + 1 < all.size()) ImGui::SameLine();
    }
    ImGui::BeginDisabled(L.CompareBusy());
    if (ImGui::Button("Compare")) {
      std::vector<std::string> ids;
      for (size_t i = 0; i < all.size(); ++i)
        if (compare_pick_[i]) ids.push_back(all[i].id);
      if (Status s = ws.Compare(ids); !s) ctx.Fail(s.error().message);
    }
    ImGui::EndDisabled();
    Tooltip("Each learner with its default parameters (the chosen learner with the form's).");
    const auto& runs = L.compare();
    if (runs.empty()) return;
    if (bool* paths = ws.task()->ComparedPathsSwitch()) {  // a task that draws each compared learner's path
      ImGui::Checkbox("Show learned paths in the scene", paths);
      Tooltip("Each learner's learned behaviour followed from the start cell, in its colour below (a mixture is shown "
              "by one of its policies; the scene's legend says which). View ▸ Overlays has the same switch.");
    }
    if (ImGui::BeginTable("compare", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerH)) {
      float id_width = 0;  // the longest id of a learner Compare can run
      for (const ln::LearnerInfo& info : ln::Learners())
        if (!info.requirements.environment) id_width = std::max(id_width, ImGui::CalcTextSize(info.id.c_str()).x);
      ImGui::TableSetupColumn("learner", ImGuiTableColumnFlags_WidthFixed, id_width);
      ImGui::TableSetupColumn("result and metrics", ImGuiTableColumnFlags_WidthStretch);
      ImGui::TableHeadersRow();
      for (size_t r = 0; r < runs.size(); ++r) {
        const auto& run = runs[r];
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        // the learner's colour: its series in the plot below and its path in the scene
        ImGui::PushStyleColor(ImGuiCol_Text, ImGui::ColorConvertU32ToFloat4(SeriesColor(static_cast<int>(r))));
        ImGui::TextUnformatted(run->learner_id.c_str());
        ImGui::PopStyleColor();
        ImGui::TableNextColumn();
        const auto& snap = run->snapshot;
        if (!snap) {
          ImGui::TextDisabled("waiting for its turn");
          continue;
        }
        WrappedText(engine::Count(static_cast<long long>(snap->history.size()), "iteration") + " · " + ln::RunnerStateName(snap->state));
        if (run->path_done && !run->path.states.empty())
          WrappedText("path: " + engine::Count(static_cast<long long>(run->path.states.size()), "cell") + ", " +
                      (run->path.reaches_goal ? "reaches the goal" : "does not reach the goal") + " (" + run->path.policy + ")");
        Result<ln::LearnedMetrics> m = L.Metrics(*run);
        char buf[192];
        if (m) {
          std::snprintf(buf, sizeof buf, "‖μ_E − μ‖₂ %.4f · ‖μ_E − μ‖∞ %.4f", m->mu_distance_l2, m->mu_distance_linf);
          WrappedText(buf);
          if (m->has_truth) {
            std::snprintf(buf, sizeof buf, "value gap %.4f · policy agreement %.0f %%", m->value_difference,
                          m->policy_agreement * 100);
            WrappedText(buf);
          }
        } else {
          ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
          WrappedText("metrics: " + m.error().message);
          ImGui::PopStyleColor();
        }
      }
      ImGui::EndTable();
    }
    std::vector<RunSeries> series;
    for (size_t r = 0; r < runs.size(); ++r)
      if (runs[r]->snapshot)
        series.push_back({runs[r]->learner_id, &runs[r]->snapshot->history, runs[r]->mu_expert, SeriesColor(static_cast<int>(r))});
    // heights that leave the canvases readable in the narrow panel: the legend rows above the
    // convergence canvas take about five lines, the bars' legend and feature names two
    ConvergencePlot("compare-convergence", series, -1, compare_conv_, ImGui::GetFontSize() * 18);
    for (size_t r = 0; r < runs.size(); ++r) {
      const auto& run = runs[r];
      if (!run->snapshot) continue;
      const Eigen::VectorXd& w = run->snapshot->learned.weights;
      ImGui::TextColored(ImGui::ColorConvertU32ToFloat4(SeriesColor(static_cast<int>(r))), "%s", run->learner_id.c_str());
      WeightBars(("w-" + run->learner_id).c_str(), run->feature_names, Normalized(w), Normalized(run->true_weights),
                 ImGui::GetFontSize() * 9, "learned", run->true_weights.size() ? "true" : "");
    }
  }

  // success against effort: the newest run of each imitation learner on this task, this session
  void ShowSuccessEffort(Workspace& ws, Learning& L) {
    if (effort_task_ != ws.active().Id()) effort_runs_.clear(), effort_task_ = ws.active().Id();
    effort_runs_[L.run()->learner_id] = L.records();
    std::vector<EffortSeries> series;
    int index = 0;
    for (const auto& [id, records] : effort_runs_) series.push_back({id, &records, index++});
    // the room left in the panel (it scrolls below a readable minimum)
    const float font = ImGui::GetFontSize();
    // (a canvas of 8 lines still reads at 1024×768, where the panel has about that much room left)
    SuccessEffortPlot("success-effort", series, std::clamp(ImGui::GetContentRegionAvail().y - font * 0.5f, font * 8, font * 18));
  }

  std::map<std::string, RecordList> effort_runs_;
  std::string effort_task_;
  FeatureSpaceOptions fs_options_;
  ConvergenceOptions conv_options_;
  ConvergenceOptions compare_conv_;
  std::vector<bool> compare_pick_;
  const void* synced_compare_ = nullptr;  // the comparison the boxes were last set from
  std::string param_error_;
};

}  // namespace

std::string FittingLearnerLabel(const std::string& label, float room_px) {
  if (ImGui::CalcTextSize(label.c_str()).x <= room_px) return label;
  const size_t cite = label.find(" (");
  return cite == std::string::npos ? label : label.substr(0, cite);
}

std::unique_ptr<View> MakeLearnerView() { return std::make_unique<LearnerView>(); }

}  // namespace apprentice::gui
