// The gridworld's side-panel tabs: Edit (tools, terrain palette, resize, undo), Demos (laying,
// list, replay, expert), Weights (what-if sliders and bars, plan status), the shared Learn tab
// (gui/views/learner_view.cpp), View (overlays, theme, font scale); and its View-menu items. They
// read and change the task (tasks/gridworld/session.h), registered by its id (gui/task_views.h).

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/plural.h"
#include "gui/task_views.h"
#include "gui/views/plots.h"
#include "gui/views/view.h"
#include "tasks/gridworld/session.h"

namespace apprentice::gui {

namespace gw = tasks::gridworld;
using gw::CellFill;
using gw::DemoColor;
using gw::GridworldTask;
using gw::Tool;

namespace {

GridworldTask* Grid(ViewContext& ctx) { return dynamic_cast<GridworldTask*>(ctx.ws.task()); }

ImVec4 ToVec4(uint32_t c) { return ImGui::ColorConvertU32ToFloat4(c); }

struct ToolEntry {
  Tool tool;
  const char* label;
  const char* key;
  const char* help;
};
constexpr ToolEntry kTools[] = {
    {Tool::kDemo, "Demonstrate", "D", "Click cells to lay a path: each click extends it along a shortest route.\nArrow keys drive it one cell at a time; Enter finishes, Esc cancels, Backspace steps back."},
    {Tool::kBrush, "Brush", "B", "Paint the selected terrain cell by cell (drag to paint a stroke; one undo step)."},
    {Tool::kRect, "Rectangle", "R", "Drag a rectangle and fill it with the selected terrain."},
    {Tool::kFill, "Flood fill", "F", "Fill the connected region of one terrain with the selected terrain."},
    {Tool::kStart, "Start cell", "S", "Click a cell to add it to (or remove it from) the start cells."},
    {Tool::kGoal, "Goal", "G", "Click a cell to make it the goal (click the goal again to remove it)."},
    {Tool::kPan, "Pan", "H", "Drag to move the view (the right or middle button pans with every tool)."},
};

class EditPanel final : public View {
 public:
  const char* Title() const override { return "Edit"; }
  PanelTab Tab() const override { return PanelTab::kEdit; }
  void Show(ViewContext& ctx) override {
    Workspace& ws = ctx.ws;
    GridworldTask* grid = Grid(ctx);
    if (!grid) return;
    const gw::GridWorld& world = grid->world();
    Heading("Tool");
    const float half = (ImGui::GetContentRegionAvail().x - ImGui::GetStyle().ItemSpacing.x) * 0.5f;
    int i = 0;
    for (const ToolEntry& t : kTools) {
      char label[64];
      std::snprintf(label, sizeof label, "%s  (%s)", t.label, t.key);
      const bool selected = grid->tool() == t.tool;
      if (selected) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive));
      if (ImGui::Button(label, ImVec2(half, 0))) grid->SetTool(t.tool);
      if (selected) ImGui::PopStyleColor();
      Tooltip(t.help);
      if (++i % 2) ImGui::SameLine();
    }
    if (i % 2) ImGui::NewLine();

    Heading("Terrain to paint");
    for (int k = 0; k < static_cast<int>(world.terrains.size()); ++k) {
      ImGui::PushID(k);
      const bool selected = grid->brush_terrain() == k;
      if (ImGui::ColorButton("##swatch", ToVec4(world.terrains[k].color), ImGuiColorEditFlags_NoTooltip,
                             ImVec2(ImGui::GetFrameHeight() * 1.4f, ImGui::GetFrameHeight())))
        grid->SetBrushTerrain(k);
      ImGui::SameLine();
      char label[96];
      std::snprintf(label, sizeof label, "%d  %s", k + 1, world.terrains[k].name.c_str());
      if (ImGui::Selectable(label, selected, 0, ImVec2(0, ImGui::GetFrameHeight()))) grid->SetBrushTerrain(k);
      Tooltip("Select this terrain for the brush, rectangle and fill tools (keys 1-9).");
      ImGui::PopID();
    }

