// The learning plots (gui/views/learning_plots.h) drawn for a real learning history: Abbeel & Ng's
// projection and max-margin methods on the 32 × 32 world of assets/gridworld/abbeel-ng-32.json
// with the expert's exact feature expectations. Rendered off-screen (EGL, the real OpenGL 3
// renderer, the embedded font) at a fixed size in both themes, PCA and two-feature modes, log and
// linear scale, and compared with tests/golden (tolerances: golden.h); plus semantic checks of the
// pixels (the plot colours are there) and of the null backend (hover tooltips, option widgets).

#include "gui/views/learning_plots.h"

#include <gtest/gtest.h>
#include <imgui.h>
#include <imgui_impl_opengl3.h>
#include <imgui_internal.h>

#include <cmath>
#include <filesystem>

#include "engine/learners/abbeel_ng.h"
#include "engine/learners/mwal.h"
#include "engine/learners/tabular_planner.h"
#include "engine/solvers.h"
#include "engine/visitation.h"
#include "golden.h"
#include "gui/embedded_font.h"
#include "gui/image_io.h"
#include "gui/platform/gl.h"
#include "gui/platform/platform.h"
#include "tasks/gridworld/gridworld.h"

namespace apprentice::gui {
namespace {

namespace fs = std::filesystem;
namespace gw = tasks::gridworld;

// the learner runs, computed once (about a second)
struct Runs {
  std::vector<std::string> feature_names;
  Eigen::VectorXd mu_expert;      // (1−γ) μ(π*), exact
  Eigen::VectorXd true_weights;
  RecordList projection, max_margin, mwal;  // MWAL's objective min_gap is signed
  RecordList without_mu_bar;  // max-margin's records with μ̄ removed, as MaxEnt's and MMP's look
};

RecordList Learn(learners::Planner& planner, const Eigen::VectorXd& mu_e, learners::AbbeelNgMethod method) {
  learners::AbbeelNgOptions o;
  o.method = method;
  o.epsilon = 1e-4;
  o.max_iterations = 14;
  o.seed = 5;
  auto learner = learners::AbbeelNgLearner::Create(planner, mu_e, o);
  EXPECT_TRUE(learner.ok());
  EXPECT_TRUE(learners::RunToCompletion(**learner, {}).ok());
  return (*learner)->History();
}

const Runs& TheRuns() {
  static const Runs runs = [] {
    Runs r;
    auto world = gw::LoadScenario(std::string(APPRENTICE_ASSETS_DIR) + "/gridworld/abbeel-ng-32.json");
    EXPECT_TRUE(world.ok()) << world.error().message;
    const engine::TabularMdp mdp = gw::BuildMdp(*world).value();
    r.feature_names = mdp.feature_names;
    r.true_weights = world->true_weights;
    engine::ValueIterationOptions vo;
    vo.tolerance = 1e-10;
    const auto expert = engine::SolveValueIteration(mdp, engine::LinearReward(mdp, r.true_weights), vo);
    r.mu_expert = engine::FeatureExpectations(mdp, expert.greedy).value() * (1.0 - mdp.gamma);
    learners::TabularPlanner planner(mdp);
    r.projection = Learn(planner, r.mu_expert, learners::AbbeelNgMethod::kProjection);
    r.max_margin = Learn(planner, r.mu_expert, learners::AbbeelNgMethod::kMaxMargin);
    learners::MwalOptions mo;
    mo.iterations = 14;
    auto mwal = learners::MwalLearner::Create(planner, r.mu_expert, mo);
    EXPECT_TRUE(mwal.ok());
    EXPECT_TRUE(learners::RunToCompletion(**mwal, {}).ok());
    r.mwal = (*mwal)->History();
    for (const auto& rec : r.max_margin) {
      auto copy = std::make_shared<learners::IterationRecord>(*rec);
      copy->mu_bar.resize(0);
      r.without_mu_bar.push_back(copy);
    }
    return r;
  }();
  return runs;
}

// the two features the expert visits most (the picture's most telling plane)
std::pair<int, int> TopFeatures(const Eigen::VectorXd& mu) {
  int a = 0, b = 1;
  for (int i = 0; i < mu.size(); ++i)
    if (mu[i] > mu[a]) a = i;
  if (b == a) b = 0;
  for (int i = 0; i < mu.size(); ++i)
    if (i != a && mu[i] > mu[b]) b = i;
  return {a, b};
}

// ImGui's style as the workbench sets it (gui/app.cpp ApplySettings), either theme
void ApplyTheme(bool dark) {
  ImGuiStyle style;
  if (dark)
    ImGui::StyleColorsDark(&style);
  else
    ImGui::StyleColorsLight(&style);
  style.WindowRounding = 0.0f;
  style.FrameRounding = 4.0f;
  style.FrameBorderSize = dark ? 0.0f : 1.0f;
  style.ItemSpacing = ImVec2(8, 6);
  style.FramePadding = ImVec2(8, 4);
  if (!dark) {
    style.Colors[ImGuiCol_WindowBg] = ImVec4(0.97f, 0.97f, 0.97f, 1.0f);
    style.Colors[ImGuiCol_Text] = ImVec4(0.05f, 0.05f, 0.05f, 1.0f);
  }
  ImGui::GetStyle() = style;
}

// the workbench's glyphs: Latin-1, Greek, punctuation, arrows, maths operators (gui/app.cpp)
const ImWchar kGlyphRanges[] = {0x0020, 0x00FF, 0x0370, 0x03FF, 0x2000, 0x206F, 0x2190, 0x21FF,
                                0x2200, 0x22FF, 0x2300, 0x23FF, 0x25A0, 0x25FF, 0};

void LoadFont() {
  ImFontConfig config;
  config.FontDataOwnedByAtlas = false;
  config.OversampleH = 2;
  ImGui::GetIO().Fonts->AddFontFromMemoryTTF(const_cast<unsigned char*>(kDejaVuSans), static_cast<int>(kDejaVuSansSize),
                                             20.0f, &config, kGlyphRanges);
}

struct Shot {
  std::string name;
  bool dark;
  FeatureSpaceOptions space;
  ConvergenceOptions convergence;
  int selected;  // record index; −1: all
  int width = 760;  // of the window (≤ kWidth); the screenshot is cropped to it
  bool mwal = false;  // records without μ̄ above (margin to the hull), MWAL beside projection below
};

constexpr int kWidth = 760, kHeight = 1040;

// both plots in one window: the feature space above, the convergence below
void DrawPlots(const Runs& runs, const Shot& shot, FeatureSpaceOptions& space, ConvergenceOptions& conv) {
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(static_cast<float>(shot.width), kHeight));
  ImGui::Begin("plots", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoSavedSettings);
  FeatureSpacePlot("space", runs.feature_names, runs.mu_expert, shot.mwal ? runs.without_mu_bar : runs.projection, shot.selected,
                   space, 560.0f);
  ImGui::Spacing();
  const std::vector<RunSeries> series = {
      {"projection", &runs.projection, runs.mu_expert, 0},
      shot.mwal ? RunSeries{"mwal", &runs.mwal, runs.mu_expert, 0} : RunSeries{"max-margin", &runs.max_margin, runs.mu_expert, 0}};
  ConvergencePlot("convergence", series, shot.selected, conv, 440.0f);
  ImGui::End();
}

class LearningPlots : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto p = MakeEglPlatform(HeadlessConfig{kWidth, kHeight, -1, 1.0f});
    ASSERT_TRUE(p.ok()) << p.error().message << " (no EGL context is a failure, not a skip)";
    platform_ = std::move(*p).release();
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.LogFilename = nullptr;
    platform_->InitImGui();
    LoadFont();
    ASSERT_TRUE(ImGui_ImplOpenGL3_Init("#version 330 core"));
  }
  static void TearDownTestSuite() {
    if (!platform_) return;
    ImGui_ImplOpenGL3_Shutdown();
    platform_->ShutdownImGui();
    ImGui::DestroyContext();
    delete platform_;
    platform_ = nullptr;
  }

  // renders a few frames (the last is captured) with the mouse outside the window
  Image Render(const Shot& shot) {
    ApplyTheme(shot.dark);
    FeatureSpaceOptions space = shot.space;
    ConvergenceOptions conv = shot.convergence;
    Image image;
    for (int frame = 0; frame < 3; ++frame) {
      EXPECT_TRUE(platform_->BeginFrame());
      ImGui::GetIO().MousePos = ImVec2(-1000, -1000);
      ImGui_ImplOpenGL3_NewFrame();
      ImGui::NewFrame();
      DrawPlots(TheRuns(), shot, space, conv);
      ImGui::Render();
      glViewport(0, 0, kWidth, kHeight);
      const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
      glClearColor(bg.x, bg.y, bg.z, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      if (frame == 2) {
        EXPECT_TRUE(platform_->ReadPixels(&image));
      }
      platform_->EndFrame();
    }
    return Crop(image, shot.width);
  }

  static Image Crop(const Image& image, int width) {
    if (width >= image.width) return image;
    Image out{width, image.height, std::vector<uint8_t>(static_cast<size_t>(width) * image.height * 4)};
    for (int y = 0; y < image.height; ++y)
      std::copy_n(image.rgba.data() + static_cast<size_t>(y) * image.width * 4, static_cast<size_t>(width) * 4,
                  out.rgba.data() + static_cast<size_t>(y) * width * 4);
    return out;
  }

  static Platform* platform_;
};

