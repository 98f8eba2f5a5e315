// DMP panel session JSON -> BedBathingSession (engine/workflows/bed_bathing/session.h).
#include "engine/workflows/bed_bathing/session.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly([&] {
    tb::BedBathingSessionFromJson(tb::fuzz::Text(data, size), "fuzz.json", tb::fuzz::AssetPath("demos"));
  });
  return 0;
}
