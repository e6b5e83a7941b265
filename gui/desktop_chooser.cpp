// The desktop's file chooser through zenity (desktop_chooser.h).

#include "gui/desktop_chooser.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>

extern char** environ;

namespace apprentice::gui {

namespace {

bool OnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return false;
  std::string dirs = path;
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, end - start);
    if (!dir.empty() && ::access((dir + "/" + program).c_str(), X_OK) == 0) return true;
    start = end + 1;
  }
  return false;
}

}  // namespace

std::vector<std::string> ZenityArguments(const std::string& title, bool save, const std::vector<std::string>& extensions,
                                         const std::string& start) {
  std::vector<std::string> args = {"zenity", "--file-selection", "--title=" + title};
  if (save) args.push_back("--save"), args.push_back("--confirm-overwrite");
  if (!start.empty()) args.push_back("--filename=" + start);
  if (!extensions.empty()) {
    std::string patterns;
    for (const std::string& e : extensions) patterns += (patterns.empty() ? "*" : " *") + e;
    args.push_back("--file-filter=" + patterns + " | " + patterns);
  }
  args.push_back("--file-filter=All files | *");
  return args;
}

bool DesktopChooser::Available() {
  const char* force = std::getenv("APPRENTICE_FILE_CHOOSER");
  if (force && std::string(force) == "builtin") return false;
  const char* x = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  if (!(x && *x) && !(w && *w)) return false;
  return OnPath("zenity");
}

DesktopChooser::~DesktopChooser() {
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    ::waitpid(pid_, nullptr, 0);
  }
  if (out_fd_ >= 0) ::close(out_fd_);
}

Status DesktopChooser::Start(const std::string& title, bool save, const std::vector<std::string>& extensions,
                             const std::string& start) {
  if (Running()) return Error{"the desktop's file chooser is already open"};
  error_.clear(), output_.clear();
  int fds[2];
  if (::pipe(fds) != 0) return Error{std::string("cannot start zenity: ") + std::strerror(errno)};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  const std::vector<std::string> args = ZenityArguments(title, save, extensions, start);
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, "zenity", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  if (rc != 0) {
    ::close(fds[0]);
    return Error{std::string("cannot start zenity: ") + std::strerror(rc)};
  }
  ::fcntl(fds[0], F_SETFL, ::fcntl(fds[0], F_GETFL) | O_NONBLOCK);
  pid_ = pid, out_fd_ = fds[0];
  return Status::Ok();
}

std::optional<std::string> DesktopChooser::Poll() {
  if (!Running()) return std::string();
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(out_fd_, buffer, sizeof buffer);
    if (n > 0) {
      output_.append(buffer, static_cast<size_t>(n));
      continue;
    }
    break;  // 0: closed; −1 with EAGAIN: nothing yet
  }
  int status = 0;
  const pid_t done = ::waitpid(pid_, &status, WNOHANG);
  if (done == 0) return std::nullopt;
  pid_ = -1;
  for (;;) {  // what it wrote before exiting
    const ssize_t n = ::read(out_fd_, buffer, sizeof buffer);
    if (n <= 0) break;
    output_.append(buffer, static_cast<size_t>(n));
  }
  ::close(out_fd_);
  out_fd_ = -1;
  while (!output_.empty() && (output_.back() == '\n' || output_.back() == '\r')) output_.pop_back();
  // zenity: 0 chosen, 1 cancelled, anything else failed
  if (done < 0 || !WIFEXITED(status) || (WEXITSTATUS(status) != 0 && WEXITSTATUS(status) != 1)) {
    error_ = "the desktop's file chooser (zenity) failed";
    return std::string();
  }
  return WEXITSTATUS(status) == 0 ? output_ : std::string();
}

}  // namespace apprentice::gui