Platform* LearningPlots::platform_ = nullptr;

// pixels within 30 of an RGB colour
int CountColour(const Image& img, int r, int g, int b) {
  int n = 0;
  for (size_t i = 0; i + 3 < img.rgba.size(); i += 4)
    n += std::abs(img.rgba[i] - r) <= 30 && std::abs(img.rgba[i + 1] - g) <= 30 && std::abs(img.rgba[i + 2] - b) <= 30;
  return n;
}

TEST_F(LearningPlots, TheRunIsARealLearningHistory) {
  const Runs& runs = TheRuns();
  ASSERT_GE(runs.projection.size(), 8u);
  ASSERT_GE(runs.max_margin.size(), 8u);
  EXPECT_EQ(runs.mu_expert.size(), 64);
  // the margin falls and every record carries μ̄ (the trail) and, before it stops, μ_i
  EXPECT_LT(runs.projection.back()->objective, runs.projection[1]->objective);
  for (const auto& r : runs.projection) EXPECT_EQ(r->mu_bar.size(), 64);
}

TEST_F(LearningPlots, MatchTheirGoldens) {
  const Runs& runs = TheRuns();
  const auto [fx, fy] = TopFeatures(runs.mu_expert);
  const fs::path out = fs::path(APPRENTICE_TEST_OUT) / "learning_plots";
  fs::create_directories(out);
  const std::vector<Shot> shots = {
      // the whole run, PCA, log-scale convergence, light theme
      {"learning-plots-light-pca-log", false, FeatureSpaceOptions{true, fx, fy, true, true, true}, {true}, -1},
      // replayed to iteration 5, the expert's two most visited macro-cells, linear scale, dark theme
      {"learning-plots-dark-features-linear", true, FeatureSpaceOptions{false, fx, fy, true, true, true}, {false}, 5},
      // as narrow as the workbench's side panel: the option rows and legends wrap, nothing overlaps
      {"learning-plots-light-narrow", false, FeatureSpaceOptions{true, fx, fy, true, true, true}, {true}, 9, 440},
      // records without μ̄: the margin goes to the nearest point of the hull (Wolfe, 64-D); MWAL's
      // objective min_gap is negative, so the log scale clamps it and says so
      {"learning-plots-dark-mwal-log", true, FeatureSpaceOptions{true, fx, fy, true, true, true}, {true}, -1, 760, true},
  };
  for (const Shot& shot : shots) {
    SCOPED_TRACE(shot.name);
    const Image image = Render(shot);
    ASSERT_EQ(image.width, shot.width);
    const std::string path = (out / (shot.name + ".png")).string();
    ASSERT_TRUE(WritePng(path, image).ok());
    // semantic: the expert's star, the learner's dots, the hull and the trail are all drawn
    if (shot.dark) {
      EXPECT_GT(CountColour(image, 245, 185, 30), 40) << "star";
      EXPECT_GT(CountColour(image, 90, 180, 240), 100) << "dots";
      EXPECT_GT(CountColour(image, 245, 125, 50), 100) << "trail or the second run's curves";
    } else {
      EXPECT_GT(CountColour(image, 235, 160, 0), 40) << "star";
      EXPECT_GT(CountColour(image, 0, 100, 180), 100) << "dots";
      EXPECT_GT(CountColour(image, 210, 80, 0), 100) << "trail or the second run's curves";
    }
    testing::ExpectMatchesGolden(path, APPRENTICE_GOLDEN_DIR, shot.name);
  }
}

