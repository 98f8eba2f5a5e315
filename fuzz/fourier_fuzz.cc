// Fourier motion JSON (engine/motion/fourier.h), sampled as a default motion is.
#include "engine/motion/fourier.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly([&] {
    tb::FourierMotion m = tb::FourierMotionFromJson(tb::fuzz::Text(data, size), "fuzz.json");
    m.sample();
  });
  return 0;
}