    Heading("Undo");
    ImGui::BeginDisabled(!grid->history().CanUndo());
    if (ImGui::Button("Undo (Ctrl+Z)")) ws.Undo();
    ImGui::EndDisabled();
    Tooltip(grid->history().CanUndo() ? ("Undo: " + grid->history().UndoLabel()).c_str() : "Nothing to undo");
    ImGui::SameLine();
    ImGui::BeginDisabled(!grid->history().CanRedo());
    if (ImGui::Button("Redo (Ctrl+Y)")) ws.Redo();
    ImGui::EndDisabled();
    Tooltip(grid->history().CanRedo() ? ("Redo: " + grid->history().RedoLabel()).c_str() : "Nothing to redo");
    ImGui::TextDisabled("%s to undo", engine::Count(static_cast<long long>(grid->history().UndoDepth()), "edit").c_str());

    Heading("Size");
    if (width_ <= 0 || last_version_ != ws.document_version()) {
      width_ = world.width;
      height_ = world.height;
      last_version_ = ws.document_version();
    }
    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 6);
    ImGui::InputInt("width", &width_);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 6);
    ImGui::InputInt("height", &height_);
    if (ImGui::Button("Resize")) {
      if (Status s = grid->Resize(width_, height_); !s) ctx.Fail(s.error().message);
      else ws.RequestFit();
    }
    Tooltip("Keeps the terrain that fits; starts, goal and demonstrations outside are dropped (undoable).");

    Heading("World");
    ImGui::TextWrapped("%s", world.description.empty() ? world.name.c_str() : world.description.c_str());
    ImGui::Text("%s · %s · slip %.2f · γ %.2f", engine::Count(world.NumFeatures(), "feature").c_str(), engine::Count(world.num_actions, "action").c_str(), world.slip, world.gamma);
  }

 private:
  int width_ = 0, height_ = 0;
  uint64_t last_version_ = 0;
};

class DemosPanel final : public View {
 public:
  const char* Title() const override { return "Demos"; }
  PanelTab Tab() const override { return PanelTab::kDemos; }
  void Show(ViewContext& ctx) override {
    GridworldTask* grid = Grid(ctx);
    if (!grid) return;
    Heading("Lay a demonstration");
    if (grid->recorder().Empty()) {
      ImGui::TextWrapped("With the Demonstrate tool (D), click cells or drive with the arrow keys.");
    } else {
      ImGui::Text("Path: %s", engine::Count(static_cast<long long>(grid->recorder().Cells().size()), "cell").c_str());
      if (ImGui::Button("Finish (Enter)")) grid->FinishDemo();
      Tooltip("Add the path to the demonstrations.");
      ImGui::SameLine();
      if (ImGui::Button("Cancel (Esc)")) grid->CancelDemo();
      ImGui::SameLine();
      if (ImGui::Button("Back (⌫)")) grid->PopDemoCell();
      Tooltip("Remove the last cell (Backspace).");
    }
    ImGui::BeginDisabled(!grid->HasTrueWeights());
    if (ImGui::Button("Add expert demonstration")) {
      if (Status s = grid->AddExpertDemo(); !s) ctx.Fail(s.error().message);
    }
    ImGui::EndDisabled();
    Tooltip(grid->HasTrueWeights() ? "The greedy path of the optimal policy under the scenario's true weights."
                                : "Only for scenarios with known true weights.");

    const auto& demos = grid->doc().demos.trajectories;
    char heading[64];
    std::snprintf(heading, sizeof heading, "Demonstrations (%zu)", demos.size());
    Heading(heading);
    const float list_h = std::min(ImGui::GetTextLineHeightWithSpacing() * std::max<size_t>(3, demos.size() + 1),
                                  ImGui::GetTextLineHeightWithSpacing() * 7);
    if (ImGui::BeginChild("demo-list", ImVec2(0, list_h), true)) {
      for (int i = 0; i < static_cast<int>(demos.size()); ++i) {
        char label[96];
        std::snprintf(label, sizeof label, "#%d   %s, %s", i + 1, engine::Count(static_cast<long long>(demos[i].states.size()), "cell").c_str(),
                      engine::Count(static_cast<long long>(demos[i].actions.size()), "move").c_str());
        // a swatch in the colour the scene draws this demonstration in
        const ImVec2 p = ImGui::GetCursorScreenPos();
        const float h = ImGui::GetTextLineHeight();
        ImGui::GetWindowDrawList()->AddRectFilled(ImVec2(p.x, p.y + h * 0.2f), ImVec2(p.x + h * 0.9f, p.y + h * 0.8f),
                                                  DemoColor(i, grid->selected_demo() == i));
        ImGui::SetCursorScreenPos(ImVec2(p.x + h * 1.2f, p.y));
        if (ImGui::Selectable(label, grid->selected_demo() == i)) grid->SelectDemo(i);
      }
      if (demos.empty()) ImGui::TextDisabled("none yet");
    }
    ImGui::EndChild();
    ImGui::BeginDisabled(grid->selected_demo() < 0);
    if (ImGui::Button("Delete (Del)")) grid->DeleteDemo(grid->selected_demo());
    Tooltip("Delete the selected demonstration (undoable).");
    ImGui::SameLine();
    if (ImGui::Button(grid->playing() ? "Pause (Space)" : "Play (Space)")) grid->SetPlaying(!grid->playing());
    Tooltip("Replay the selected demonstration.");
    float t = grid->timeline();
    const int length = grid->TimelineLength();
    ImGui::SetNextItemWidth(-1);
    if (ImGui::SliderFloat("##timeline", &t, 0.0f, std::max(0.0f, length - 1.0f), "step %.0f")) {
      grid->SetPlaying(false);
      grid->SetTimeline(t);
    }
    Tooltip("Scrub through the selected demonstration.");
    ImGui::EndDisabled();
  }
};

