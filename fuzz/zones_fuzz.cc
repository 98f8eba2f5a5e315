// Avoid zones JSON (engine/workflows/bed_bathing/avoid_zones.h).
#include "engine/workflows/bed_bathing/avoid_zones.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly([&] { tb::AvoidZonesFromJson(tb::fuzz::Text(data, size), "fuzz.json"); });
  return 0;
}
