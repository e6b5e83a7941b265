// The workbench's App (app.h): the frame, the menu bar, popups, the status bar and the global
// shortcuts. About 600 lines, kept in one file because the menus, popups and shortcuts all act on
// the same App state (pending popups, deferred actions); the next split is the menu bar into its
// own file. Autosave's start-up scan and its recovery question are in app_recovery.cpp.

#include "gui/app.h"

#include <imgui.h>
#include <imgui_impl_opengl3.h>
#include <imgui_internal.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <utility>

#include "gui/embedded_font.h"
#include "gui/image_io.h"
#include "gui/layout_check.h"
#include "gui/platform/gl.h"
#include "gui/platform/keys.h"
#include "gui/task_views.h"
#include "gui/views/fleet_views.h"
#include "gui/views/imitation_views.h"
#include "tasks/registry.h"

namespace apprentice::gui {

namespace {

constexpr float kBaseFontPixels = 20.0f;

double NowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Latin-1, combining marks (the bar of μ̄), Greek (γ, φ, μ), punctuation (·, …), sub- and
// superscripts (‖·‖₂), arrows, maths operators, ⌫
const ImWchar kGlyphRanges[] = {0x0020, 0x00FF, 0x0300, 0x036F, 0x0370, 0x03FF, 0x2000, 0x206F, 0x2070, 0x209F,
                                0x2190, 0x21FF, 0x2200, 0x22FF, 0x2300, 0x23FF, 0x25A0, 0x25FF, 0};

void ReportErrorThunk(void* app, const std::string& text) { static_cast<App*>(app)->ReportError(text); }
void ConfirmThunk(void* app, const std::string& what, std::function<void()> action) {
  static_cast<App*>(app)->ConfirmDiscard(what, std::move(action));
}

bool Pressed(int key, bool repeat = false) { return ImGui::IsKeyPressed(key, repeat); }

}  // namespace

App::App(Platform& platform) : platform_(platform), panels_(TaskViews(tasks::Tasks().front().id)) { start_seconds_ = NowSeconds(); }

App::~App() {
  renderer_.reset();
  if (gl_ready_) ImGui_ImplOpenGL3_Shutdown();
  if (imgui_ready_) {
    platform_.ShutdownImGui();
    ImGui::DestroyContext();
  }
}

void App::LoadFonts() {
  ImGuiIO& io = ImGui::GetIO();
  io.Fonts->Clear();
  ImFontConfig config;
  config.FontDataOwnedByAtlas = false;  // the bytes are static
  config.OversampleH = 2;
  const float pixels = std::round(kBaseFontPixels * platform_.ContentScale() * settings_.font_scale);
  io.Fonts->AddFontFromMemoryTTF(const_cast<unsigned char*>(kDejaVuSans), static_cast<int>(kDejaVuSansSize), pixels,
                                 &config, kGlyphRanges);
  // Fonts[1]: 1.3× for the scene's Teach banner (read from the back of a lecture hall), rasterised
  // at its size rather than scaled up
  io.Fonts->AddFontFromMemoryTTF(const_cast<unsigned char*>(kDejaVuSans), static_cast<int>(kDejaVuSansSize),
                                 std::round(pixels * 1.3f), &config, kGlyphRanges);
}

Status App::Init() {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  imgui_ready_ = true;
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // layouts are computed, so runs are reproducible
  io.LogFilename = nullptr;
  platform_.InitImGui();
  LoadFonts();
  if (!ImGui_ImplOpenGL3_Init("#version 330 core")) return Error{"the OpenGL 3 renderer did not start (is libGL.so.1 installed?)"};
  gl_ready_ = true;
  renderer_ = std::make_unique<DrawListRenderer>();
  applied_ = settings_;
  applied_.dark = !settings_.dark;  // force the first ApplySettings
  ApplySettings();
  return Status::Ok();
}

void App::ApplySettings() {
  const bool fonts = settings_.font_scale != applied_.font_scale;
  if (!fonts && settings_.dark == applied_.dark) return;
  settings_.font_scale = std::clamp(settings_.font_scale, 0.5f, 3.0f);
  ImGuiStyle style;
  if (settings_.dark)
    ImGui::StyleColorsDark(&style);
  else
    ImGui::StyleColorsLight(&style);
  style.WindowRounding = 0.0f;
  style.FrameRounding = 4.0f;
  style.FrameBorderSize = settings_.dark ? 0.0f : 1.0f;
  style.ItemSpacing = ImVec2(8, 6);
  style.FramePadding = ImVec2(8, 4);
  style.ScrollbarSize = 16.0f;
  style.GrabMinSize = 14.0f;
  if (!settings_.dark) {
    style.Colors[ImGuiCol_WindowBg] = ImVec4(0.97f, 0.97f, 0.97f, 1.0f);
    style.Colors[ImGuiCol_ChildBg] = ImVec4(0.97f, 0.97f, 0.97f, 1.0f);
    style.Colors[ImGuiCol_Text] = ImVec4(0.05f, 0.05f, 0.05f, 1.0f);
  }
  style.ScaleAllSizes(platform_.ContentScale() * settings_.font_scale);
  ImGui::GetStyle() = style;
  if (fonts && gl_ready_) {
    ImGui_ImplOpenGL3_DestroyFontsTexture();
    LoadFonts();
    ImGui_ImplOpenGL3_CreateFontsTexture();
  }
  if (fonts) ws_.RequestFit();  // the caption, the legend and the banner changed size: the world refits
  applied_ = settings_;
}

void App::ReportError(const std::string& text) {
  last_error_ = text;
  ws_.Say(text, true);
  error_text_ = text;
  pending_popup_ = "Error";
}

void App::ConfirmDiscard(const std::string& what, std::function<void()> action) {
  // quitting drops every task's document, the others only the active one's
  if (what == "quit" ? !ws_.AnythingUnsaved() : !ws_.Dirty()) {
    deferred_.push_back(std::move(action));
    return;
  }
  confirm_what_ = what;
  confirm_action_ = std::move(action);
  pending_popup_ = "Unsaved changes";
}

bool App::Frame(const ScriptedInput* input) {
  const double t0 = NowSeconds();
  ApplySettings();
  const bool keep_open = platform_.BeginFrame();
  if (!keep_open) {
    if (quit_confirmed_ || !ws_.AnythingUnsaved()) return false;
    platform_.CancelQuit();
    if (!quit_requested_) {
      quit_requested_ = true;
      ConfirmDiscard("quit", [this] { quit_confirmed_ = true; });
    }
  }
  ImGuiIO& io = ImGui::GetIO();
  scripted_ = input != nullptr;
  if (!input) NoteInput();
  if (input) {
    io.MousePos = ImVec2(input->mouse_x, input->mouse_y);
    for (int b = 0; b < 3; ++b) io.MouseDown[b] = input->buttons[b];
    io.MouseDown[3] = io.MouseDown[4] = false;
    io.MouseWheel = input->wheel;
    for (size_t k = 0; k < input->keys.size(); ++k) io.KeysDown[k] = input->keys[k];
    io.KeyCtrl = input->ctrl || input->keys[keys::kLeftControl] || input->keys[keys::kRightControl];
    io.KeyShift = input->shift || input->keys[keys::kLeftShift] || input->keys[keys::kRightShift];
    io.KeyAlt = input->alt || input->keys[keys::kLeftAlt];
    io.KeySuper = false;
    if (!input->text.empty()) io.AddInputCharactersUTF8(input->text.c_str());
  }
  ImGui_ImplOpenGL3_NewFrame();
  ImGui::NewFrame();
  ws_.Tick(io.DeltaTime);
  ws_.Update();
  renderer_->BeginFrame();
  BuildUi();
  ImGui::Render();
  layout_problems_ = ImGuiLayoutProblems();
  layout_problems_.insert(layout_problems_.end(), scene_.problems().begin(), scene_.problems().end());
  if (!status_problem_.empty()) layout_problems_.push_back(status_problem_);
  const double t_ui = NowSeconds();
  const Int2 fb = platform_.FramebufferSize();
  glViewport(0, 0, fb.x, fb.y);
  const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
  glClearColor(bg.x, bg.y, bg.z, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  if (capture_) {
    if (!platform_.ReadPixels(capture_)) last_error_ = "reading the frame back failed";
    capture_ = nullptr;
  }
  if (!export_path_.empty() && !ModalOpen()) {
    Image image;
    const std::string path = std::exchange(export_path_, std::string());
    if (!platform_.ReadPixels(&image)) {
      ReportError("reading the frame back failed");
    } else if (Status s = WritePng(path, image); !s) {
      ReportError(s.error().message);
    } else {
      ws_.Say("exported " + path);
    }
  }
  platform_.EndFrame();
  const double t_render = NowSeconds();
  for (const std::string& path : platform_.TakeDroppedFiles()) {
    if (path.find(".demos") != std::string::npos) {
      ConfirmDiscard("open " + path, [this, path] {
        if (Status r = ws_.OpenDemonstrations(path); !r) ReportError(r.error().message);
      });
    } else {
      OpenScenarioChecked(path);
    }
  }
  PollDesktopChooser();
  for (auto& action : std::exchange(deferred_, {})) action();
  if (autosaver_ && recoveries_.empty()) {  // every visited task's work, once the recovery questions are answered
    if (Status s = autosaver_->Tick(ws_, NowSeconds()); !s) ws_.Say(s.error().message, true);
  }
  const double t1 = NowSeconds();
  stats_.frame_ms.push_back((t1 - t0) * 1000.0);
  stats_.ui_ms.push_back((t_ui - t0) * 1000.0);
  stats_.render_ms.push_back((t_render - t_ui) * 1000.0);
  if (stats_.frames == 0) stats_.startup_ms = (t1 - start_seconds_) * 1000.0;
  ++stats_.frames;
  if (quit_confirmed_) return false;
  return true;
}

void App::NoteInput() {
  const ImGuiIO& io = ImGui::GetIO();
  bool any = io.MousePos.x != last_mouse_[0] || io.MousePos.y != last_mouse_[1] || io.MouseWheel != 0.0f ||
             io.MouseWheelH != 0.0f || !io.InputQueueCharacters.empty() || io.DisplaySize.x != last_display_[0] ||
             io.DisplaySize.y != last_display_[1];
  for (bool down : io.MouseDown) any = any || down;
  for (bool down : io.KeysDown) any = any || down;
  last_mouse_[0] = io.MousePos.x, last_mouse_[1] = io.MousePos.y;
  last_display_[0] = io.DisplaySize.x, last_display_[1] = io.DisplaySize.y;
  if (any) last_input_seconds_ = NowSeconds();
}

double App::IdleWait() const {
  // Redraw on demand (issue: learning in the workbench at batch speed): with llvmpipe every frame
  // costs CPU the learner thread needs, so the window draws every frame only while the person acts
  // (and half a second after: ImGui's hover and popup states settle) or something moves, a few
  // times a second for a learner's snapshots, and twice a second when idle. Any input ends a wait.
  if (NowSeconds() - last_input_seconds_ < 0.5 || !pending_popup_.empty() || !deferred_.empty()) return 0.0;
  switch (ws_.FramePace()) {
    case Workspace::Pace::kEveryFrame:
      return 0.0;
    case Workspace::Pace::kWhileLearning:
      return 0.1;
    case Workspace::Pace::kIdle:
      break;
  }
  return 0.5;
}

int App::RunInteractive() {
  while (Frame(nullptr)) {
    std::string title = "Apprentice — " + ws_.DocumentName() + (ws_.Dirty() ? " •" : "");
    static std::string last_title;
    if (title != last_title) platform_.SetTitle(title), last_title = title;
    if (const double wait = IdleWait(); wait > 0.0) platform_.WaitEvents(wait);
  }
  if (autosaver_) autosaver_->Clean();  // a clean exit: the work was saved or deliberately discarded
  return 0;
}

void App::BuildUi() {
  ShowMenuBar();
  ImGuiIO& io = ImGui::GetIO();
  const float menu_h = ImGui::GetFrameHeight();
  ImGui::SetNextWindowPos(ImVec2(0, menu_h));
  ImGui::SetNextWindowSize(ImVec2(io.DisplaySize.x, io.DisplaySize.y - menu_h));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(6, 6));
  ImGui::Begin("##host", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoScrollbar |
                   ImGuiWindowFlags_NoBackground);  // glClear paints the same colour: one full-screen fill less
  ImGui::PopStyleVar();
  ViewContext ctx{ws_, *renderer_, settings_, &ReportErrorThunk, this, &ConfirmThunk};
  if (ws_.fleet().active() || ws_.fleet().showing_comparison()) {  // Fleet mode replaces the scene and the side panel (docs/fleet.md)
    if (ws_.fleet().showing_comparison())
      ShowFleetComparison(ctx, ws_.fleet());
    else
      ShowFleetMode(ctx, ws_.fleet(), &fleet_world_);
    ImGui::End();
    HandleShortcuts();
    ShowHelp();
    ShowPopups();
    return;
  }
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float status_h = ImGui::GetFrameHeightWithSpacing();
  const float ui_scale = platform_.ContentScale() * settings_.font_scale;
  const float spacing = ImGui::GetStyle().ItemSpacing.x;
  const float W = io.DisplaySize.x;
  // the side panel: as wide as its tabs' labels (no tab truncated) and a third of the window where
  // it can, but at most 45 % of it: large text on a small screen leaves the scene the larger share,
  // the tabs become a list of the pages (labels whole) and the panel's text wraps and scrolls.
  // Present mode (present_view.h): the plots take the panel's place, 36-42 % of the window beside
  // the scene, or under it in a window taller than wide; the scene keeps at least 58 %.
  float tabs_w = ImGui::GetStyle().WindowPadding.x * 2.0f + ImGui::GetStyle().ScrollbarSize + 8.0f;
  for (const auto& view : panels_)
    tabs_w += ImGui::CalcTextSize(view->Title()).x + ImGui::GetStyle().FramePadding.x * 2.0f + ImGui::GetStyle().ItemInnerSpacing.x;
  const bool plots_under = settings_.present && avail.y - status_h > avail.x;
  const float panel_w = !settings_.present ? std::round(std::min(std::max(std::clamp(W * 0.34f, 340.0f * ui_scale, 620.0f * ui_scale), tabs_w), W * 0.45f))
                        : plots_under      ? avail.x
                                           : std::round(std::min(W * 0.42f, std::max(W * 0.36f, 420.0f * ui_scale)));
  const float pane_h = avail.y - status_h;
  const ImVec2 scene_size = plots_under ? ImVec2(avail.x, std::round(pane_h * 0.58f))
                                        : ImVec2(avail.x - panel_w - spacing, pane_h);
  const ImVec2 side_size = plots_under ? ImVec2(avail.x, pane_h - scene_size.y - ImGui::GetStyle().ItemSpacing.y)
                                       : ImVec2(panel_w, pane_h);
  const bool tabs_scroll = tabs_w > panel_w;
  const auto this_window = [] {
    const ImVec2 p = ImGui::GetWindowPos(), z = ImGui::GetWindowSize();
    return ScreenRect{p.x, p.y, z.x, z.y};
  };
  geometry_ = {};
  geometry_.window = {0.0f, 0.0f, io.DisplaySize.x, io.DisplaySize.y};
  geometry_.plots_under = plots_under;
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::BeginChild("scene", scene_size, true,
                    ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse | ImGuiWindowFlags_NoMove |
                        ImGuiWindowFlags_NoBackground);  // the scene paints its own background
  ImGui::PopStyleVar();
  geometry_.scene_pane = this_window();
  // an imitation run: its gauges under the scene, as wide as it (the side panel is too narrow)
  const auto live = ws_.learning().stale() ? nullptr : LiveOf(ws_.learning().run());
  if (static_cast<bool>(live) != gauges_shown_) ws_.RequestFit(), gauges_shown_ = static_cast<bool>(live);  // the scene resized
  if (live) {
    const float gauges_h = std::round(std::max(ImGui::GetFontSize() * 12.0f, ImGui::GetContentRegionAvail().y * 0.37f));
    ImGui::BeginChild("scene-world", ImVec2(0, ImGui::GetContentRegionAvail().y - gauges_h), false,
                      ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse | ImGuiWindowFlags_NoMove |
                          ImGuiWindowFlags_NoBackground);
    scene_.Show(ctx);
    ImGui::EndChild();
    ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8, 6));
    ImGui::BeginChild("gauges", ImVec2(0, 0), false, ImGuiWindowFlags_AlwaysUseWindowPadding | ImGuiWindowFlags_NoScrollbar);
    ImitationGauges("gauges", *live, ImGui::GetContentRegionAvail().x, ImGui::GetContentRegionAvail().y);
    ImGui::EndChild();
    ImGui::PopStyleVar();
  } else {
    scene_.Show(ctx);
  }
  geometry_.scene = scene_.geometry();
  ImGui::EndChild();
  if (!plots_under) ImGui::SameLine();
  if (settings_.present) {
    // (it scrolls only where the plots' least heights do not fit: 2× text on a small screen)
    ImGui::BeginChild("present", side_size, true);
    geometry_.plots_column = this_window();
    present_plots_.Show(ctx);
    geometry_.plots = present_plots_.plot_rects();
    ImGui::EndChild();
    ShowStatusBar();
    ImGui::End();
    HandleShortcuts();
    ShowHelp();
    ShowPopups();
    return;
  }
  ImGui::BeginChild("panel", side_size, true);
  geometry_.panel = this_window();
  const bool asked = ws_.TakeForcePanel();             // a script or a command chose a page
  const bool switched = tabs_scroll != pages_listed_;  // tabs <-> list: the page shown stays
  pages_listed_ = tabs_scroll;
  if (asked || !shown_tab_) shown_tab_ = ws_.panel();
  if (tabs_scroll) {
    // the tabs do not fit (large text in a narrow panel): a list of the panel's pages instead, whose
    // closed form names the page shown in full (ImGui's scrolled tab strip could leave the shown
    // tab out of view, with the scroll arrows over it)
    View* shown = panels_.front().get();
    for (auto& view : panels_)
      if (view->Tab() == *shown_tab_) shown = view.get();
    ImGui::SetNextItemWidth(-1);
    if (ImGui::BeginCombo("##panel-page", shown->Title())) {
      for (auto& view : panels_)
        if (ImGui::Selectable(view->Title(), view.get() == shown)) shown_tab_ = view->Tab(), shown = view.get();
      ImGui::EndCombo();
    }
    ImGui::Separator();
    ImGui::PushTextWrapPos(0.0f);
    shown->Show(ctx);
    ImGui::PopTextWrapPos();
  } else if (ImGui::BeginTabBar("tabs")) {
    const PanelTab wanted = *shown_tab_;  // (shown_tab_ follows the open tab below)
    for (auto& view : panels_) {
      const ImGuiTabItemFlags flags = (asked || switched) && view->Tab() == wanted ? ImGuiTabItemFlags_SetSelected : 0;
      if (ImGui::BeginTabItem(view->Title(), nullptr, flags)) {
        shown_tab_ = view->Tab();
        // every line of text wraps at the panel's edge (a cut-off sentence cannot be read, and
        // larger text or a narrower window would cut more)
        ImGui::PushTextWrapPos(0.0f);
        view->Show(ctx);
        ImGui::PopTextWrapPos();
        ImGui::EndTabItem();
      }
    }
    ImGui::EndTabBar();
  }
  ImGui::EndChild();
  ShowStatusBar();
  ImGui::End();
  HandleShortcuts();
  ShowHelp();
  ShowPopups();
}

