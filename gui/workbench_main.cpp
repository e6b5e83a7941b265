#include "gui/workbench_main.h"

#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "engine/json_io.h"
#include "gui/app.h"
#include "gui/image_io.h"
#include "gui/platform/platform.h"
#include "gui/script.h"

namespace apprentice::gui {

namespace {

constexpr const char* kUsage =
    "the workbench:\n"
    "  apprentice                      open the workbench window (toy navigation world; F1 lists the keys)\n"
    "  apprentice SCENARIO.json        open the workbench on a scenario\n"
    "  apprentice --deterministic      the window without wall-clock times (plan times), as scripts run\n"
    "  apprentice --headless --script FILE --out DIR [--size 1280x800] [--egl-device N] [--scale S]\n"
    "                                  run a script off-screen (EGL), writing its PNGs and DIR/report.json;\n"
    "                                  exit status 1 and FILE:LINE: message when a line fails\n"
    "  apprentice --script FILE --out DIR   the same script in a real window\n"
    "  apprentice image-diff A.png B.png [--tolerance PERCENT] [--diff OUT.png]\n"
    "                                  compare two screenshots as the golden tests do (exit 0 same, 1 differ)\n"
    "  apprentice --help               this text and the batch subcommands (solve, features, ...)\n"
    "The script format is in docs/workbench.md; try: apprentice --headless --script assets/scripts/default.txt --out out/demo\n";

struct Options {
  bool headless = false;
  bool deterministic = false;  // no wall-clock text (scripts always run so)
  std::string script;
  std::string out;
  std::string open;
  int width = 1280, height = 800;
  int egl_device = -1;
  float scale = 1.0f;
};

// seconds since this process started, on the steady clock's time base (for start-to-first-frame)
double ProcessStartSteadySeconds() {
  const double now = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  std::ifstream stat("/proc/self/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) return now;
  std::istringstream rest(text.substr(close + 2));
  std::string field;
  unsigned long long start_ticks = 0;
  for (int i = 3; i <= 22 && rest >> field; ++i)
    if (i == 22) start_ticks = std::stoull(field);
  timespec boot{};
  clock_gettime(CLOCK_BOOTTIME, &boot);
  const double uptime = boot.tv_sec + boot.tv_nsec * 1e-9;
  const double age = uptime - static_cast<double>(start_ticks) / sysconf(_SC_CLK_TCK);
  return age >= 0 && age < 60 ? now - age : now;
}

bool ParseSize(const std::string& s, int* w, int* h) {
  const auto x = s.find('x');
  if (x == std::string::npos) return false;
  try {
    *w = std::stoi(s.substr(0, x));
    *h = std::stoi(s.substr(x + 1));
  } catch (...) {
    return false;
  }
  return *w >= 16 && *h >= 16 && *w <= 8192 && *h <= 8192;
}

// recent files live in $XDG_CONFIG_HOME/apprentice/recent.txt (or ~/.config/...), one path a line;
// only the interactive window reads and writes them, so scripts and tests stay reproducible
std::string RecentFilesPath() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  const char* home = std::getenv("HOME");
  if (xdg && *xdg) return std::string(xdg) + "/apprentice/recent.txt";
  if (home && *home) return std::string(home) + "/.config/apprentice/recent.txt";
  return "";
}

std::deque<std::string> LoadRecent() {
  std::deque<std::string> recent;
  const std::string path = RecentFilesPath();
  if (path.empty()) return recent;
  Result<std::string> text = engine::ReadFileBounded(path, 64 << 10);  // 8 paths: a few KiB at most
  if (!text) return recent;
  std::istringstream in(*text);
  std::string line;
  while (std::getline(in, line) && recent.size() < 8)
    if (!line.empty()) recent.push_back(line);
  return recent;
}

void SaveRecent(const std::deque<std::string>& recent) {
  const std::string path = RecentFilesPath();
  if (path.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ec);
  std::string text;
  for (const std::string& r : recent) text += r + "\n";
  (void)engine::WriteFileAtomic(path, text);  // best effort: recent files are a convenience
}

int Usage(const std::string& problem) {
  std::cerr << "apprentice: " << problem << "\n" << kUsage;
  return 2;
}

}  // namespace

int RunWorkbench(const std::vector<std::string>& args) {
  const double start = ProcessStartSteadySeconds();
  Options o;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](std::string* out) {
      if (i + 1 >= args.size()) return false;
      *out = args[++i];
      return true;
    };
    std::string v;
    if (a == "--headless") o.headless = true;
    else if (a == "--deterministic") o.deterministic = true;
    else if (a == "--script") { if (!value(&o.script)) return Usage("--script needs a file"); }
    else if (a == "--out") { if (!value(&o.out)) return Usage("--out needs a folder"); }
    else if (a == "--size") {
      if (!value(&v) || !ParseSize(v, &o.width, &o.height)) return Usage("--size needs WxH, e.g. 1280x800");
    } else if (a == "--egl-device") {
      if (!value(&v)) return Usage("--egl-device needs a number");
      try { o.egl_device = std::stoi(v); } catch (...) { return Usage("--egl-device needs a number"); }
    } else if (a == "--scale") {
      if (!value(&v)) return Usage("--scale needs a number");
      try { o.scale = std::stof(v); } catch (...) { return Usage("--scale needs a number"); }
      if (!(o.scale >= 0.5f && o.scale <= 4.0f)) return Usage("--scale must lie in [0.5, 4]");
    } else if (!a.empty() && a[0] != '-' && o.open.empty()) o.open = a;
    else return Usage("unknown option \"" + a + "\"");
  }
  if (o.headless && o.script.empty()) return Usage("--headless needs --script FILE (and --out DIR)");
  if (!o.script.empty() && o.out.empty()) return Usage("--script needs --out DIR");

  std::vector<ScriptLine> lines;
  if (!o.script.empty()) {
    // bounded: a script is a few hundred lines; /dev/zero or a directory is a message, not a hang
    Result<std::string> text = engine::ReadFileBounded(o.script, kMaxScriptBytes);
    if (!text) {
      std::cerr << "apprentice: cannot read the script: " << text.error().message << "\n";
      return 1;
    }
    Result<std::vector<ScriptLine>> parsed = ParseScript(*text, o.script);
    if (!parsed) {
      std::cerr << "apprentice: " << parsed.error().message << "\n";
      return 1;
    }
    lines = std::move(*parsed);
  }

  Result<std::unique_ptr<Platform>> platform = Error{""};
  if (o.headless) {
    HeadlessConfig config;
    config.width = o.width;
    config.height = o.height;
    config.egl_device = o.egl_device;
    config.scale = o.scale;
    platform = MakeEglPlatform(config);
    if (!platform) {
      std::cerr << "apprentice: " << platform.error().message << "\n";
      return 3;
    }
  } else {
    if (!DisplayAvailable()) {
      std::cerr << "apprentice: no display (DISPLAY is not set); run a script off-screen with "
                   "apprentice --headless --script FILE --out DIR\n";
      return 3;
    }
    WindowConfig config;
    config.width = o.width;
    config.height = o.height;
    platform = MakeGlfwPlatform(config);
    if (!platform) {
      std::cerr << "apprentice: " << platform.error().message << "; try apprentice --headless --script FILE --out DIR\n";
      return 3;
    }
  }

  App app(**platform);
  app.SetStartTime(start);
  if (Status s = app.Init(); !s) {
    std::cerr << "apprentice: " << s.error().message << "\n";
    return 3;
  }
  if (o.deterministic) app.settings().show_timings = false;
  if (!o.open.empty() && o.script.empty()) app.workspace().SetRecent(LoadRecent());
  if (!o.open.empty()) {
    if (Status s = app.workspace().OpenScenario(o.open); !s) {
      if (!o.script.empty()) {
        std::cerr << "apprentice: " << s.error().message << "\n";
        return 1;
      }
      app.ReportError(s.error().message);  // the window opens on the default world and says why
    }
  }
  if (o.script.empty()) {
    app.workspace().SetRecent(LoadRecent());
    // every 30 s (APPRENTICE_AUTOSAVE_SECONDS overrides); scripts never autosave: their runs are throwaway
    double autosave_seconds = 30.0;
    if (const char* e = std::getenv("APPRENTICE_AUTOSAVE_SECONDS")) {
      char* end = nullptr;
      const double v = std::strtod(e, &end);
      if (end != e && *end == '\0' && v > 0) autosave_seconds = v;
    }
    app.EnableAutosave(DefaultRecoveryDir(), autosave_seconds);
    const int rc = app.RunInteractive();
    SaveRecent(app.workspace().recent());
    return rc;
  }

  ScriptRunner runner(app, {o.script, o.out});
  const Status s = runner.Run(lines);
  if (!s) {
    std::cerr << "apprentice: " << s.error().message << "\n";
    return 1;
  }
  std::cerr << "apprentice: ran " << o.script << " (" << app.stats().frames << " frames, " << (*platform)->Describe()
            << "); screenshots and report.json in " << o.out << "\n";
  return 0;
}

