// A 16-bit grayscale PNG height map through terrain::ImportPng (libpng from memory, bounded read).
#include "fuzz_input.h"
#include "tasks/terrain/terrain.h"

using namespace apprentice;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = fuzz::WriteInput(data, size, ".png");
  auto map = tasks::terrain::ImportPng(path);
  if (!map) fuzz::CheckMessage(map.error());
  return 0;
}
