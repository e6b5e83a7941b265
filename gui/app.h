#pragma once
// The workbench application: one Platform, one ImGui context, the workspace and its views, and
// the frame loop. The interactive loop and the script runner drive the same Frame(), so a
// headless script exercises exactly what a person sees. UI (main) thread only.

#include <array>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/result.h"
#include "gui/autosave.h"
#include "gui/desktop_chooser.h"
#include "gui/file_browser.h"
#include "gui/platform/platform.h"
#include "gui/render/draw_list_renderer.h"
#include "gui/views/present_view.h"
#include "gui/views/view.h"
#include "gui/workspace.h"

namespace apprentice::gui {

/// Input a script feeds the next frame instead of the platform's (positions in pixels of the
/// framebuffer's logical size). Keys are indices as in gui/platform/keys.h.
struct ScriptedInput {
  float mouse_x = -1e6f;
  float mouse_y = -1e6f;
  std::array<bool, 3> buttons{};  ///< left, right, middle
  float wheel = 0.0f;
  std::array<bool, 512> keys{};
  bool ctrl = false, shift = false, alt = false;
  std::string text;  ///< characters typed this frame
};

/// Frame-time bookkeeping (milliseconds of CPU+GPU work per frame, glFinish included headless).
struct FrameStats {
  std::vector<double> frame_ms;
  std::vector<double> ui_ms;      ///< of which building the UI (ImGui + draw lists, CPU)
  std::vector<double> render_ms;  ///< of which rendering the draw data and finishing (GPU/llvmpipe)
  double startup_ms = 0.0;      ///< process start (or App construction) to the end of frame 1
  int64_t frames = 0;
};

/// Where the last frame put the workbench's parts, in pixels (report.json "layout").
struct LayoutGeometry {
  ScreenRect window;        ///< the whole frame
  ScreenRect scene_pane;    ///< the scene's pane (with an imitation run's gauges under the scene)
  ScreenRect panel;         ///< the side panel (empty in Present mode)
  ScreenRect plots_column;  ///< Present mode's plot column (empty otherwise)
  std::vector<ScreenRect> plots;  ///< its plots, each clipped to what the column shows
  SceneGeometry scene;      ///< the scene, its world box, caption, banner and legend
  bool plots_under = false;  ///< Present mode in a window taller than wide: the plots under the scene
};

/// See the file comment.
class App {
 public:
  /// `platform` must outlive the App.
  explicit App(Platform& platform);
  ~App();
  App(const App&) = delete;
  App& operator=(const App&) = delete;

  /// Creates the ImGui context, loads the embedded font and the GL renderer backend.
  Status Init();
  /// Runs one frame. `input` (scripts) replaces the platform's mouse and keyboard state.
  /// Returns false once the user asked to quit (window closed and no unsaved work kept it open).
  bool Frame(const ScriptedInput* input = nullptr);
  /// The interactive loop; returns the exit code.
  int RunInteractive();

  Workspace& workspace() { return ws_; }
  UiSettings& settings() { return settings_; }
  Platform& platform() { return platform_; }
  const FrameStats& stats() const { return stats_; }
  /// Captures the next rendered frame into `*out` (the pointer must stay valid until it ran).
  void CaptureNextFrame(Image* out) { capture_ = out; }
  /// The last error shown to the user (also in the status bar).
  const std::string& last_error() const { return last_error_; }
  /// Shows an error popup and remembers it.
  void ReportError(const std::string& text);
  /// Runs `action` between frames (after EndFrame), at once or after the user confirmed discarding
  /// unsaved work, so a frame never switches worlds half-way.
  void ConfirmDiscard(const std::string& what, std::function<void()> action);
  /// Opens the file dialog `name` ("Open scenario", "Save scenario as", "Open demonstrations",
  /// "Save demonstrations as", "Export screenshot", "Export iteration records", "Save learning
  /// result") next frame: the desktop's chooser where there is one (an interactive window), else
  /// the workbench's own browser (app_files.cpp).
  void OpenFileDialog(const std::string& name) { pending_popup_ = name; }
  /// The workbench's own file browser (scripts drive it: `dialog …`).
  FileBrowser& file_browser() { return browser_; }
  /// What the "Unsaved changes" question waits to do ("open /path/x.json"), "" when it is not asked.
  std::string asking() const { return confirm_action_ ? confirm_what_ : std::string(); }
  /// The name of the open file dialog ("" when none is open).
  const std::string& file_dialog() const { return file_dialog_; }
  /// Opens the scenario at `path`, first checking it when there is unsaved work: a bad file shows
  /// its error and discards nothing; a good one asks before discarding (app_files.cpp).
  void OpenScenarioChecked(const std::string& path);
  /// True while a modal popup (error, confirm, file path) is open.
  bool ModalOpen() const { return !pending_popup_.empty() || popup_open_ || desktop_chooser_.Running(); }
  /// Turns autosave on (interactive runs): every visited task's unsaved work, every
  /// `interval_seconds` at most, into `dir` (gui/autosave.h); the autosaves left there by a crash
  /// are offered for recovery, one task after the other, from the next frame; damaged ones are
  /// moved aside and reported.
  void EnableAutosave(const std::string& dir, double interval_seconds);
  /// What a clean exit does: removes the autosave (when autosave is on).
  void CleanAutosave() {
    if (autosaver_) autosaver_->Clean();
  }
  /// Switches the workbench to task `id` (tasks/registry.h): its session, its side-panel tabs,
  /// its learners. Between frames only (menus defer it). Fails on an unknown id.
  Status SwitchTask(const std::string& id);
  /// Makes `session` the instance of its task and active (a recovered autosave), with its tabs.
  void AdoptTask(std::unique_ptr<tasks::Task> session);
  /// What the last frame's layout cut off or covered, one line each (ImGuiLayoutProblems and the
  /// scene's own): empty when everything fits. Headless tests check it at many window and text sizes.
  const std::vector<std::string>& LayoutProblems() const { return layout_problems_; }
  /// Where the last frame put the scene, the side panel or the plots (outside Fleet mode).
  const LayoutGeometry& Geometry() const { return geometry_; }
  /// Sets the reference time for `stats().startup_ms` (default: App construction).
  void SetStartTime(double steady_seconds) { start_seconds_ = steady_seconds; }

