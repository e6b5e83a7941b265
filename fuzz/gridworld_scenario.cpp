// A gridworld scenario file (apprentice.scenario) through gw::LoadScenario, then its MDP.
#include "fuzz_input.h"
#include "tasks/gridworld/gridworld.h"

using namespace apprentice;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = fuzz::WriteInput(data, size, ".json");
  Result<tasks::gridworld::GridWorld> world = tasks::gridworld::LoadScenario(path);
  if (!world) return fuzz::CheckMessage(world.error()), 0;
  // a world the loader accepts is one the planner can build (bounded: at most 64 × 64 here)
  if (world->NumCells() <= 4096) {
    Result<engine::TabularMdp> mdp = tasks::gridworld::BuildMdp(*world);
    if (!mdp) fuzz::CheckMessage(mdp.error());
  }
  return 0;
}
