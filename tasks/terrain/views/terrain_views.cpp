// The terrain task's side-panel tabs: Edit (tools, brush and primitive settings, display, PNG
// import/export), Demonstrate (body path, footstep labelling, replay), Profile (elevation along the
// body path), Learn (the shared tab) and Cross (a learned crossing of the open terrain). Every tab
// hands the session's messages to the status bar, so whichever is open, none is lost.

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "engine/plural.h"
#include "gui/task_views.h"
#include "tasks/terrain/session.h"
#include "gui/views/plots.h"
#include "gui/views/view.h"
#include "tasks/terrain/features.h"
#include "tasks/terrain/presets.h"

namespace apprentice::gui {

namespace tr = tasks::terrain;
using tr::CrossingSummary;
using tr::LearnedBox;
using tr::TerrainTask;
using tr::TerrainTool;

namespace {

void PumpMessages(ViewContext& ctx, TerrainTask& s) {
  for (const TerrainTask::Message& m : s.TakeMessages()) ctx.ws.Say(m.text, m.error);
}

TerrainTask* SessionOf(ViewContext& ctx) { return dynamic_cast<TerrainTask*>(ctx.ws.task()); }

const ImVec4 kGood(0.10f, 0.55f, 0.15f, 1.0f), kBad(0.80f, 0.10f, 0.10f, 1.0f);

// A terrain tab: messages first, then its content
class TerrainView : public View {
 public:
  void Show(ViewContext& ctx) override {
    TerrainTask* s = SessionOf(ctx);
    if (!s) return;
    PumpMessages(ctx, *s);
    ShowTerrain(ctx, *s);
  }
  virtual void ShowTerrain(ViewContext& ctx, TerrainTask& s) = 0;
};

bool ToolButton(TerrainTask& s, TerrainTool t, const char* label, float width, const char* help) {
  const bool selected = s.tool() == t;
  if (selected) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive));
  const bool pressed = ImGui::Button(label, ImVec2(width, 0));
  if (selected) ImGui::PopStyleColor();
  Tooltip(help);
  if (pressed) s.SetTool(t);
  return pressed;
}

struct ToolChoice {
  TerrainTool t;
  const char* label;
  const char* help;
};

// Buttons in a grid of up to three a row: fewer where the widest label does not fit a column (2×
// text on a 1024 px screen), so no label is cut. Returns {columns, width}.
std::pair<int, float> ButtonGrid(const std::vector<const char*>& labels) {
  const ImGuiStyle& style = ImGui::GetStyle();
  float widest = 0;
  for (const char* l : labels) widest = std::max(widest, ImGui::CalcTextSize(l).x + 2 * style.FramePadding.x);
  const float avail = ImGui::GetContentRegionAvail().x;
  int columns = 3;
  while (columns > 1 && (avail - (columns - 1) * style.ItemSpacing.x) / columns < widest) --columns;
  return {columns, (avail - (columns - 1) * style.ItemSpacing.x) / columns};
}

template <size_t N>
void ToolGrid(TerrainTask& s, const ToolChoice (&tools)[N]) {
  std::vector<const char*> labels;
  for (const ToolChoice& t : tools) labels.push_back(t.label);
  const auto [columns, width] = ButtonGrid(labels);
  int i = 0;
  for (const ToolChoice& t : tools) {
    if (i++ % columns) ImGui::SameLine();
    ToolButton(s, t.t, t.label, width, t.help);
  }
}

// Sliders keep their default width unless it leaves no room for the longest label beside them
class SliderWidth {
 public:
  explicit SliderWidth(const char* longest_label) {
    const float label = ImGui::CalcTextSize(longest_label).x + ImGui::GetStyle().ItemInnerSpacing.x;
    const float room = ImGui::GetContentRegionAvail().x - label;
    pushed_ = ImGui::CalcItemWidth() > room;
    if (pushed_) ImGui::PushItemWidth(std::max(room, ImGui::GetFontSize() * 3));
  }
  ~SliderWidth() {
    if (pushed_) ImGui::PopItemWidth();
  }
  SliderWidth(const SliderWidth&) = delete;
  SliderWidth& operator=(const SliderWidth&) = delete;

