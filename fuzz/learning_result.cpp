// A learning-result file (apprentice.learning_result) through learners::LoadLearningRun.
#include "engine/learners/results_io.h"
#include "fuzz_input.h"

using namespace apprentice;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = fuzz::WriteInput(data, size, ".json");
  auto run = learners::LoadLearningRun(path);
  if (!run) fuzz::CheckMessage(run.error());
  return 0;
}
