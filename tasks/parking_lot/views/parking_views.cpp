// The parking-lot task's side-panel tabs: Edit (lot presets, tools, the selection, validation),
// Demos (styles, driving with its HUD, replay, the list), Features (the demonstration against the
// timeline's planned behaviour and against the learned cost planned in this lot) and the shared
// Learn tab. ImGui only: every action goes through ParkingTask (tasks/parking_lot/session.h).
// Registered for the task "parking-lot" (gui/task_views.h).

#include <imgui.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "engine/palette.h"
#include "engine/plural.h"
#include "gui/task_views.h"
#include "gui/views/view.h"
#include "tasks/parking_lot/session.h"

namespace apprentice::gui {

using tasks::parking::ParkingBehaviourPtr;
using tasks::parking::ParkingTask;
namespace pk = tasks::parking;

namespace {

using Tool = ParkingTask::Tool;

ParkingTask* Session(ViewContext& ctx) { return dynamic_cast<ParkingTask*>(ctx.ws.task()); }

void Report(ViewContext& ctx, const Status& s) {
  if (!s) ctx.Fail(s.error().message);
}

// what the scene's colours mean: the roles of engine/palette.h, as the scene's legend
void Legend() {
  namespace palette = engine::palette;
  const auto col = [](uint32_t c) { return ImGui::ColorConvertU32ToFloat4(c); };
  ImGui::TextColored(col(palette::kDemonstration), "demonstration");
  ImGui::SameLine();
  ImGui::TextColored(col(palette::kDemonstrationReverse), "(reverse)");
  ImGui::TextColored(col(palette::kLearner), "learned plan, its car");
  ImGui::SameLine();
  ImGui::TextColored(col(palette::kLearnerReverse), "(reverse)");
}

void SessionMessage(const ParkingTask& s) {
  if (s.message().empty()) return;
  if (s.message_is_error()) ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.85f, 0.2f, 0.15f, 1.0f));
  ImGui::TextWrapped("%s", s.message().c_str());
  if (s.message_is_error()) ImGui::PopStyleColor();
}

// the lot's reference length L_ref (features.h: width + height of the bounds)
double ReferenceLength(const pk::Lot& lot) {
  if (lot.boundary.size() < 3) return 1.0;
  const auto b = lot.Bounds();
  return (b[1].x() - b[0].x()) + (b[1].y() - b[0].y());
}

// a table of path features: one row per feature, one column per path (empty φ: "—"); the first
// rows are what a teacher reads (reverse share, cusps, length in metres), then every feature
void FeatureTable(const char* id, const std::vector<std::string>& columns, const std::vector<Eigen::VectorXd>& phis,
                  const std::vector<double>& l_ref) {
  const int n = static_cast<int>(columns.size());
  if (!ImGui::BeginTable(id, n + 1, ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp))
    return;
  ImGui::TableSetupColumn("feature", ImGuiTableColumnFlags_WidthStretch, 2.0f);
  for (const std::string& c : columns) ImGui::TableSetupColumn(c.c_str(), ImGuiTableColumnFlags_WidthStretch, 1.0f);
  ImGui::TableHeadersRow();
  auto row = [&](const char* name, auto value) {
    ImGui::TableNextRow();
    ImGui::TableSetColumnIndex(0);
    ImGui::TextUnformatted(name);
    for (int c = 0; c < n; ++c) {
      ImGui::TableSetColumnIndex(c + 1);
      if (phis[c].size() != pk::kNumFeatures) {
        ImGui::TextDisabled("—");
        continue;
      }
      ImGui::TextUnformatted(value(c).c_str());
    }
  };
  auto fmt = [](const char* f, double v) {
    char buf[48];
    std::snprintf(buf, sizeof buf, f, v);
    return std::string(buf);
  };
  row("reverse share", [&](int c) {
    const auto& p = phis[c];
    return fmt("%.0f %%", p[pk::kLength] > 0 ? 100.0 * p[pk::kReverseLength] / p[pk::kLength] : 0.0);
  });
  row("cusps", [&](int c) { return fmt("%.1f", phis[c][pk::kCusps] * 10.0); });
  row("length (m)", [&](int c) { return fmt("%.1f", phis[c][pk::kLength] * l_ref[c]); });
  const auto& names = pk::FeatureNames();
  for (int k = 0; k < pk::kNumFeatures; ++k) row(names[k].c_str(), [&](int c) { return fmt("%.4f", phis[c][k]); });
  ImGui::EndTable();
}