 private:
  bool pushed_ = false;
};

// Whether a radio button or a checkbox labelled `label` fits to the right of the last item (else it goes under it)
bool ToggleFitsBeside(const char* label) {
  const ImGuiStyle& style = ImGui::GetStyle();
  const float needed = ImGui::GetFrameHeight() + style.ItemInnerSpacing.x + ImGui::CalcTextSize(label).x;
  const float right_edge = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
  return ImGui::GetItemRectMax().x + style.ItemSpacing.x + needed <= right_edge;
}

class EditView final : public TerrainView {
 public:
  const char* Title() const override { return "Edit"; }
  PanelTab Tab() const override { return PanelTab::kEdit; }
  void ShowTerrain(ViewContext& ctx, TerrainTask& s) override {
    const SliderWidth sliders("strength (cm)");
    Heading("Brushes (a drag is one undo step)");
    using B = ToolChoice;
    const B brushes[] = {{TerrainTool::kRaise, "Raise (R)", "Raise the ground under the brush."},
                         {TerrainTool::kLower, "Lower (E)", "Lower the ground under the brush."},
                         {TerrainTool::kFlatten, "Flatten (F)", "Blend towards the height where the drag started."},
                         {TerrainTool::kSmooth, "Smooth (M)", "Blend towards the mean of the neighbours."},
                         {TerrainTool::kNoise, "Noise (O)", "Add seeded roughness."}};
    ToolGrid(s, brushes);
    TerrainTask::BrushSettings& br = s.brush();
    float radius = static_cast<float>(br.radius * 100), strength = static_cast<float>(br.strength * 100),
          blend = static_cast<float>(br.blend);
    if (ImGui::SliderFloat("radius (cm)", &radius, 2, 50, "%.0f")) br.radius = radius / 100.0;
    Tooltip("The brush's disc; its effect falls off smoothly to the rim.");
    if (ImGui::SliderFloat("strength (cm)", &strength, 0.1f, 5, "%.1f")) br.strength = strength / 100.0;
    Tooltip("Raise, lower, noise: the height change at the centre per dab.");
    if (ImGui::SliderFloat("blend", &blend, 0.05f, 1, "%.2f")) br.blend = blend;
    Tooltip("Flatten, smooth: how far each dab moves the heights towards the target (0..1).");

    Heading("Primitives (drag a rectangle)");
    const B prims[] = {{TerrainTool::kStep, "Step (T)", "Raise the rectangle by the height."},
                       {TerrainTool::kStairs, "Stairs (Y)", "Count steps of the height each, rising along the direction."},
                       {TerrainTool::kRamp, "Ramp (U)", "Rise linearly by the height along the direction."},
                       {TerrainTool::kRocks, "Rocks (B)", "Count boulders up to the height and radius."},
                       {TerrainTool::kGap, "Gap (G)", "A trench: the height below the rectangle's lowest cell."}};
    ToolGrid(s, prims);
    TerrainTask::PrimitiveSettings& p = s.primitive();
    float height = static_cast<float>(p.height * 100), prad = static_cast<float>(p.radius * 100);
    if (ImGui::SliderFloat("height (cm)", &height, 1, 40, "%.0f")) p.height = height / 100.0;
    ImGui::SliderInt("count", &p.count, 1, 200);
    Tooltip("Stairs: the number of steps. Rocks: the number of boulders.");
    ImGui::TextUnformatted("direction");
    if (ToggleFitsBeside("along x (east)")) ImGui::SameLine();
    ImGui::RadioButton("along x (east)", &p.direction, 0);
    if (ToggleFitsBeside("along y (north)")) ImGui::SameLine();
    ImGui::RadioButton("along y (north)", &p.direction, 1);
    if (ImGui::SliderFloat("rock radius", &prad, 2, 50, "%.0f")) p.radius = prad / 100.0;

    Heading("Display");
    ImGui::Checkbox("Contour lines (C)", &s.contours());
    if (ToggleFitsBeside("Demonstration")) ImGui::SameLine();
    ImGui::Checkbox("Demonstration", &s.show_demonstration());

    Heading("16-bit PNG height maps");
    ImGui::SetNextItemWidth(-1);
    ImGui::InputTextWithHint("##png", "file.png", &png_path_);
    const float half = (ImGui::GetContentRegionAvail().x - ImGui::GetStyle().ItemSpacing.x) * 0.5f;
    ImGui::BeginDisabled(s.Dirty());
    if (ImGui::Button("Import PNG", ImVec2(half, 0)) && !png_path_.empty()) {
      if (Status st = ctx.ws.OpenScenario(png_path_); !st) ctxless_error_ = st.error().message;
      else ctxless_error_.clear();
    }
    ImGui::EndDisabled();
    if (s.Dirty()) Tooltip("Save the terrain first: an import replaces it.");
    ImGui::SameLine();
    if (ImGui::Button("Export PNG", ImVec2(half, 0)) && !png_path_.empty()) {
      if (Status st = s.Save(png_path_); !st) ctxless_error_ = st.error().message;
      else ctxless_error_.clear();
    }
    if (!ctxless_error_.empty()) ImGui::TextColored(kBad, "%s", ctxless_error_.c_str());
    ImGui::TextWrapped("JSON terrains: File ▸ Open / Save. PNG: 16-bit grayscale, square.");
  }

