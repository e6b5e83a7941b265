// An OpenStreetMap XML extract through routes::ImportOsm (libosmium's XML reader and the road
// graph built from its ways).
#include "fuzz_input.h"
#include "tasks/routes/graph.h"

using namespace apprentice;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = fuzz::WriteInput(data, size, ".osm");
  Result<tasks::routes::RoadGraph> g = tasks::routes::ImportOsm(path);
  if (!g) fuzz::CheckMessage(g.error());
  else if (!g->Validate()) std::abort();
  return 0;
}
