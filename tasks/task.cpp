#include "tasks/task.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace apprentice::tasks {

Result<double> ParseNumber(const std::string& word) {
  try {
    size_t used = 0;
    const double v = std::stod(word, &used);
    if (used != word.size() || !std::isfinite(v)) throw std::invalid_argument(word);
    return v;
  } catch (...) {
    return Error{"expected a number, got \"" + word + "\""};
  }
}

std::string AssetPath(const std::string& relative) {
  const char* env = std::getenv("APPRENTICE_ASSETS");
  const std::string dir = env && *env ? env : APPRENTICE_ASSETS_DIR;
  return dir + "/" + relative;
}

}  // namespace apprentice::tasks
