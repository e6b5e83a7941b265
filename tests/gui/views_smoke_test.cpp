// STYLE.md §6.4: every view runs for 30 frames on ImGui's null backend (no GL, no window), over
// every preset and overlay, with the pointer sweeping the scene and the tools in use; and every
// registered task's tabs (tasks/registry.h, gui/task_views.h) over each of its presets, with no
// line per task.

#include <gtest/gtest.h>
#include <imgui.h>

#include "engine/palette.h"
#include "gui/embedded_font.h"
#include "gui/imitation.h"
#include "gui/task_views.h"
#include "gui/views/learner_label.h"
#include "gui/views/view.h"
#include "tasks/registry.h"
#include "tests/gui/gridworld_of.h"

namespace apprentice::gui {
namespace {

void Fail(void*, const std::string& text) { ADD_FAILURE() << "a view reported: " << text; }

// ImGui on the null renderer: the font atlas built, nothing uploaded
ImGuiIO& NullBackend() {
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  ImFontConfig config;
  config.FontDataOwnedByAtlas = false;
  io.Fonts->AddFontFromMemoryTTF(const_cast<unsigned char*>(kDejaVuSans), static_cast<int>(kDejaVuSansSize), 20.0f, &config);
  unsigned char* pixels;
  int w, h;
  io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);  // the null renderer: build the atlas, upload nothing
  io.DisplaySize = ImVec2(1280, 800);
  io.DeltaTime = 1.0f / 60.0f;
  // as the app's OpenGL 3 renderer (GL ≥ 3.2) declares: a draw list may pass 65,536 vertices
  // (a task's scene or panels reach that; without the flag ImGui asserts), drawn with a vertex offset
  io.BackendFlags |= ImGuiBackendFlags_RendererHasVtxOffset;
  return io;
}

TEST(Views, EveryViewRunsThirtyFramesOnTheNullBackend) {
  ImGuiIO& io = NullBackend();
  {
    Workspace ws;
    UiSettings settings;
    DrawListRenderer renderer(/*gl_textures=*/false);
    SceneView scene;
    auto panels = TaskViews("gridworld");
    ASSERT_EQ(panels.size(), 5u);  // Edit, Demos, Weights, Learn, View
    const Tool tools[] = {Tool::kBrush, Tool::kRect, Tool::kFill, Tool::kStart, Tool::kGoal, Tool::kDemo, Tool::kPan};
    for (const TaskPreset& preset : Grid(ws).Presets()) {
      SCOPED_TRACE(preset.id);
      ASSERT_TRUE(ws.OpenPreset(preset.id).ok());
      ASSERT_TRUE(ws.WaitForPlan(60.0));
      if (preset.id == "toy-navigation") {
        // the Learn tab with a run on its timeline (Teach on: its explanation box too)
        ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
        ws.learning().SetTeach(true);
        ASSERT_TRUE(ws.LearnIterations(3, 60.0).ok());
        ASSERT_TRUE(ws.Compare({"projection", "maxent"}).ok());  // the Compare tab's table and plots
        ASSERT_TRUE(ws.learning().WaitCompare(60.0).ok());
      }
      for (int frame = 0; frame < 30; ++frame) {
        Grid(ws).overlays().fill = static_cast<CellFill>(frame % 3);
        Grid(ws).overlays().arrows = frame % 2 == 0;
        Grid(ws).overlays().numbers = frame % 4 < 2;
        Grid(ws).SetTool(tools[frame % 7]);
        ws.SetLearnTab(static_cast<LearnTab>(1 + frame % 4));  // every inner tab of the Learn view
        io.MousePos = ImVec2(40.0f + frame * 25.0f, 120.0f + frame * 15.0f);
        io.MouseDown[0] = frame % 3 == 1;
        ImGui::NewFrame();
        ws.Update();
        renderer.BeginFrame();
        ViewContext ctx{ws, renderer, settings, &Fail, nullptr};
        ImGui::SetNextWindowPos(ImVec2(0, 0));
        ImGui::SetNextWindowSize(ImVec2(840, 800));
        ImGui::Begin("scene");
        scene.Show(ctx);
        ImGui::End();
        ImGui::SetNextWindowPos(ImVec2(840, 0));
        ImGui::SetNextWindowSize(ImVec2(440, 800));
        ImGui::Begin("panels");
        for (auto& view : panels) {
          ImGui::PushID(view->Title());
          view->Show(ctx);
          ImGui::PopID();
        }
        ImGui::End();
        ImGui::Render();
        EXPECT_GT(ImGui::GetDrawData()->TotalVtxCount, 0);
      }
    }
    EXPECT_TRUE(ws.Undo() || !Grid(ws).history().CanUndo());
  }
  ImGui::DestroyContext();
}

TEST(Views, EveryTasksViewsRunOnTheNullBackend) {
  ImGuiIO& io = NullBackend();
  {
    UiSettings settings;
    DrawListRenderer renderer(/*gl_textures=*/false);
    for (const tasks::TaskInfo& info : tasks::Tasks()) {
      SCOPED_TRACE(info.id);
      Workspace ws;
      SceneView scene;
      ws.SetTask(info.make ? info.make() : nullptr);
      ASSERT_EQ(ws.TaskId(), info.id);
      auto panels = TaskViews(info.id);
      ASSERT_FALSE(panels.empty());
      const std::vector<Preset> presets = ws.TaskPresets();
      ASSERT_FALSE(presets.empty());
      for (const Preset& preset : presets) {
        SCOPED_TRACE(preset.id);
        ASSERT_TRUE(ws.OpenPreset(preset.id).ok());
        for (int frame = 0; frame < 12; ++frame) {
          ws.SetPanel(panels[static_cast<size_t>(frame) % panels.size()]->Tab());  // each tab in front in turn
          io.MousePos = ImVec2(60.0f + frame * 60.0f, 100.0f + frame * 50.0f);
          io.MouseDown[0] = frame % 3 == 1;
          ImGui::NewFrame();
          ws.Update();
          renderer.BeginFrame();
          ViewContext ctx{ws, renderer, settings, &Fail, nullptr};
          ImGui::SetNextWindowPos(ImVec2(0, 0));
          ImGui::SetNextWindowSize(ImVec2(840, 800));
          ImGui::Begin("scene");
          scene.Show(ctx);
          ImGui::End();
          ImGui::SetNextWindowPos(ImVec2(840, 0));
          ImGui::SetNextWindowSize(ImVec2(440, 800));
          ImGui::Begin("panels");
          for (auto& view : panels) {
            ImGui::PushID(view->Title());
            view->Show(ctx);
            ImGui::PopID();
          }
          ImGui::End();
          ImGui::Render();
          EXPECT_GT(ImGui::GetDrawData()->TotalVtxCount, 0);
        }
      }
      io.MouseDown[0] = false;
    }
  }
  ImGui::DestroyContext();
}

}  // namespace
}  // namespace apprentice::gui