 private:
  std::string png_path_;
  std::string ctxless_error_;
};

class DemonstrateView final : public TerrainView {
 public:
  const char* Title() const override { return "Demonstrate"; }
  PanelTab Tab() const override { return PanelTab::kDemos; }
  void ShowTerrain(ViewContext& ctx, TerrainTask& s) override {
    const float half = (ImGui::GetContentRegionAvail().x - ImGui::GetStyle().ItemSpacing.x) * 0.5f;
    const tr::Demonstration& d = s.demonstration();
    Heading("1. Body path");
    ToolButton(s, TerrainTool::kPath, "Path tool (P)", half, "Click waypoints from start to goal.");
    ImGui::SameLine();
    double length = 0;
    for (size_t k = 1; k < d.body_path.size(); ++k)
      length += std::hypot(d.body_path[k].x - d.body_path[k - 1].x, d.body_path[k].y - d.body_path[k - 1].y);
    ImGui::Text("%s · %.2f m", engine::Count(static_cast<long long>(d.body_path.size()), "waypoint").c_str(), length);
    if (ImGui::Button("Remove last", ImVec2(half, 0))) s.RemoveLastWaypoint();
    Tooltip("Backspace (with the Path tool)");
    ImGui::SameLine();
    if (ImGui::Button("Clear path", ImVec2(half, 0))) s.ClearPath();

    Heading("2. Footstep labels");
    FollowTheStep(ctx, s);
    if (!s.Labelling()) {
      if (ImGui::Button("Label footsteps (J)", ImVec2(half, 0))) {
        if (Status st = s.BeginLabelling(); !st) ctx.ws.Say(st.error().message, true);
      }
      Tooltip("Walk the nominal footsteps along the path; click the best foothold in each yellow square.");
      ImGui::SameLine();
      ImGui::Text("%s stored", engine::Count(static_cast<long long>(d.labels.size()), "label").c_str());
    } else {
      // the counter in the large font (App::LoadFonts' second) when there is one: a teacher projects it
      ImFontAtlas* atlas = ImGui::GetIO().Fonts;
      const bool large = atlas->Fonts.Size > 1 && atlas->Fonts[1]->IsLoaded();
      if (large) ImGui::PushFont(atlas->Fonts[1]);
      ImGui::TextWrapped("%s", s.LabelCounter().c_str());
      if (large) ImGui::PopFont();
      const float quarter = (ImGui::GetContentRegionAvail().x - 3 * ImGui::GetStyle().ItemSpacing.x) / 4.0f;
      if (ImGui::Button("Skip", ImVec2(quarter, 0))) s.SkipStep();
      Tooltip("N: leave this step unlabelled");
      ImGui::SameLine();
      if (ImGui::Button("Undo", ImVec2(quarter, 0))) s.UnlabelStep();
      Tooltip("Backspace: back one step, dropping its label");
      ImGui::SameLine();
      if (ImGui::Button("Finish", ImVec2(quarter, 0))) (void)s.FinishLabelling();
      Tooltip("Enter: store the labels in the document (one undo step)");
      ImGui::SameLine();
      if (ImGui::Button("Cancel", ImVec2(quarter, 0))) s.CancelLabelling();
      Tooltip("Esc: drop the labels made here");
      ImGui::TextDisabled("keys: N skip · Backspace undo · Enter finish");
      ImGui::Checkbox("Follow the step (zoomed in)", &follow_);
      Tooltip("Keep the scene on the robot at the step being labelled; 0 shows the whole board.");
      ImGui::TextWrapped("Click the best foothold inside the yellow square (the white ring is the nominal foot). "
                         "Label the difficult steps; skip the easy ones.");
    }

    Heading("3. Replay the labels");
    if (d.labels.empty()) {
      ImGui::TextDisabled("no labels yet");
    } else {
      int k = s.replay();
      bool on = k >= 0;
      if (ImGui::Checkbox("Replay", &on)) s.SetReplay(on ? 0 : -1);
      if (on) {
        ImGui::SameLine();
        if (ImGui::ArrowButton("##prev", ImGuiDir_Left)) s.SetReplay(std::max(0, k - 1));
        ImGui::SameLine();
        if (ImGui::ArrowButton("##next", ImGuiDir_Right)) s.SetReplay(k + 1);
        ImGui::SameLine();
        ImGui::SetNextItemWidth(-1);
        int shown = k + 1;
        if (ImGui::SliderInt("##label", &shown, 1, static_cast<int>(d.labels.size()), "label %d"))
          s.SetReplay(shown - 1);
        const tr::FootstepLabel& l = d.labels[static_cast<size_t>(s.replay())];
        ImGui::Text("step %d · %s leg · nominal (%d, %d) → chosen (%d, %d)", l.step, tr::LegName(l.leg), l.nominal.i,
                    l.nominal.j, l.chosen.i, l.chosen.j);
      }
    }
    if (!d.label_path.empty())
      ImGui::TextWrapped("These labels were made along a straight walk across the board (faint amber), with "
                         "fixed-spaced foot placements: the lecture's protocol. The body path is the teacher's own.");
    ImGui::Spacing();
    ImGui::TextWrapped("Scene: amber = body path, white dot = nominal foothold, amber disc = the foothold chosen. "
                       "File ▸ demonstrations open and save the path with its labels.");
    const TerrainTask::Message& m = s.last_message();
    if (!m.text.empty()) {
      ImGui::Spacing();
      if (m.error) ImGui::PushStyleColor(ImGuiCol_Text, kBad);
      ImGui::TextWrapped("%s", m.text.c_str());
      if (m.error) ImGui::PopStyleColor();
    }
  }