 private:
  void BuildUi();
  void ShowMenuBar();
  void ShowStatusBar();
  void ShowHelp();  // app_help.cpp
  void TogglePresent() {
    settings_.present = !settings_.present;
    ws_.RequestFit();  // the scene changed width
  }
  void ShowPopups();
  // app_files.cpp: the file dialogs
  bool BeginFileDialog(const std::string& name);  // false: not a file dialog
  void ShowFileDialogs();
  void PollDesktopChooser();
  Status FileChosen(const std::string& name, const std::string& path, bool* closes);
  Status CheckScenario(const std::string& path) const;
  void ShowRecoveryPopup();
  void HandleShortcuts();
  void HandleLearnKeys();
  void ApplySettings();
  void LoadFonts();
  /// Interactive loop: remembers when the person last moved, clicked, typed or resized.
  void NoteInput();
  /// Interactive loop: how long to wait for input before the next frame (0: draw at once).
  double IdleWait() const;

  Platform& platform_;
  Workspace ws_;
  UiSettings settings_;
  UiSettings applied_;
  bool imgui_ready_ = false;
  bool gl_ready_ = false;
  std::unique_ptr<DrawListRenderer> renderer_;
  SceneView scene_;
  engine::DrawList fleet_world_;  // Fleet mode's drawing of the task's world this frame
  PresentPlots present_plots_;  // Present mode's plot column
  std::vector<std::string> layout_problems_;
  std::string status_problem_;  ///< the status bar's text past the window's right edge, or ""

  LayoutGeometry geometry_;
  bool gauges_shown_ = false;  // an imitation run's gauges were under the scene last frame
  // the side panel's page shown (the tab open, or the list's choice when the tabs do not fit), and
  // whether the pages were a list last frame
  std::optional<PanelTab> shown_tab_;
  bool pages_listed_ = false;
  std::vector<std::unique_ptr<View>> panels_;
  FrameStats stats_;
  double start_seconds_ = 0.0;
  Image* capture_ = nullptr;
  std::string last_error_;
  // popups
  std::string pending_popup_;   // opened next frame: "error", "confirm", "open", "save", "open-demos", "save-demos"
  bool popup_open_ = false;
  std::string error_text_;
  std::string confirm_what_;
  std::function<void()> confirm_action_;
  FileBrowser browser_;
  std::string file_dialog_;       // the file dialog open (the browser's or the desktop's)
  DesktopChooser desktop_chooser_;
  bool scripted_ = false;         // the last frame's input came from a script: no desktop chooser
  std::string export_path_;  // "Export screenshot": written once the dialog is gone
  std::vector<std::function<void()>> deferred_;  // run after EndFrame: world switches, loads
  bool quit_requested_ = false;
  bool quit_confirmed_ = false;
  std::unique_ptr<Autosaver> autosaver_;
  float last_mouse_[2] = {-1.0f, -1.0f};
  float last_display_[2] = {0.0f, 0.0f};
  double last_input_seconds_ = 0.0;
  std::deque<Recovery> recoveries_;      // offered one after the other in the "Recover unsaved work" popup
  std::vector<std::string> recovered_;   // the tasks recovered so far (the status bar names them)
  std::string recovery_problems_;        // damaged autosaves moved aside at the start
};

}  // namespace apprentice::gui
