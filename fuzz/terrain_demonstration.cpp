// A terrain demonstration (apprentice.terrain-demo) on the shipped training terrain.
#include <cstdlib>

#include "fuzz_input.h"
#include "tasks/terrain/demonstration.h"
#include "tasks/terrain/terrain.h"

using namespace apprentice;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const tasks::terrain::HeightMap map = [] {
    auto m = tasks::terrain::LoadTerrain(APPRENTICE_ASSETS_DIR "/terrain/training.json");
    if (!m) std::abort();
    return *m;
  }();
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto demo = tasks::terrain::ParseDemonstration(text, "fuzz.json", map);
  if (!demo) fuzz::CheckMessage(demo.error());
  return 0;
}
