// Finds and loads libapprentice_torch.so on first use (torch_trainer.h says why it is a module).
#include "engine/imitation/torch_trainer.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>

#ifndef APPRENTICE_TORCH_MODULE_DIR
#define APPRENTICE_TORCH_MODULE_DIR ""
#endif

namespace apprentice::imitation::torch_module {
namespace {

constexpr const char* kModuleFile = "libapprentice_torch.so";

std::string ProgramDirectory() {
  std::error_code error;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::string() : exe.parent_path().string();
}

struct LoadedModule {
  TrainMlpFunction train = nullptr;
  std::string error;  ///< why no candidate loaded, when train is null
};

LoadedModule Load() {
  std::vector<std::string> candidates;
  if (const char* path = std::getenv("APPRENTICE_TORCH_MODULE"); path && *path) {
    candidates.emplace_back(path);  // a path the user names is the only one tried
  } else {
    if (const std::string dir = ProgramDirectory(); !dir.empty()) candidates.push_back(dir + "/" + kModuleFile);
    if (*APPRENTICE_TORCH_MODULE_DIR) candidates.push_back(std::string(APPRENTICE_TORCH_MODULE_DIR) + "/" + kModuleFile);
  }
  LoadedModule loaded;
  std::string tried;
  for (const std::string& path : candidates) {
    if (!std::filesystem::exists(path)) {
      tried += "\n  " + path + ": no such file";
      continue;
    }
    // RTLD_LOCAL: libtorch's symbols stay out of the program's namespace
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* why = dlerror();
      tried += "\n  " + path + ": " + (why ? why : "dlopen failed");
      continue;
    }
    if (auto* train = reinterpret_cast<TrainMlpFunction>(dlsym(handle, kTrainSymbol))) {
      loaded.train = train;  // never dlclose'd: libtorch does not support unloading
      return loaded;
    }
    tried += "\n  " + path + ": has no " + kTrainSymbol;
  }
  loaded.error = std::string("the libtorch module ") + kModuleFile +
                 " could not be loaded (set APPRENTICE_TORCH_MODULE to its path); tried:" + tried;
  return loaded;
}

}  // namespace

MlpTrainResult TrainMlp(const MlpTrainRequest& request) {
  static const LoadedModule module = Load();  // thread-safe, once
  MlpTrainResult result;
  if (!module.train) {
    result.error = module.error;
    return result;
  }
  module.train(request, result);
  return result;
}

}  // namespace apprentice::imitation::torch_module