void App::ShowMenuBar() {
  // Escape closes an open menu (ImGui's keyboard navigation, which would, is off); a modal
  // dialog handles its own Escape
  const ImGuiPopupFlags any = ImGuiPopupFlags_AnyPopupId | ImGuiPopupFlags_AnyPopupLevel;
  if (ImGui::IsPopupOpen("", any) && !ImGui::GetTopMostPopupModal() && ImGui::IsKeyPressed(keys::kEscape))
    ImGui::ClosePopupsExceptModals();
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::BeginMenu("New from preset")) {
      for (const Preset& p : ws_.TaskPresets()) {
        if (ImGui::MenuItem(p.label.c_str())) {
          const std::string id = p.id;
          ConfirmDiscard("open the preset " + id, [this, id] {
            if (Status s = ws_.OpenPreset(id); !s) ReportError(s.error().message);
          });
        }
      }
      ImGui::EndMenu();
    }
    if (ImGui::MenuItem("Open scenario…", "Ctrl+O")) pending_popup_ = "Open scenario";
    if (ImGui::BeginMenu("Open recent", !ws_.recent().empty())) {
      for (const std::string& path : ws_.recent()) {
        if (ImGui::MenuItem(path.c_str())) OpenScenarioChecked(path);
      }
      ImGui::EndMenu();
    }
    if (ImGui::MenuItem("Save scenario", "Ctrl+S")) {
      if (ws_.path().empty()) {
        pending_popup_ = "Save scenario as";
      } else if (Status s = ws_.SaveScenario(ws_.path()); !s) {
        ReportError(s.error().message);
      }
    }
    if (ImGui::MenuItem("Save scenario as…")) pending_popup_ = "Save scenario as";
    ImGui::Separator();
    if (ImGui::MenuItem("Open demonstrations…")) pending_popup_ = "Open demonstrations";
    if (ImGui::MenuItem("Save demonstrations as…")) pending_popup_ = "Save demonstrations as";
    ImGui::Separator();
    if (ImGui::MenuItem("Export screenshot…")) pending_popup_ = "Export screenshot";
    ImGui::Separator();
    const bool has_records = !ws_.learning().records().empty();
    if (ImGui::MenuItem("Export iteration records (CSV)…", nullptr, false, has_records)) pending_popup_ = "Export iteration records";
    if (ImGui::MenuItem("Save learning result…", nullptr, false, has_records)) pending_popup_ = "Save learning result";
    if (!platform_.Headless()) {
      ImGui::Separator();
      if (ImGui::MenuItem("Quit")) ConfirmDiscard("quit", [this] { quit_confirmed_ = true; });
    }
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    const std::string undo = "Undo " + ws_.UndoLabel();
    const std::string redo = "Redo " + ws_.RedoLabel();
    if (ImGui::MenuItem(undo.c_str(), "Ctrl+Z", false, ws_.CanUndo())) ws_.Undo();
    if (ImGui::MenuItem(redo.c_str(), "Ctrl+Y", false, ws_.CanRedo())) ws_.Redo();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    Overlays& o = ws_.overlays();
    if (TaskViewMenu items = FindTaskViewMenu(ws_.TaskId())) {
      ViewContext ctx{ws_, *renderer_, settings_, &ReportErrorThunk, this, &ConfirmThunk};
      items(ctx, ws_.active());
    }
    ImGui::MenuItem("Learned path at the timeline's iteration", nullptr, &o.learned_path);
    ImGui::Separator();
    if (ImGui::MenuItem("Fit world", "0")) ws_.RequestFit();
    FleetModeMenuItems(ViewContext{ws_, *renderer_, settings_, &ReportErrorThunk, this});
    if (ImGui::MenuItem("Dark theme", nullptr, settings_.dark)) settings_.dark = !settings_.dark;
    if (ImGui::MenuItem("Larger text", "Ctrl+=")) settings_.font_scale = std::min(2.0f, settings_.font_scale + 0.25f);
    if (ImGui::MenuItem("Smaller text", "Ctrl+-")) settings_.font_scale = std::max(0.75f, settings_.font_scale - 0.25f);
    if (ImGui::MenuItem("Normal text size", "Ctrl+0")) settings_.font_scale = 1.0f;
    ImGui::Separator();
    if (ImGui::MenuItem("Present mode", "F5", settings_.present)) TogglePresent();
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Task")) {
    for (const tasks::TaskInfo& t : tasks::Tasks()) {
      if (ImGui::MenuItem(t.label.c_str(), nullptr, t.id == ws_.TaskId())) {
        const std::string id = t.id;
        // every task visited stays as it was left, unsaved changes included (quit asks)
        deferred_.push_back([this, id] {
          if (Status s = SwitchTask(id); !s) ReportError(s.error().message);
        });
      }
    }
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    ImGui::MenuItem("Keyboard shortcuts", "F1", &settings_.show_help);
    ImGui::EndMenu();
  }
  ImGui::EndMainMenuBar();
}

