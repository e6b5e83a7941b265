#include "golden.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <algorithm>
#include <iostream>
#include <vector>

#include "gui/image_io.h"

namespace apprentice::gui::testing {

namespace fs = std::filesystem;

void ExpectMatchesGolden(const std::string& actual_path, const std::string& golden_dir, const std::string& name) {
  SCOPED_TRACE(name);
  const std::string golden = golden_dir + "/" + name + ".png";
  if (std::getenv("APPRENTICE_UPDATE_GOLDENS")) {
    // replace only goldens that no longer match, so timing text within tolerance causes no churn
    auto a = ReadPng(actual_path);
    auto e = ReadPng(golden);
    if (!a.ok() || !e.ok() || !JudgeImages(*a, *e).same) {
      fs::copy_file(actual_path, golden, fs::copy_options::overwrite_existing);
      std::cerr << "updated " << golden << "\n";
    }
    return;
  }
  auto actual = ReadPng(actual_path);
  ASSERT_TRUE(actual.ok()) << actual.error().message;
  auto expected = ReadPng(golden);
  ASSERT_TRUE(expected.ok()) << expected.error().message
                             << " (create it: APPRENTICE_UPDATE_GOLDENS=1 ctest -R <test>, then look at it)";
  const ImageVerdict v = JudgeImages(*actual, *expected);
  ASSERT_TRUE(v.diff.same_size) << v.message;
  if (!v.same) {
    const std::string diff_path = fs::path(actual_path).replace_extension(".diff.png").string();
    (void)WritePng(diff_path, v.diff.diff);
    ADD_FAILURE() << v.message << ". Actual: " << actual_path << ", diff: " << diff_path;
  }
}

}  // namespace apprentice::gui::testing
