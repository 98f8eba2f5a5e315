// Bed-bathing wipe demo pairs JSON (engine/workflows/bed_bathing/wipe_demo.h).
#include "engine/workflows/bed_bathing/wipe_demo.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly([&] { tb::WipePairsFromJson(tb::fuzz::Text(data, size), "fuzz_pairs.json"); });
  return 0;
}