const char* WorkbenchUsage() { return kUsage; }

int RunImageDiff(const std::vector<std::string>& args) {
  const char* usage = "usage: apprentice image-diff ACTUAL.png EXPECTED.png [--tolerance PERCENT] [--diff OUT.png]\n";
  std::vector<std::string> files;
  ImageTolerance tolerance;
  std::string diff_path;
  for (size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << usage
                << "A pixel differs when a colour channel differs by more than 24 (of 255); the images differ when more\n"
                   "than PERCENT % of the pixels differ (default 0.2) or more than 150 of them lie in one 48x48 square.\n"
                   "Exit status: 0 the same, 1 they differ (or differ in size), 2 bad usage or an unreadable file.\n";
      return 0;
    }
    if (a == "--tolerance" || a == "--diff") {
      if (i + 1 >= args.size()) {
        std::cerr << "apprentice image-diff: " << a << " needs a value\n" << usage;
        return 2;
      }
      const std::string v = args[++i];
      if (a == "--diff") {
        diff_path = v;
        continue;
      }
      char* end = nullptr;
      const double percent = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !(percent >= 0 && percent <= 100)) {
        std::cerr << "apprentice image-diff: --tolerance is a percentage from 0 to 100, got \"" << v << "\"\n";
        return 2;
      }
      tolerance.max_fraction = percent / 100.0;
    } else if (a.rfind("--", 0) == 0) {
      std::cerr << "apprentice image-diff: unknown option \"" << a << "\"\n" << usage;
      return 2;
    } else {
      files.push_back(a);
    }
  }
  if (files.size() != 2) {
    std::cerr << "apprentice image-diff: expected two PNG files, got " << files.size() << "\n" << usage;
    return 2;
  }
  Result<Image> actual = ReadPng(files[0]);
  Result<Image> expected = actual ? ReadPng(files[1]) : Result<Image>(Error{""});
  if (!actual || !expected) {
    std::cerr << "apprentice image-diff: " << (!actual ? actual.error().message : expected.error().message) << "\n";
    return 2;
  }
  const ImageVerdict v = JudgeImages(*actual, *expected, tolerance);
  if (!diff_path.empty() && v.diff.same_size) {
    if (Status s = WritePng(diff_path, v.diff.diff); !s) {
      std::cerr << "apprentice image-diff: " << s.error().message << "\n";
      return 2;
    }
  }
  std::cout << (v.same ? "same: " : "differ: ") << files[0] << " against " << files[1] << ": " << v.message << "\n";
  return v.same ? 0 : 1;
}

}  // namespace apprentice::gui
