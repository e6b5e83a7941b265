#include "tasks/task.h"

#include <cstdlib>

namespace apprentice::tasks {

std::string AssetPath(const std::string& relative) {
  const char* env = std::getenv("APPRENTICE_ASSETS");
  const std::string dir = env && *env ? env : APPRENTICE_ASSETS_DIR;
  return dir + "/" + relative;
}

}  // namespace apprentice::tasks
