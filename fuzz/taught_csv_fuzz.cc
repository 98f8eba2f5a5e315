// TeachMe taught-frame CSV (engine/workflows/teachme/taught_frames.h), clips
// resolved from the bundled skeletons' folder (the rows only; the clips are
// fuzz_ntu_skeleton's).
#include "engine/workflows/teachme/taught_frames.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly(
      [&] { tb::ParseTaughtCsv(tb::fuzz::Text(data, size), tb::fuzz::AssetPath("skeletons/fuzz_taught.csv")); });
  return 0;
}
