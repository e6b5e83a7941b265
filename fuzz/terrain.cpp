// A terrain file (apprentice.terrain) through terrain::LoadTerrain.
#include "fuzz_input.h"
#include "tasks/terrain/terrain.h"

using namespace apprentice;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = fuzz::WriteInput(data, size, ".json");
  Result<tasks::terrain::HeightMap> map = tasks::terrain::LoadTerrain(path);
  if (!map) fuzz::CheckMessage(map.error());
  return 0;
}
