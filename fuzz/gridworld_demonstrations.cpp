// A gridworld demonstrations file (apprentice.demonstrations) for the toy navigation world.
#include "fuzz_input.h"
#include "tasks/gridworld/gridworld.h"

using namespace apprentice;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const tasks::gridworld::GridWorld world = tasks::gridworld::ToyNavigationWorld();
  const std::string& path = fuzz::WriteInput(data, size, ".demos.json");
  std::string warning;
  auto demos = tasks::gridworld::LoadDemonstrations(path, world, &warning);
  if (!demos) fuzz::CheckMessage(demos.error());
  return 0;
}