void App::ShowStatusBar() {
  std::string left = ws_.active().StatusText();
  if (ws_.Dirty()) left += "  ·  unsaved";
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted(left.c_str());
  // the main window has a menu bar, which ImGuiLayoutProblems leaves out: the bar checks itself
  status_problem_.clear();
  const auto check_fits = [this] {
    const float past = ImGui::GetItemRectMax().x - ImGui::GetWindowPos().x - ImGui::GetWindowWidth();
    if (past > 1.5f) status_problem_ = "status bar text cut off on the right by " + std::to_string(static_cast<int>(past)) + " px";
  };
  check_fits();
  const Message& m = ws_.message();
  if (!m.text.empty()) {
    ImGui::SameLine(0, 30);
    // a message longer than the bar ends in "…" (the whole of it in the tooltip) instead of being
    // cut at the window's edge: at 1024 × 768 a crossing's verdict did not fit
    const std::string shown = ShortenToWidth(m.text, ImGui::GetContentRegionAvail().x);
    if (m.error)
      ImGui::TextColored(ImVec4(0.8f, 0.05f, 0.05f, 1.0f), "%s", shown.c_str());
    else
      ImGui::TextUnformatted(shown.c_str());
    check_fits();
    if (shown != m.text && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", m.text.c_str());
  }
}

void App::HandleShortcuts() {
  ImGuiIO& io = ImGui::GetIO();
  if (io.WantTextInput || ModalOpen()) return;
  if (io.KeyCtrl) {
    if (Pressed('Z', true)) io.KeyShift ? (void)ws_.Redo() : (void)ws_.Undo();
    if (Pressed('Y', true)) ws_.Redo();
    if (Pressed('O')) pending_popup_ = "Open scenario";
    if (Pressed('S')) {
      if (ws_.path().empty())
        pending_popup_ = "Save scenario as";
      else if (Status s = ws_.SaveScenario(ws_.path()); !s)
        ReportError(s.error().message);
    }
    if (Pressed('=')) settings_.font_scale = std::min(2.0f, settings_.font_scale + 0.25f);
    if (Pressed('-')) settings_.font_scale = std::max(0.75f, settings_.font_scale - 0.25f);
    if (Pressed('0')) settings_.font_scale = 1.0f;
    return;
  }
  if (Pressed(keys::kF1 + 4)) TogglePresent();  // F5, as slide shows do
  // the task takes every other key through the scene (SceneView, Task::Keys); these stay the workbench's
  if (Pressed('0')) ws_.RequestFit();
  if (Pressed(keys::kF1)) settings_.show_help = !settings_.show_help;
  if (Pressed(keys::kEscape) && settings_.show_help) settings_.show_help = false;
  HandleLearnKeys();
}

void App::HandleLearnKeys() {
  // the learner: L runs or pauses (in Teach mode: the next step), K steps one iteration
  if (Pressed('L')) {
    const bool running = ws_.learning().state() == learners::RunnerState::kRunning;
    if (running) {
      ws_.learning().Pause();
    } else if (Status s = ws_.LearnRun(); !s) {
      ReportError(s.error().message);
    }
  }
  if (Pressed('K')) {
    if (Status s = ws_.LearnStep(); !s) ReportError(s.error().message);
  }
}

void App::AdoptTask(std::unique_ptr<tasks::Task> session) {
  const std::string id = session->Id();
  const bool same = id == ws_.TaskId();
  ws_.SetTask(std::move(session));
  if (same) return;
  panels_ = TaskViews(id);
  if (!panels_.empty()) ws_.SetPanel(panels_.front()->Tab());
}

Status App::SwitchTask(const std::string& id) {
  const tasks::TaskInfo* info = tasks::FindTask(id);
  if (!info) return Error{"unknown task \"" + id + "\" (" + tasks::TaskIds() + ")"};
  if (id == ws_.TaskId()) return Status::Ok();
  if (Status s = ws_.SwitchTask(id); !s) return s;
  panels_ = TaskViews(id);
  if (!panels_.empty()) ws_.SetPanel(panels_.front()->Tab());
  return Status::Ok();
}

void App::ShowPopups() {
  if (!pending_popup_.empty()) {
    if (BeginFileDialog(pending_popup_)) pending_popup_.clear();  // the desktop's chooser took it
  }
  if (!pending_popup_.empty()) {
    ImGui::OpenPopup(pending_popup_.c_str());
    pending_popup_.clear();
  }
  popup_open_ = false;
  const ImVec2 center(ImGui::GetIO().DisplaySize.x * 0.5f, ImGui::GetIO().DisplaySize.y * 0.5f);
  const float width = std::min(ImGui::GetIO().DisplaySize.x * 0.8f, ImGui::GetFontSize() * 34);
  auto centered = [&] {
    ImGui::SetNextWindowPos(center, ImGuiCond_Always, ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowSize(ImVec2(width, 0));
  };
  centered();
  if (ImGui::BeginPopupModal("Error", nullptr, ImGuiWindowFlags_NoSavedSettings)) {
    popup_open_ = true;
    ImGui::TextWrapped("%s", error_text_.c_str());
    if (ImGui::Button("OK", ImVec2(120, 0)) || ImGui::IsKeyPressed(keys::kEnter)) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  centered();
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_NoSavedSettings)) {
    popup_open_ = true;
    ImGui::TextWrapped("\"%s\" has unsaved changes. Discard them and %s?", ws_.DocumentName().c_str(), confirm_what_.c_str());
    if (ImGui::Button("Discard changes")) {
      ImGui::CloseCurrentPopup();
      if (confirm_action_) deferred_.push_back(std::move(confirm_action_));
      confirm_action_ = nullptr;
    }
    ImGui::SameLine();
    if (ImGui::Button("Keep editing") || ImGui::IsKeyPressed(keys::kEscape)) {
      confirm_action_ = nullptr;
      quit_requested_ = false;
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  centered();
  ShowRecoveryPopup();  // app_recovery.cpp
  ShowFileDialogs();  // app_files.cpp
}

}  // namespace apprentice::gui