// ---- Edit ----

struct ToolEntry {
  Tool tool;
  const char* label;
  const char* key;
  const char* help;
};
constexpr ToolEntry kTools[] = {
    {Tool::kSelect, "Select / move", "V", "Click an obstacle, a goal, a lane or the start; drag to move it.\nQ / E rotate by 15°, Delete deletes."},
    {Tool::kCar, "Parked car", "C", "Click to park a 4.8 × 2.0 m car (drag to place it)."},
    {Tool::kIsland, "Island", "I", "Click the vertices of a polygon; Enter closes it, Backspace drops the last, Escape cancels."},
    {Tool::kLane, "Lane", "N", "Drag from the lane's start to its end: one-way lanes are driven from → to."},
    {Tool::kStart, "Start pose", "T", "Click sets the car's start; drag sets its heading."},
    {Tool::kGoal, "Goal spot", "G", "Click adds a parking spot (or grabs one); drag sets its heading."},
};

class ParkingEditView final : public View {
 public:
  const char* Title() const override { return "Edit"; }
  PanelTab Tab() const override { return PanelTab::kEdit; }
  void Show(ViewContext& ctx) override {
    ParkingTask* s = Session(ctx);
    if (!s) return;
    const pk::Lot& lot = s->lot();

    Heading("Lot");
    if (ImGui::BeginCombo("preset", lot.name.c_str())) {
      for (const TaskPreset& p : s->Presets())
        if (ImGui::Selectable(p.label.c_str(), p.id == lot.name)) {
          // the lot and its demonstrations are replaced: unsaved work is asked about first
          // (the action may run after this frame: it holds the workspace and the error reporter, not ctx)
          const std::string id = p.id;
          Workspace* ws = &ctx.ws;
          auto report = ctx.report_error;
          void* app = ctx.app;
          ctx.ConfirmDiscard("open the preset " + id, [ws, report, app, id] {
            if (Status st = ws->OpenPreset(id); !st) report(app, st.error().message);
          });
        }
      ImGui::EndCombo();
    }
    if (lot.boundary.size() >= 3) {
      const auto b = lot.Bounds();
      ImGui::Text("%.0f × %.0f m · %s · %s · %s", b[1].x() - b[0].x(), b[1].y() - b[0].y(),
                  engine::Count(static_cast<long long>(lot.obstacles.size()), "obstacle").c_str(),
                  engine::Count(static_cast<long long>(lot.lanes.size()), "lane").c_str(),
                  engine::Count(static_cast<long long>(lot.goals.size()), "goal").c_str());
    }
    if (const Status& v = s->Validity(); !v) {
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.85f, 0.2f, 0.15f, 1.0f));
      ImGui::TextWrapped("Invalid lot: %s", v.error().message.c_str());
      ImGui::PopStyleColor();
    } else {
      ImGui::TextDisabled("valid: the planner and the car can use it");
    }

    Heading("Tool");
    const float half = (ImGui::GetContentRegionAvail().x - ImGui::GetStyle().ItemSpacing.x) * 0.5f;
    int i = 0;
    for (const ToolEntry& t : kTools) {
      char label[64];
      std::snprintf(label, sizeof label, "%s  (%s)", t.label, t.key);
      const bool selected = s->tool() == t.tool;
      if (selected) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive));
      if (ImGui::Button(label, ImVec2(half, 0))) s->SetTool(t.tool);
      if (selected) ImGui::PopStyleColor();
      Tooltip(t.help);
      if (++i % 2) ImGui::SameLine();
    }
    if (i % 2) ImGui::NewLine();
    bool two_way = s->lane_two_way();
    if (ImGui::Checkbox("two-way lane", &two_way)) s->SetLaneTwoWay(two_way);
    Tooltip("The lane tool's next lane and the selected lane: two-way lanes have no driving direction.");
    if (s->tool() == Tool::kIsland) {
      ImGui::SameLine();
      ImGui::BeginDisabled(s->island_points().size() < 3);
      if (ImGui::Button("Close island (Enter)")) Report(ctx, s->CloseIsland());
      ImGui::EndDisabled();
      ImGui::TextDisabled("%s so far", engine::Count(static_cast<long long>(s->island_points().size()), "vertex", "vertices").c_str());
    }
    ImGui::TextDisabled("snapping 0.5 m and 15° (hold Shift: off)");

    Heading("Selection");
    const ParkingTask::Selection& sel = s->selection();
    using K = ParkingTask::Selection::Kind;
    switch (sel.kind) {
      case K::kNone: ImGui::TextDisabled("nothing selected (Select tool: click something)"); break;
      case K::kObstacle: ImGui::Text("obstacle %d (%s)", sel.index + 1, lot.obstacles[sel.index].kind.c_str()); break;
      case K::kGoal: ImGui::Text("goal %d \"%s\"", sel.index + 1, lot.goals[sel.index].name.c_str()); break;
      case K::kStart: ImGui::Text("the start pose"); break;
      case K::kLane: ImGui::Text("lane %d (%s)", sel.index + 1, lot.lanes[sel.index].two_way ? "two-way" : "one-way"); break;
    }
    if (const std::optional<double> h = s->SelectionHeading()) {
      if (!ImGui::IsAnyItemActive() || !heading_active_) heading_ = static_cast<float>(*h);
      ImGui::SetNextItemWidth(ImGui::GetFontSize() * 10);
      ImGui::SliderFloat("heading °", &heading_, -180.0f, 180.0f, "%.0f");
      heading_active_ = ImGui::IsItemActive();
      if (ImGui::IsItemDeactivatedAfterEdit()) Report(ctx, s->SetSelectionHeading(heading_));  // one undo step
    }
    ImGui::BeginDisabled(sel.kind == K::kNone);
    if (ImGui::Button("Rotate +15° (Q)")) Report(ctx, s->RotateSelection(15));
    ImGui::SameLine();
    if (ImGui::Button("−15° (E)")) Report(ctx, s->RotateSelection(-15));
    if (ImGui::Button("Duplicate")) Report(ctx, s->DuplicateSelection());
    ImGui::SameLine();
    if (ImGui::Button("Delete")) Report(ctx, s->DeleteSelection());
    ImGui::EndDisabled();

    Heading("Undo");
    ImGui::BeginDisabled(!s->CanUndo());
    if (ImGui::Button("Undo (Ctrl+Z)")) ctx.ws.Undo();
    ImGui::EndDisabled();
    Tooltip(s->CanUndo() ? ("Undo: " + s->UndoLabel()).c_str() : "Nothing to undo");
    ImGui::SameLine();
    ImGui::BeginDisabled(!s->CanRedo());
    if (ImGui::Button("Redo (Ctrl+Y)")) ctx.ws.Redo();
    ImGui::EndDisabled();
    Tooltip(s->CanRedo() ? ("Redo: " + s->RedoLabel()).c_str() : "Nothing to redo");
    SessionMessage(*s);
  }

 private:
  float heading_ = 0.0f;
  bool heading_active_ = false;
};

