// A parking demonstrations file for the shipped training lot (assets/parking_lot/training.json).
#include <cstdlib>

#include "fuzz_input.h"
#include "tasks/parking_lot/car.h"
#include "tasks/parking_lot/lot.h"

using namespace apprentice;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const tasks::parking::Lot lot = [] {
    Result<tasks::parking::Lot> l = tasks::parking::LoadLot(APPRENTICE_ASSETS_DIR "/parking_lot/training.json");
    if (!l) std::abort();
    return *l;
  }();
  const std::string& path = fuzz::WriteInput(data, size, ".json");
  auto demos = tasks::parking::LoadDemonstrations(path, lot);
  if (!demos) fuzz::CheckMessage(demos.error());
  return 0;
}