 private:
  // A 9 × 9-cell search area is a few pixels on a whole 5 m board: while labelling, the scene zooms
  // to the robot (± 45 cells) and follows it from step to step; afterwards the whole board again.
  void FollowTheStep(ViewContext& ctx, TerrainTask& s) {
    const tr::LabelSession* ls = s.label_session();
    if (!ls) {
      if (followed_ >= 0) ctx.ws.RequestFit();
      followed_ = -1;
      return;
    }
    if (!follow_ || ls->Finished() || static_cast<int>(ls->Index()) == followed_) return;
    const tr::Point c = ls->Current().pose.position;
    const float x = static_cast<float>(c.x / s.map().cell_size), y = static_cast<float>(c.y / s.map().cell_size);
    Camera2D& camera = ctx.ws.camera();
    if (followed_ < 0) camera.Fit({x - 45, y - 45}, {x + 45, y + 45}, ImGui::GetFontSize());
    else camera.center = {x, y};
    followed_ = static_cast<int>(ls->Index());
  }
  bool follow_ = true;
  int followed_ = -1;  // the step the camera is on (−1: not labelling)
};

// A line plot with labelled axes (ImPlot is not packaged in Debian)
void ProfilePlot(const std::vector<tr::ProfileSample>& samples, float height) {
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const float w = ImGui::GetContentRegionAvail().x, font = ImGui::GetFontSize();
  ImGui::Dummy(ImVec2(w, height));
  const ImVec2 lo(p0.x + font * 3.2f, p0.y + font * 0.5f), hi(p0.x + w - font * 0.6f, p0.y + height - font * 2.6f);
  const ImU32 fg = ImGui::GetColorU32(ImGuiCol_Text), grid = ImGui::GetColorU32(ImGuiCol_Border);
  double x1 = samples.back().distance, y0 = samples.front().height, y1 = y0;
  for (const tr::ProfileSample& s : samples) y0 = std::min(y0, s.height), y1 = std::max(y1, s.height);
  if (y1 - y0 < 0.02) y0 -= 0.01, y1 += 0.01;
  const double pad = (y1 - y0) * 0.08;
  y0 -= pad, y1 += pad;
  x1 = std::max(x1, 1e-3);
  auto X = [&](double x) { return lo.x + static_cast<float>(x / x1) * (hi.x - lo.x); };
  auto Y = [&](double y) { return hi.y - static_cast<float>((y - y0) / (y1 - y0)) * (hi.y - lo.y); };
  dl->AddRect(lo, hi, grid);
  char buf[32];
  for (int k = 0; k <= 4; ++k) {
    const double y = y0 + (y1 - y0) * k / 4;
    dl->AddLine(ImVec2(lo.x, Y(y)), ImVec2(hi.x, Y(y)), grid);
    std::snprintf(buf, sizeof buf, "%.2f", y);
    dl->AddText(ImVec2(lo.x - ImGui::CalcTextSize(buf).x - 4, Y(y) - font * 0.5f), fg, buf);
  }
  const double step = x1 > 4 ? 1.0 : x1 > 2 ? 0.5 : 0.25;
  for (double x = 0; x <= x1 + 1e-9; x += step) {
    dl->AddLine(ImVec2(X(x), hi.y), ImVec2(X(x), hi.y + 4), fg);
    std::snprintf(buf, sizeof buf, "%g", x);
    dl->AddText(ImVec2(X(x) - ImGui::CalcTextSize(buf).x * 0.5f, hi.y + 4), fg, buf);
  }
  std::vector<ImVec2> pts;
  for (const tr::ProfileSample& s : samples) pts.push_back(ImVec2(X(s.distance), Y(s.height)));
  dl->AddPolyline(pts.data(), static_cast<int>(pts.size()), IM_COL32(200, 40, 160, 255), 0, 2.5f);
  const char* xl = "distance along the path (m)";
  dl->AddText(ImVec2((lo.x + hi.x - ImGui::CalcTextSize(xl).x) * 0.5f, hi.y + font * 1.3f), fg, xl);
  // hover: the sample under the pointer
  const ImVec2 m = ImGui::GetIO().MousePos;
  if (ImGui::IsItemHovered() && m.x >= lo.x && m.x <= hi.x) {
    const double x = (m.x - lo.x) / (hi.x - lo.x) * x1;
    const tr::ProfileSample* best = &samples.front();
    for (const tr::ProfileSample& s : samples)
      if (std::abs(s.distance - x) < std::abs(best->distance - x)) best = &s;
    dl->AddCircleFilled(ImVec2(X(best->distance), Y(best->height)), 4, fg);
    ImGui::SetTooltip("%.2f m along · height %.3f m", best->distance, best->height);
  }
}