// ---- Demos ----

class ParkingDemosView final : public View {
 public:
  const char* Title() const override { return "Demos"; }
  PanelTab Tab() const override { return PanelTab::kDemos; }
  void Show(ViewContext& ctx) override {
    ParkingTask* s = Session(ctx);
    if (!s) return;
    const pk::Lot& lot = s->lot();

    if (s->driving()) {
      ShowDrive(ctx, *s);
      return;
    }
    Heading("Style");
    ImGui::TextWrapped("Load the shipped demonstrations of a driving style (training lots):");
    for (const std::string& style : pk::StyleNames()) {
      const bool on = s->style() == style;
      if (on) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive));
      if (ImGui::Button(style.c_str())) Report(ctx, s->ChooseStyle(style));
      if (on) ImGui::PopStyleColor();
      ImGui::SameLine();
    }
    ImGui::NewLine();

    Heading("Drive");
    if (ImGui::Button("Drive a demonstration")) Report(ctx, s->BeginDrive());
    Tooltip("The Box2D car at the start: ↑/W throttle, ↓/S brake, ←/→ steer, R reverse gear, Enter ends, Escape cancels.");

    Heading("Demonstrations");
    const auto& demos = s->demos();
    if (demos.empty()) ImGui::TextDisabled("none: drive one or load a style");
    if (!demos.empty() &&
        ImGui::BeginTable("demos", 6, ImGuiTableFlags_Borders | ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
      ImGui::TableSetupColumn("#");
      ImGui::TableSetupColumn("style");
      ImGui::TableSetupColumn("goal");
      ImGui::TableSetupColumn("time");
      ImGui::TableSetupColumn("collision");
      ImGui::TableSetupColumn("");
      ImGui::TableHeadersRow();
      int remove = -1;
      for (int i = 0; i < static_cast<int>(demos.size()); ++i) {
        const pk::Demonstration& d = demos[i];
        ImGui::PushID(i);
        ImGui::TableNextRow();
        ImGui::TableSetColumnIndex(0);
        char label[16];
        std::snprintf(label, sizeof label, "%d", i + 1);
        if (ImGui::Selectable(label, s->selected_demo() == i, ImGuiSelectableFlags_SpanAllColumns)) s->SelectDemo(i);
        ImGui::TableSetColumnIndex(1);
        ImGui::TextUnformatted(d.style.c_str());
        ImGui::TableSetColumnIndex(2);
        ImGui::TextUnformatted(d.goal < static_cast<int>(lot.goals.size()) ? lot.goals[d.goal].name.c_str() : "?");
        ImGui::TableSetColumnIndex(3);
        ImGui::Text("%.1f s", d.samples.empty() ? 0.0 : d.samples.back().t - d.samples.front().t);
        ImGui::TableSetColumnIndex(4);
        if (d.Collided()) ImGui::TextColored(ImVec4(0.85f, 0.2f, 0.15f, 1.0f), "flagged");
        else ImGui::TextDisabled("none");
        ImGui::TableSetColumnIndex(5);
        if (ImGui::SmallButton("delete")) remove = i;
        ImGui::PopID();
      }
      ImGui::EndTable();
      if (remove >= 0) Report(ctx, s->DeleteDemo(remove));
    }

    if (s->selected_demo() >= 0) {
      Heading("Replay");
      float t = static_cast<float>(s->replay_time());
      if (ImGui::Button(s->playing() ? "Pause (Space)" : "Play (Space)")) s->SetPlaying(!s->playing());
      ImGui::SameLine();
      ImGui::SetNextItemWidth(-1);
      if (ImGui::SliderFloat("##t", &t, 0.0f, static_cast<float>(s->ReplayLength()), "%.1f s")) {
        s->SetPlaying(false);
        s->SetReplayTime(t);
      }
      const Eigen::VectorXd phi = s->DemoFeatures(s->selected_demo());
      char col[32];
      std::snprintf(col, sizeof col, "demo %d", s->selected_demo() + 1);
      FeatureTable("demo-features", {col}, {phi}, {ReferenceLength(lot)});
    }
    SessionMessage(*s);
  }

 private:
  static void ShowDrive(ViewContext& ctx, ParkingTask& s) {
    const ParkingTask::Drive& d = *s.drive();
    Heading("Driving");
    // the HUD: big enough to read on a projector
    ImGui::Text("speed %.1f m/s   gear %s   time %.1f s", std::abs(d.sim->speed()), d.controls.reverse ? "REVERSE" : "forward",
                d.sim->time());
    ImGui::Text("%zu samples at 10 Hz   steer %+.2f", d.demo.samples.size(), d.controls.steer);
    if (d.sim->ever_collided()) ImGui::TextColored(ImVec4(0.85f, 0.2f, 0.15f, 1.0f), "the car touched something");
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextWrapped("↑/W throttle · ↓/S brake · ←/→ steer · R gear · Enter ends · Esc cancels");
    ImGui::PopStyleColor();
    if (s.awaiting_keep()) {
      ImGui::TextWrapped("This drive collided. Keep it with the collision flagged, or discard it?");
      if (ImGui::Button("Keep (flagged)")) Report(ctx, s.KeepDrive());
      ImGui::SameLine();
      if (ImGui::Button("Discard")) s.DiscardDrive();
    } else {
      if (ImGui::Button("End (Enter)")) Report(ctx, s.EndDrive());
      ImGui::SameLine();
      if (ImGui::Button(d.controls.reverse ? "Forward gear (R)" : "Reverse gear (R)")) s.ToggleReverse();
      ImGui::SameLine();
      if (ImGui::Button("Cancel (Esc)")) s.CancelDrive();
    }
    Heading("Features of the path so far");
    FeatureTable("drive-features", {"driven"}, {s.DriveFeatures()}, {ReferenceLength(s.lot())});
  }
};

