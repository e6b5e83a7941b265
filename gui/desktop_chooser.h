#pragma once
// The desktop's file chooser through zenity (issue 20), run as a child process the frame loop
// polls, so the workbench keeps drawing while the dialog is open. Used only in an interactive
// window with a display (DISPLAY or WAYLAND_DISPLAY) and zenity on PATH, and not when
// APPRENTICE_FILE_CHOOSER=builtin asks for the workbench's own (gui/file_browser.h); scripts and
// headless runs always use the workbench's own. (xdg-desktop-portal's FileChooser is not used: it
// answers over D-Bus with a Response signal on a request object, which needs a D-Bus client
// library the workbench does not link; zenity is the portal's usual GNOME front end anyway.)
// UI thread only.

#include <optional>
#include <string>
#include <sys/types.h>
#include <vector>

#include "engine/result.h"

namespace apprentice::gui {

/// See the file comment.
class DesktopChooser {
 public:
  DesktopChooser() = default;
  ~DesktopChooser();
  DesktopChooser(const DesktopChooser&) = delete;
  DesktopChooser& operator=(const DesktopChooser&) = delete;

  /// True when this environment has the desktop's chooser (see the file comment).
  static bool Available();
  /// Opens the chooser: `save` asks for a file to write (zenity confirms replacing one);
  /// `extensions` (".json") filter the listing; `start` is the file or folder it shows first.
  Status Start(const std::string& title, bool save, const std::vector<std::string>& extensions, const std::string& start);
  bool Running() const { return pid_ > 0; }
  /// Once a frame: nullopt while the dialog is open; then the chosen path, or "" when cancelled
  /// (or zenity failed: error() says why).
  std::optional<std::string> Poll();
  const std::string& error() const { return error_; }

 private:
  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string output_;
  std::string error_;
};

/// zenity's arguments for a chooser (tested without a display).
std::vector<std::string> ZenityArguments(const std::string& title, bool save, const std::vector<std::string>& extensions,
                                         const std::string& start);

}  // namespace apprentice::gui