class WeightsPanel final : public View {
 public:
  const char* Title() const override { return "Weights"; }
  PanelTab Tab() const override { return PanelTab::kWeights; }
  void Show(ViewContext& ctx) override {
    Workspace& ws = ctx.ws;
    GridworldTask* grid = Grid(ctx);
    if (!grid) return;
    const auto& names = grid->feature_names();
    const Eigen::VectorXd& w = grid->weights();
    if (range_version_ != ws.document_version() || range_ <= 0) {
      double m = 1.0;
      if (grid->HasTrueWeights()) m = std::max(m, grid->world().true_weights.cwiseAbs().maxCoeff());
      if (w.size()) m = std::max(m, w.cwiseAbs().maxCoeff());
      // a float slider range: ±1e308 weights would make it infinite (issue 19); larger weights
      // are shown clamped to it until a slider moves
      range_ = static_cast<float>(m <= 1 ? 1.0 : std::ceil(std::min(m, 1e6) * 1.2));
      range_version_ = ws.document_version();
    }
    Heading("What-if weights");
    ImGui::TextWrapped("Set the reward weights by hand: the value function and the greedy policy are re-planned at once.");
    if (ImGui::Button("True weights")) grid->ResetWeights();
    Tooltip(grid->HasTrueWeights() ? "Back to the scenario's true weights." : "This scenario has no true weights: all zeros.");
    ImGui::SameLine();
    if (ImGui::Button("Zeros")) (void)grid->SetWeights(Eigen::VectorXd::Zero(w.size()));
    Tooltip("Every weight 0.");
    const float plot_h = ImGui::GetFontSize() * 9.0f;
    WeightBars("weights", names, w, grid->HasTrueWeights() ? grid->world().true_weights : Eigen::VectorXd(), plot_h,
               "what-if", "true");
    const float sliders_h = std::max(ImGui::GetFrameHeightWithSpacing() * 2,
                                     ImGui::GetContentRegionAvail().y - ImGui::GetTextLineHeightWithSpacing() * 3.2f);
    if (ImGui::BeginChild("sliders", ImVec2(0, sliders_h), false)) {
      for (int i = 0; i < static_cast<int>(names.size()) && i < w.size(); ++i) {
        ImGui::PushID(i);
        float v = static_cast<float>(std::isfinite(w[i]) ? std::clamp(w[i], -double{range_}, double{range_}) : 0.0);
        ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.55f);
        if (ImGui::SliderFloat(names[i].c_str(), &v, -range_, range_, "%.2f")) grid->SetWeightAt(i, v);
        Tooltip("Drag to change this feature's weight; Ctrl+click to type a value.");
        ImGui::PopID();
      }
    }
    ImGui::EndChild();
    Heading("Plan");
    auto plan = grid->plan();
    if (!plan) {
      ImGui::TextDisabled("planning…");
    } else {
      char millis[32] = "";
      if (ctx.settings.show_timings) std::snprintf(millis, sizeof millis, ", %.1f ms", plan->millis);
      ImGui::Text("%s: %s%s%s", plan->converged ? "Converged" : "Stopped", engine::Count(plan->sweeps, "sweep").c_str(), millis,
                  grid->PlanPending() ? "  (re-planning…)" : "");
      const gw::GridWorld& world = grid->world();
      const gw::Cell start = gw::DefaultStart(world);
      if (plan->values.size() == world.NumCells())
        ImGui::Text("V(start %d,%d) = %.2f", start.x, start.y, plan->values[world.StateOf(start)]);
    }
  }

 private:
  float range_ = 0;
  uint64_t range_version_ = 0;
};

