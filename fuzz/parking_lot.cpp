// A parking-lot file (apprentice.parking_lot) through parking::LoadLot (limits, validation).
#include "fuzz_input.h"
#include "tasks/parking_lot/lot.h"

using namespace apprentice;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = fuzz::WriteInput(data, size, ".json");
  Result<tasks::parking::Lot> lot = tasks::parking::LoadLot(path);
  if (!lot) fuzz::CheckMessage(lot.error());
  return 0;
}