class ProfileView final : public TerrainView {
 public:
  const char* Title() const override { return "Profile"; }
  PanelTab Tab() const override { return PanelTab::kView; }
  void ShowTerrain(ViewContext&, TerrainTask& s) override {
    Heading("Elevation along a path");
    const bool can_cross = s.CrossingCurrent() && s.crossing()->execution.body_path.size() >= 2;
    if (!can_cross) of_crossing_ = false;
    if (can_cross && s.demonstration().body_path.size() < 2) of_crossing_ = true;
    int which = of_crossing_ ? 1 : 0;
    ImGui::RadioButton("body path", &which, 0);
    ImGui::SameLine();
    ImGui::BeginDisabled(!can_cross);
    ImGui::RadioButton("last crossing", &which, 1);
    ImGui::EndDisabled();
    of_crossing_ = which == 1 && can_cross;
    // a crossing's profile is a few hundred bilinear samples: cheap enough to take every frame
    std::vector<tr::ProfileSample> crossing_samples;
    if (of_crossing_) crossing_samples = tr::ElevationProfile(s.map(), s.crossing()->execution.body_path, s.map().cell_size);
    const auto& samples = of_crossing_ ? crossing_samples : s.Profile();
    if (samples.size() < 2) {
      ImGui::TextWrapped("No body path: draw one in the Demonstrate tab (Path tool, P).");
      return;
    }
    ImGui::TextUnformatted("height (m)");
    ProfilePlot(samples, std::max(220.0f, ImGui::GetContentRegionAvail().y * 0.5f));
    double lo = samples.front().height, hi = lo, climb = 0;
    for (size_t k = 1; k < samples.size(); ++k) {
      lo = std::min(lo, samples[k].height), hi = std::max(hi, samples[k].height);
      climb += std::max(0.0, samples[k].height - samples[k - 1].height);
    }
    ImGui::TextWrapped("%.2f m long · heights %.2f to %.2f m · total climb %.2f m", samples.back().distance, lo, hi, climb);
  }