// the pointer over a dot or a curve shows a tooltip: sweep it over both plots (no GL needed until a
// tooltip shows; that frame is rendered and kept as hover-*.png for a look)
TEST_F(LearningPlots, HoveringShowsTooltips) {
  const Runs& runs = TheRuns();
  ApplyTheme(false);
  const fs::path out = fs::path(APPRENTICE_TEST_OUT) / "learning_plots";
  fs::create_directories(out);
  const Shot shot{"hover", false, FeatureSpaceOptions{true, 0, 1, true, true, true}, {true}, -1};
  int found_space = 0, found_convergence = 0;
  for (float y = 60.0f; y < kHeight - 40.0f; y += 9.0f)
    for (float x = 50.0f; x < kWidth - 20.0f; x += 9.0f) {
      const bool space = y < 560.0f;
      if ((space ? found_space : found_convergence) > 0 && std::fmod(x + y, 90.0f) > 9.0f) continue;
      FeatureSpaceOptions fo = shot.space;
      ConvergenceOptions co = shot.convergence;
      ASSERT_TRUE(platform_->BeginFrame());
      ImGui::GetIO().MousePos = ImVec2(x, y);
      ImGui_ImplOpenGL3_NewFrame();
      ImGui::NewFrame();
      DrawPlots(runs, shot, fo, co);
      ImGuiWindow* tip = ImGui::FindWindowByName("##Tooltip_00");
      const bool shown = tip && tip->Active;
      ImGui::Render();
      int& found = space ? found_space : found_convergence;
      if (shown && found++ == 0) {
        // a new tooltip is sized on its first frame and drawn from the second: one more frame
        platform_->EndFrame();
        ASSERT_TRUE(platform_->BeginFrame());
        ImGui::GetIO().MousePos = ImVec2(x, y);
        ImGui_ImplOpenGL3_NewFrame();
        ImGui::NewFrame();
        DrawPlots(runs, shot, fo, co);
        ImGui::Render();
        glViewport(0, 0, kWidth, kHeight);
        glClearColor(0.97f, 0.97f, 0.97f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        Image image;
        ASSERT_TRUE(platform_->ReadPixels(&image));
        ASSERT_TRUE(WritePng((out / (space ? "hover-space.png" : "hover-convergence.png")).string(), image).ok());
      }
      platform_->EndFrame();
    }
  EXPECT_GT(found_space, 0) << "no tooltip over any dot of the feature space";
  EXPECT_GT(found_convergence, 0) << "no tooltip over the convergence curves";
}

// degenerate inputs draw something sensible and never crash: no records, one record, one feature,
// no features, a selection past the end, a missing history, objectives that are all zero (log
// scale falls back to linear); the frame with one record is kept as edge-cases.png for a look
TEST_F(LearningPlots, DegenerateInputsDraw) {
  ApplyTheme(false);
  auto one = std::make_shared<learners::IterationRecord>();
  one->iteration = 0;
  one->objective_name = "grad_norm";
  one->objective = 0.0;
  one->mu = Eigen::Vector2d(0.25, 0.5);
  one->weights = Eigen::Vector2d(1, -1);
  const RecordList single = {one};
  const RecordList empty;
  const Eigen::Vector2d mu_e(0.5, 0.5);
  const fs::path out = fs::path(APPRENTICE_TEST_OUT) / "learning_plots";
  fs::create_directories(out);
  for (int frame = 0; frame < 6; ++frame) {
    ASSERT_TRUE(platform_->BeginFrame());
    ImGui::GetIO().MousePos = ImVec2(200.0f + frame * 40.0f, 200.0f + frame * 30.0f);
    ImGui_ImplOpenGL3_NewFrame();
    ImGui::NewFrame();
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(kWidth, kHeight));
    ImGui::Begin("edge", nullptr, ImGuiWindowFlags_NoDecoration);
    FeatureSpaceOptions fo;
    fo.pca = frame % 2 == 1;
    fo.feature_x = 7;  // out of range: clamped
    ConvergenceOptions co;  // log scale, but nothing positive: linear
    const std::vector<RunSeries> zero = {{"grad_norm_run", &single, mu_e, 0}, {"missing", nullptr, mu_e, 0}};
    switch (frame) {
      case 0:
      case 1:
        FeatureSpacePlot("a", {"f:a", "f:b"}, mu_e, single, 5, fo, 420.0f);
        ConvergencePlot("b", zero, 0, co, 380.0f);
        break;
      case 2:
        FeatureSpacePlot("a", {"x"}, Eigen::VectorXd::Constant(1, 0.3), empty, -1, fo, 420.0f);
        ConvergencePlot("b", {}, -1, co, 380.0f);
        break;
      default:
        FeatureSpacePlot("a", {}, Eigen::VectorXd(), empty, -1, fo, 420.0f);
        ConvergencePlot("b", {{"empty", &empty, mu_e, 0}}, 3, co, 380.0f);
        break;
    }
    if (frame < 2) {
      EXPECT_EQ(fo.feature_x, 1) << "clamped to the last of 2 features";
    }
    ImGui::End();
    ImGui::Render();
    if (frame == 1 || frame == 2) {
      glViewport(0, 0, kWidth, kHeight);
      glClearColor(0.97f, 0.97f, 0.97f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      Image image;
      ASSERT_TRUE(platform_->ReadPixels(&image));
      ASSERT_TRUE(WritePng((out / ("edge-cases-" + std::to_string(frame) + ".png")).string(), image).ok());
    }
    platform_->EndFrame();
  }
}

}  // namespace
}  // namespace apprentice::gui