class DisplayPanel final : public View {
 public:
  const char* Title() const override { return "View"; }
  PanelTab Tab() const override { return PanelTab::kView; }
  void Show(ViewContext& ctx) override {
    Workspace& ws = ctx.ws;
    GridworldTask* grid = Grid(ctx);
    if (!grid) return;
    gw::Overlays& o = grid->overlays();
    Heading("Cell colours");
    int fill = static_cast<int>(o.fill);
    ImGui::RadioButton("Terrain (T)", &fill, 0);
    Tooltip("The terrain types' colours.");
    ImGui::RadioButton("Reward heatmap (W)", &fill, 1);
    Tooltip("r(s) = w·φ(s) under the what-if weights: red below 0, blue above.");
    ImGui::RadioButton("Value function (V)", &fill, 2);
    Tooltip("V*(s) from value iteration under the what-if weights.");
    o.fill = static_cast<CellFill>(fill);
    Heading("Overlays");
    ImGui::Checkbox("Greedy-policy arrows (A)", &o.arrows);
    Tooltip("The optimal action in each cell under the what-if weights.");
    ImGui::Checkbox("Demonstrations (M)", &o.demos);
    ImGui::Checkbox("Numbers in cells (N)", &o.numbers);
    Tooltip("Write the reward or value into each cell when the cells are large enough.");
    ImGui::Checkbox("Compare's learned paths", &o.rollouts);
    Tooltip("The learned path of each learner of the Learn tab's Compare, in its colour, with a legend.");
    if (ImGui::Button("Fit world in view (0)")) ws.RequestFit();
    Heading("Appearance");
    int dark = ctx.settings.dark ? 1 : 0;
    ImGui::RadioButton("Light", &dark, 0);
    ImGui::SameLine();
    ImGui::RadioButton("Dark", &dark, 1);
    ctx.settings.dark = dark == 1;
    Tooltip("Light is easier to read on most projectors.");
    float scale = ctx.settings.font_scale;
    ImGui::SetNextItemWidth(ImGui::GetFontSize() * 8);
    ImGui::SliderFloat("font scale", &scale, 0.75f, 2.0f, "%.2f");
    if (ImGui::IsItemDeactivatedAfterEdit()) ctx.settings.font_scale = scale;
    Tooltip("Larger text for projectors (applied when you release the slider; Ctrl+= / Ctrl+-).");
    if (ImGui::Button("Keyboard shortcuts (F1)")) ctx.settings.show_help = !ctx.settings.show_help;
  }
};

}  // namespace

namespace {

// View ▸ the cell colours and overlays
void ViewMenu(ViewContext&, Task& task) {
  auto* grid = dynamic_cast<GridworldTask*>(&task);
  if (!grid) return;
  gw::Overlays& o = grid->overlays();
  if (ImGui::MenuItem("Terrain", "T", o.fill == CellFill::kTerrain)) o.fill = CellFill::kTerrain;
  if (ImGui::MenuItem("Reward heatmap", "W", o.fill == CellFill::kReward)) o.fill = CellFill::kReward;
  if (ImGui::MenuItem("Value function", "V", o.fill == CellFill::kValue)) o.fill = CellFill::kValue;
  ImGui::Separator();
  ImGui::MenuItem("Greedy-policy arrows", "A", &o.arrows);
  ImGui::MenuItem("Demonstrations", "M", &o.demos);
  ImGui::MenuItem("Numbers in cells", "N", &o.numbers);
  ImGui::MenuItem("Compare's learned paths", nullptr, &o.rollouts);
}

std::vector<std::unique_ptr<View>> MakeGridworldViews() {
  std::vector<std::unique_ptr<View>> views;
  views.push_back(std::make_unique<EditPanel>());
  views.push_back(std::make_unique<DemosPanel>());
  views.push_back(std::make_unique<WeightsPanel>());
  views.push_back(MakeLearnerView());
  views.push_back(std::make_unique<DisplayPanel>());
  return views;
}

const bool kRegistered = RegisterTaskViews("gridworld", &MakeGridworldViews) &&
                         RegisterTaskViewMenu("gridworld", &ViewMenu);

}  // namespace

}  // namespace apprentice::gui