namespace apprentice::gui {
namespace {

// issue 20: at 1024 × 768 the Learn tab's combo read "Maximum entropy IRL (Ziebart et" — a label
// that does not fit drops its citation (kept whole in the tooltip), never cut mid-word
TEST(Views, LearnerLabelTooWideForTheComboDropsItsCitation) {
  NullBackend();
  ImGui::NewFrame();
  const std::string label = "Maximum entropy IRL (Ziebart et al. 2008)";
  const float whole = ImGui::CalcTextSize(label.c_str()).x;
  EXPECT_EQ(FittingLearnerLabel(label, whole + 1.0f), label);
  EXPECT_EQ(FittingLearnerLabel(label, whole * 0.7f), "Maximum entropy IRL");
  EXPECT_EQ(FittingLearnerLabel("Projection", 10.0f), "Projection");  // nothing to drop: ImGui clips
  ImGui::EndFrame();
  ImGui::DestroyContext();
}

}  // namespace
}  // namespace apprentice::gui

namespace apprentice::gui {
namespace {

namespace palette = engine::palette;

uint32_t Rgb(uint32_t c) { return c & 0x00ffffffu; }

// issue 20, "Colours and legends": one meaning per colour — the demonstrations amber in every task's
// scene and legend, what was learned blue, the imitation actors and Compare's runs by the same roles
TEST(Palette, OneMeaningPerColourAcrossTasksAndViews) {
  for (int k = 0; k < 6; ++k) EXPECT_NE(Rgb(palette::CompareColor(k)), Rgb(palette::kDemonstration)) << k;
  EXPECT_EQ(ActorColor(imitation::Actor::kExpert), palette::kDemonstration);
  EXPECT_EQ(ActorColor(imitation::Actor::kRobot), palette::kLearner);
  EXPECT_EQ(ActorColor(imitation::Actor::kPerson), palette::kPerson);
  const std::vector<uint32_t> demo = {Rgb(palette::kDemonstration), Rgb(palette::kDemonstrationReverse)};
  const std::vector<uint32_t> learned = {Rgb(palette::kLearner), Rgb(palette::kLearnerReverse)};
  auto in = [](const std::vector<uint32_t>& set, uint32_t c) { return std::find(set.begin(), set.end(), Rgb(c)) != set.end(); };
  int checked = 0;
  for (const tasks::TaskInfo& info : tasks::Tasks()) {
    SCOPED_TRACE(info.id);
    std::unique_ptr<tasks::Task> task = info.make();
    for (bool shown : {false, true})
      for (const tasks::LegendEntry& e : task->Legend(shown)) {
        const bool names_demo = e.label.find("demonstrat") != std::string::npos || e.label.find("teacher") != std::string::npos;
        const bool names_learned = e.label.find("learned") != std::string::npos;
        if (names_demo) {
          EXPECT_TRUE(in(demo, e.color)) << e.label;
          ++checked;
        } else if (names_learned) {
          EXPECT_TRUE(in(learned, e.color)) << e.label;
          ++checked;
        }
      }
  }
  EXPECT_GE(checked, 4);  // the highway's and the helicopter's legends name both at least
  // the gridworld's demonstrations: amber in its scene, never a hue a learned path uses
  Workspace ws;
  ASSERT_TRUE(Grid(ws).AddExpertDemo().ok());
  const engine::DrawList layer = Grid(ws).DynamicLayer();
  bool amber = false;
  for (const engine::Polyline& l : layer.polylines) {
    amber = amber || l.color == palette::kDemonstration;
    for (int k = 0; k < 6; ++k) EXPECT_NE(l.color, palette::CompareColor(k));
  }
  EXPECT_TRUE(amber);
}

}  // namespace
}  // namespace apprentice::gui