// ---- Features: the demonstration against the plans ----

class ParkingFeaturesView final : public View {
 public:
  const char* Title() const override { return "Features"; }
  PanelTab Tab() const override { return PanelTab::kWeights; }
  void Show(ViewContext& ctx) override {
    ParkingTask* s = Session(ctx);
    if (!s) return;
    const Learning& L = ctx.ws.learning();
    std::vector<std::string> columns;
    std::vector<Eigen::VectorXd> phis;
    std::vector<double> refs;
    std::string demos_elsewhere;  // the lot of the demonstrations a learned plan came from
    const double here = ReferenceLength(s->lot());
    if (!s->demos().empty()) {
      columns.push_back("demos");  // μ_E
      phis.push_back(s->DemoMean());
      refs.push_back(here);
    }

    Heading("Learning");
    const LearnerRun* run = L.run();
    const RecordPtr record = L.SelectedRecord();
    if (run && record && run->document_version == s->DocumentVersion()) {
      if (ParkingBehaviourPtr b = s->RecordBehaviour(*run, *record)) {
        char col[32];
        std::snprintf(col, sizeof col, "iteration %d", record->iteration);
        columns.push_back(col);
        phis.push_back(b->planned.mu);
        refs.push_back(here);
        ImGui::TextWrapped("Iteration %d planned %zu path(s) (blue car): its features beside the demonstrations'.",
                           record->iteration, b->planned.plans.size());
      } else {
        ImGui::TextDisabled("iteration %d: its plan is not published yet", record->iteration);
      }
    } else if (run && run->document_version != s->DocumentVersion()) {
      ImGui::TextWrapped("The run learned on another version of the document: its iterations are not drawn here.");
    } else {
      ImGui::TextWrapped("Learn (Learn tab, or L) to see each iteration's planned path and its features here.");
    }

    Heading("Plan in this lot with the learned weights");
    if (!s->LearnedPlanCurrent())
      ImGui::TextWrapped("After learning, open a test lot (Edit ▸ preset) and plan it under the cost the run learned "
                         "(its behaviour closest to μ_E).");
    ImGui::BeginDisabled(s->planning() || !s->HasLearnedCost());
    if (ImGui::Button("Plan here with the learned weights")) Report(ctx, s->PlanLearned());
    ImGui::EndDisabled();
    if (s->planning()) {
      ImGui::SameLine();
      ImGui::TextUnformatted("planning…");
    }
    if (const auto& p = s->learned_plan()) {
      if (!p->result) {
        ImGui::TextColored(ImVec4(0.85f, 0.2f, 0.15f, 1.0f), "%s", p->result.error().message.c_str());
      } else if (s->LearnedPlanCurrent()) {
        if (const auto& data = s->last_run(); data && data->lot_name != s->lot().name) {
          // the demonstrations it learned from were driven in the training lot
          columns.push_back("demos");  // a short header: the table is narrow
          demos_elsewhere = data->lot_name;
          phis.push_back(data->mu_demo);
          refs.push_back(ReferenceLength(data->lot_planner->lot()));
        }
        columns.push_back("plan here");
        phis.push_back(p->result->mu);
        refs.push_back(here);
        ImGui::TextWrapped("%s: planned with the cost learned from the %s demonstrations (blue car)", p->lot_name.c_str(),
                           p->style.c_str());
      }
    }
    Heading("Features");
    Legend();
    FeatureTable("features", columns, phis, refs);
    if (!demos_elsewhere.empty())
      ImGui::TextWrapped("demos: the demonstrations in %s it learned from", demos_elsewhere.c_str());
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextWrapped("normalised path features (tasks/parking_lot/README.md); all are costs");
    ImGui::PopStyleColor();
    SessionMessage(*s);
  }
};

}  // namespace

namespace {

std::vector<std::unique_ptr<View>> MakeParkingViews() {
  std::vector<std::unique_ptr<View>> views;
  views.push_back(std::make_unique<ParkingEditView>());
  views.push_back(std::make_unique<ParkingDemosView>());
  views.push_back(std::make_unique<ParkingFeaturesView>());
  views.push_back(MakeLearnerView());
  return views;
}

// the task's tabs, found by its registry id (gui/task_views.h)
const bool kRegistered = RegisterTaskViews("parking-lot", &MakeParkingViews);

}  // namespace

}  // namespace apprentice::gui
