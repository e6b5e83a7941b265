#pragma once
// Views are ImGui-only code over the workspace (STYLE.md §3): they never see GLFW or EGL. The side
// panel is a list of Views (one tab each); the learner panel (learner_view.cpp) is one more View that
// reads its learner's newest immutable snapshot through the workspace's Learning each frame and
// never blocks on it.

#include <functional>
#include <string>
#include <utility>

#include "gui/render/draw_list_renderer.h"
#include "gui/workspace.h"

namespace apprentice::gui {

/// UI preferences every view may read (theme, font scale, help).
struct UiSettings {
  bool dark = false;
  float font_scale = 1.0f;  ///< multiplies the 20 px base font (applied between frames)
  bool show_help = false;   ///< the keyboard-shortcut overlay
  bool present = false;     ///< Present mode (F5): no side panel, the scene beside the learning plots
  bool show_timings = true; ///< wall-clock timings in the panels (off in scripts: their screenshots repeat)
};

/// What a view gets each frame. UI thread only.
struct ViewContext {
  Workspace& ws;
  DrawListRenderer& renderer;
  UiSettings& settings;
  /// Reports an error to the user (status bar and a popup); views call it for failed actions.
  void (*report_error)(void* app, const std::string& text);
  void* app;
  /// Runs `action` at once when the active task has no unsaved work, else after the user confirmed
  /// discarding it (App::ConfirmDiscard; null: at once, as in tests without an App).
  void (*confirm_discard)(void* app, const std::string& what, std::function<void()> action) = nullptr;
  void Fail(const std::string& text) const { report_error(app, text); }
  /// See `confirm_discard`: `what` completes "Discard them and …?" ("open the preset P").
  void ConfirmDiscard(const std::string& what, std::function<void()> action) const {
    if (confirm_discard) confirm_discard(app, what, std::move(action));
    else action();
  }
};

/// One panel of the workbench. UI thread only.
class View {
 public:
  virtual ~View() = default;
  /// The tab label.
  virtual const char* Title() const = 0;
  /// The tab this view is, for `panel NAME` in scripts (nullopt: not a side-panel tab).
  virtual PanelTab Tab() const = 0;
  /// ImGui calls only.
  virtual void Show(ViewContext& ctx) = 0;
};

/// The Learn tab (gui/views/learner_view.cpp).
std::unique_ptr<View> MakeLearnerView();

/// Where the last frame put the scene's parts (report.json "layout", the headless layout tests),
/// each a ScreenRect (gui/render/camera.h); a part not shown has w = h = 0.
struct SceneGeometry {
  ScreenRect scene, world, caption, banner, legend;  ///< banner, legend: empty when not shown
  float font = 0.0f;  ///< the pixels of the scene's text (the UI's, or less in a small scene)
};

/// The scene: pan/zoom canvas, the task's drawing and overlays, tool input, legend.
class SceneView {
 public:
  /// Fills the current window's remaining content region.
  void Show(ViewContext& ctx);
  /// What the last Show cut off or covered in the scene (the caption wider than the scene, the
  /// legend over the world): headless layout checks (App::LayoutProblems).
  const std::vector<std::string>& problems() const { return problems_; }
  /// Where the last Show put the scene, the world box and the overlays.
  const SceneGeometry& geometry() const { return geometry_; }

 private:
  // the scene's rectangle, the pointer over it, after fitting the camera (on request) and panning
  struct Canvas {
    Vec2 pos, hi;  // the scene's corners on the screen
    bool hovered = false;
    Vec2 mouse_world;
  };
  Canvas BeginCanvas(ViewContext& ctx, Vec2 lo, Vec2 hi, float bottom_margin, bool left_pans, float top_extra);
  void ShowTask(ViewContext& ctx, Task& task);
  engine::DrawList scene_list_;  // the task's drawing this frame (kept: its buffers are reused)
  engine::DrawList imitation_list_;  // an imitation run's data set this frame
  std::vector<const engine::DrawList*> layers_;  // or its layers (Task::DrawLayers)
  std::vector<std::string> problems_;
  SceneGeometry geometry_;
  bool left_down_ = false;
  float fitted_font_ = 0.0f;  // the scene's text size at the last fit
  bool fitted_ = false;
  bool fitted_teach_ = false;  // fitted with room for Teach's banner
  float fitted_top_extra_ = 0.0f;
  float fitted_bottom_ = -1.0f;  // and for the note under the caption (Learning::SceneNote)
};

/// Shows a tooltip with `text` when the last item is hovered.
void Tooltip(const char* text);
/// A section heading in a side-panel tab: the text in the accent colour over a separator.
void Heading(const char* text);
/// `text` as it fits `width` pixels in the current font: whole, or cut at a UTF-8 character and
/// ended with "…".
std::string ShortenToWidth(const std::string& text, float width);

}  // namespace apprentice::gui
