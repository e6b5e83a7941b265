// Every registered task (tasks/registry.h) in the real executable, headless, with no line per
// task: `task ID`, three frames and a screenshot, which must show something (not one colour) and
// differ from every other task's. The per-task goldens are parking_headless_test.cpp,
// terrain_headless_test.cpp and headless_test.cpp (the gridworld).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gui/image_io.h"
#include "run_script.h"
#include "tasks/registry.h"

namespace {

namespace fs = std::filesystem;
using apprentice::gui::testing::RunResult;
using apprentice::gui::testing::RunScript;

TEST(TaskScripts, EveryRegisteredTaskRendersItsScene) {
  std::vector<std::pair<std::string, apprentice::gui::Image>> shots;
  for (const apprentice::tasks::TaskInfo& info : apprentice::tasks::Tasks()) {
    SCOPED_TRACE(info.id);
    const std::string name = "task-" + info.id;
    const fs::path script = fs::path(APPRENTICE_TEST_OUT) / (name + ".txt");
    fs::create_directories(script.parent_path());
    std::ofstream(script) << "task " << info.id << "\nexpect task " << info.id << "\nframes 3\nscreenshot " << name << "\n";
    const RunResult r = RunScript(script.string(), name);
    ASSERT_EQ(r.rc, 0) << r.stderr_text << "\n(no EGL context is a failure, not a skip)";
    EXPECT_EQ(r.report["task"], info.id);
    auto image = apprentice::gui::ReadPng(r.out + "/" + name + ".png");
    ASSERT_TRUE(image.ok()) << image.error().message;
    ASSERT_EQ(image->rgba.size(), static_cast<size_t>(image->width) * image->height * 4);
    ASSERT_GT(image->width, 0);
    bool varied = false;
    for (size_t k = 4; k < image->rgba.size() && !varied; k += 4)
      varied = !std::equal(image->rgba.begin() + k, image->rgba.begin() + k + 4, image->rgba.begin());
    EXPECT_TRUE(varied) << "the screenshot is one colour";
    for (const auto& [other, shot] : shots) EXPECT_NE(shot.rgba, image->rgba) << "the same screenshot as " << other;
    shots.push_back({info.id, std::move(*image)});
  }
}

}  // namespace
