// DMP file JSON -> DmpFile (engine/motion/dmp_io.h).
#include "engine/motion/dmp_io.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly([&] { tb::DmpFileFromJson(tb::fuzz::Text(data, size), "fuzz.json"); });
  return 0;
}