 private:
  bool of_crossing_ = false;
};

class CrossView final : public TerrainView {
 public:
  const char* Title() const override { return "Cross"; }
  PanelTab Tab() const override { return PanelTab::kWeights; }
  void ShowTerrain(ViewContext& ctx, TerrainTask& s) override {
    const float half = (ImGui::GetContentRegionAvail().x - ImGui::GetStyle().ItemSpacing.x) * 0.5f;
    const LearnedBox::Value learned = s.learned_box()->Get();
    const bool have = learned.weights.size() == tr::kNumWeights;
    Heading("Learned weights");
    if (have) {
      ImGui::TextWrapped("%s, %s on %s", learned.learner.c_str(), engine::Count(learned.iterations, "iteration").c_str(), learned.terrain.c_str());
      Tooltip("The session keeps the last learned weights when the run ends or the terrain changes.");
    }
    else
      ImGui::TextWrapped("Nothing learned yet: learn on the training board (Learn tab), then open a test terrain here.");

    Heading("A terrain never seen");
    const bool dirty = s.Dirty();
    const std::vector<std::string> tests = tr::TestPresetNames();
    std::vector<const char*> labels;
    for (const std::string& name : tests) labels.push_back(name.c_str());
    const auto [columns, width] = ButtonGrid(labels);
    int i = 0;
    for (const std::string& name : tests) {
      if (i++ % columns) ImGui::SameLine();
      ImGui::BeginDisabled(dirty);
      if (ImGui::Button(name.c_str(), ImVec2(width, 0))) {
        if (Status st = ctx.ws.OpenPreset(name); !st) ctx.ws.Say(st.error().message, true);
      }
      ImGui::EndDisabled();
    }
    if (dirty) ImGui::TextDisabled("unsaved changes: save, or use File ▸ New from preset");

    Heading("Start and goal");
    if (s.cross_start() && s.cross_goal()) {
      ImGui::Text("clicked: (%.2f, %.2f) → (%.2f, %.2f) m", s.cross_start()->x, s.cross_start()->y, s.cross_goal()->x,
                  s.cross_goal()->y);
      ImGui::SameLine();
      if (ImGui::SmallButton("clear")) s.ClearCrossEnds();
    } else {
      const float label = ImGui::CalcTextSize("evaluation pair").x + ImGui::GetStyle().ItemInnerSpacing.x;
      ImGui::SetNextItemWidth(std::min(half, ImGui::GetContentRegionAvail().x - label));
      ImGui::SliderInt("evaluation pair", &pair_, 0, 4);
      Tooltip("The evaluation's start/goal pairs: west edge to east edge at five heights.");
      ToolButton(s, TerrainTool::kCross, "Or click a start and a goal (X)", -1, "Click the start, then the goal.");
    }
    if (ImGui::Button("Cross with the learned weights", ImVec2(-1, 0))) {
      if (Status st = s.Cross(true, pair_); !st) ctx.ws.Say(st.error().message, true);
    }
    if (ImGui::Button("Cross with flat weights (for comparison)", ImVec2(-1, 0))) {
      if (Status st = s.Cross(false, pair_); !st) ctx.ws.Say(st.error().message, true);
    }
    Tooltip("Flat: cost = length (straight line), footholds all equal (the nominal one).");

    Heading("Every evaluation pair on this terrain");
    if (ImGui::Button("Compare learned and flat (5 crossings each)", ImVec2(-1, 0))) (void)s.CompareCrossings();
    if (!s.comparison().empty() &&
        ImGui::BeginTable("cmp", 4, ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
      const float num = ImGui::CalcTextSize("crossed ").x;
      ImGui::TableSetupColumn("weights", ImGuiTableColumnFlags_WidthStretch);
      ImGui::TableSetupColumn("crossed", ImGuiTableColumnFlags_WidthFixed, num);
      ImGui::TableSetupColumn("bad", ImGuiTableColumnFlags_WidthFixed, num * 0.6f);
      ImGui::TableSetupColumn("falls", ImGuiTableColumnFlags_WidthFixed, num * 0.7f);
      ImGui::TableHeadersRow();
      for (const CrossingSummary& r : s.comparison()) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextWrapped("%s", r.weights_name.c_str());
        ImGui::TableNextColumn();
        ImGui::Text("%d/%d", r.successes, r.crossings);
        ImGui::TableNextColumn();
        ImGui::Text("%d", r.bad_footholds);
        ImGui::TableNextColumn();
        ImGui::Text("%d", r.falls);
      }
      ImGui::EndTable();
    }
    if (const auto& c = s.crossing()) {
      Heading("The crossing");
      ImGui::TextWrapped("%s on %s", c->weights_name.c_str(), s.map().name.c_str());
      if (!s.CrossingCurrent()) ImGui::TextDisabled("(planned on an earlier version of this terrain: cross again)");
      ImGui::PushStyleColor(ImGuiCol_Text, c->execution.success ? kGood : kBad);
      ImGui::TextWrapped("%s", s.CrossingResult().c_str());
      ImGui::PopStyleColor();
      if (const std::string prev = s.PreviousResult(); !prev.empty())
      {
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.85f, 0.45f, 0.0f, 1.0f));
        ImGui::TextWrapped("in orange: %s", prev.c_str());
        ImGui::PopStyleColor();
      }
      if (ImGui::Button(c->playing ? "Pause (Space)" : "Play (Space)", ImVec2(half * 0.6f, 0))) s.SetCrossingPlaying(!c->playing);
      ImGui::SameLine();
      ImGui::SetNextItemWidth(-1);
      int k = static_cast<int>(c->position);
      if (ImGui::SliderInt("##step", &k, 0, static_cast<int>(c->execution.steps.size()), "step %d")) s.SetCrossingPosition(k);
      ImGui::TextWrapped("Scene: white = the planned body path, blue = footholds the judge accepts, red = bad "
                         "ones; white and yellow discs = start and goal.");
    }

    if (have) {
      Heading("The learned weights (and the flat ones)");
      WeightBars("terrain-w", tr::FeatureNames(), learned.weights, tr::FlatWeights(), 190.0f, "learned", "flat");
    }
  }

 private:
  int pair_ = 2;
};

// The shared Learn tab, with the session's messages pumped like the other tabs
class LearnView final : public View {
 public:
  LearnView() : inner_(MakeLearnerView()) {}
  const char* Title() const override { return inner_->Title(); }
  PanelTab Tab() const override { return inner_->Tab(); }
  void Show(ViewContext& ctx) override {
    if (TerrainTask* s = SessionOf(ctx)) PumpMessages(ctx, *s);
    inner_->Show(ctx);
  }

 private:
  std::unique_ptr<View> inner_;
};

}  // namespace

namespace {

std::vector<std::unique_ptr<View>> MakeTerrainViews() {
  std::vector<std::unique_ptr<View>> views;
  views.push_back(std::make_unique<EditView>());
  views.push_back(std::make_unique<DemonstrateView>());
  views.push_back(std::make_unique<ProfileView>());
  views.push_back(std::make_unique<LearnView>());
  views.push_back(std::make_unique<CrossView>());
  return views;
}

// the task's tabs, found by its registry id (gui/task_views.h)
const bool kRegistered = RegisterTaskViews("terrain", &MakeTerrainViews);

}  // namespace

}  // namespace apprentice::gui
