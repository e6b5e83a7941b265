// Present mode's plot column (present_view.h).

#include "gui/views/present_view.h"

#include <imgui.h>

#include <algorithm>
#include <cstdio>

#include "gui/views/imitation_views.h"

namespace apprentice::gui {

namespace {

namespace ln = learners;

// the engine's step of an iteration as the feature-space plot highlights it (as the Learn tab)
StepHighlight Highlight(ln::FeatureSpaceStep step) {
  switch (step) {
    case ln::FeatureSpaceStep::kMuBarArrow: return StepHighlight::kMuBarArrow;
    case ln::FeatureSpaceStep::kNone: return StepHighlight::kNone;
    case ln::FeatureSpaceStep::kNewMu: return StepHighlight::kNewMu;
  }
  return StepHighlight::kNewMu;
}

// SameLine when an item `width` pixels wide still fits on this row, else a new row (large text)
void SameLineIfFits(float width) {
  const float right = ImGui::GetItemRectMax().x + ImGui::GetStyle().ItemSpacing.x + width;
  if (right <= ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x) ImGui::SameLine();
}
float ButtonWidth(const char* label) { return ImGui::CalcTextSize(label, nullptr, true).x + ImGui::GetStyle().FramePadding.x * 2.0f; }
float CheckboxWidth(const char* label) {
  return ImGui::GetFrameHeight() + ImGui::GetStyle().ItemInnerSpacing.x + ImGui::CalcTextSize(label, nullptr, true).x;
}

// Run (Teach: Next step), Step, Pause, Auto-play; then the pace and the timeline on one row
void Controls(ViewContext& ctx) {
  Workspace& ws = ctx.ws;
  Learning& L = ws.learning();
  const bool running = L.state() == ln::RunnerState::kRunning && !L.playing();
  if (ImGui::Button(L.teach() ? "Next step (L)" : running ? "Pause (L)" : "Run (L)")) {
    if (running) L.Pause();
    else if (Status s = ws.LearnRun(); !s) ctx.Fail(s.error().message);
  }
  SameLineIfFits(ButtonWidth("Step (K)"));
  if (ImGui::Button("Step (K)")) {
    if (Status s = ws.LearnStep(); !s) ctx.Fail(s.error().message);
  }
  SameLineIfFits(CheckboxWidth("Auto-play"));
  bool play = L.playing();
  if (ImGui::Checkbox("Auto-play", &play)) {
    if (Status s = ws.LearnAutoPlay(play); !s) ctx.Fail(s.error().message);
  }
  SameLineIfFits(CheckboxWidth("Teach"));
  bool teach = L.teach();
  if (ImGui::Checkbox("Teach", &teach)) L.SetTeach(teach);
  const float half = (ImGui::GetContentRegionAvail().x - ImGui::GetStyle().ItemSpacing.x) * 0.5f;
  float pace = static_cast<float>(L.pace());
  ImGui::SetNextItemWidth(half);
  if (ImGui::SliderFloat("##present-pace", &pace, 0.0f, 10.0f, pace <= 0.0f ? "full speed" : "%.1f it/s"))
    L.SetPace(pace < 0.05f ? 0.0 : pace);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Iterations per second for Run and Auto-play (left end: full speed).");
  ImGui::SameLine();
  const int n = static_cast<int>(L.records().size());
  ImGui::BeginDisabled(n == 0);
  int k = std::max(0, L.selected());
  char format[48];
  const RecordPtr rec = L.SelectedRecord();
  std::snprintf(format, sizeof format, "iteration %d", rec ? rec->iteration : 0);
  ImGui::SetNextItemWidth(-1);
  if (ImGui::SliderInt("##present-timeline", &k, 0, std::max(0, n - 1), format, ImGuiSliderFlags_AlwaysClamp)) L.Select(k);
  ImGui::EndDisabled();
}

}  // namespace

namespace {

// the part of the rows from `top_left` down to the cursor (a plot just drawn) that the window shows
ScreenRect VisiblePart(const ImVec2& top_left) {
  const ImVec2 lo = ImGui::GetWindowPos(), hi(lo.x + ImGui::GetWindowSize().x, lo.y + ImGui::GetWindowSize().y);
  const ImVec2 cursor = ImGui::GetCursorScreenPos();
  const float x0 = std::max(top_left.x, lo.x), y0 = std::max(top_left.y, lo.y);
  const float x1 = std::min(cursor.x + ImGui::GetContentRegionAvail().x, hi.x);
  const float y1 = std::min(cursor.y - ImGui::GetStyle().ItemSpacing.y, hi.y);
  return {x0, y0, std::max(0.0f, x1 - x0), std::max(0.0f, y1 - y0)};
}

}  // namespace

void PresentPlots::Show(ViewContext& ctx) {
  plot_rects_.clear();
  Learning& L = ctx.ws.learning();
  // Large text in a short column (2× on a 1024×768 projector): the column's text grows with the
  // text size only as far as both plots and the controls still fit its height (≈ 34 lines: the
  // controls, the feature space's legend and 12-line canvas, the convergence plot's 10), never
  // below the 1× size, as the scene's overlays do (scene_view.cpp); taller windows get the full size
  ImGui::SetWindowFontScale(1.0f);
  const float ui_font = ImGui::GetFontSize();
  const float one_x = ui_font / std::max(0.5f, ctx.settings.font_scale);
  const float column_font = std::max(one_x, std::min(ui_font, std::floor(ImGui::GetContentRegionAvail().y / 34.0f)));
  ImGui::SetWindowFontScale(column_font / ui_font);
  Controls(ctx);
  ImGui::Spacing();
  const LearnerRun* run = L.run();
  const float font = ImGui::GetFontSize();
  if (!run || run->imitation || (LiveOf(run) && !L.stale())) {
    ImGui::TextWrapped(run ? "An imitation run: its gauges are under the scene."
                           : "Press Run (L) to learn from the demonstrations: μ_E and every μ_i appear here in feature "
                             "space, and the learner's margin, gradient or loss against iteration below.");
    return;
  }
  // the feature space takes the larger share (its legend, three rows at 2× text, sits above its
  // canvas); each keeps room for a canvas of several lines under its legend, so large text scrolls
  // the column rather than squeezing a plot to a strip
  const float avail = ImGui::GetContentRegionAvail().y - ImGui::GetStyle().ItemSpacing.y;
  const float conv_h = std::max(font * 10.0f, avail * 0.42f);
  features_.highlight = L.teach() ? Highlight(L.RunInfo(*run).step) : StepHighlight::kNone;
  const ImVec2 features_top = ImGui::GetCursorScreenPos();
  FeatureSpacePlot("present-features", run->feature_names, run->mu_expert, L.records(), L.selected(), features_,
                   std::max(font * 12.0f, avail - conv_h));
  plot_rects_.push_back(VisiblePart(features_top));
  std::vector<RunSeries> series{{run->learner_id, &L.records(), run->mu_expert, 0}};
  const ImVec2 convergence_top = ImGui::GetCursorScreenPos();
  ConvergencePlot("present-convergence", series, L.selected(), convergence_, conv_h);
  plot_rects_.push_back(VisiblePart(convergence_top));
}

}  // namespace apprentice::gui
