// An imitation data set (apprentice-dataset) through imitation::LoadDataset.
#include "engine/imitation/dataset.h"
#include "fuzz_input.h"

using namespace apprentice;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = fuzz::WriteInput(data, size, ".json");
  auto dataset = imitation::LoadDataset(path);
  if (!dataset) fuzz::CheckMessage(dataset.error());
  return 0;
}
