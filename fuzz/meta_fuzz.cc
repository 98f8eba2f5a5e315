// Recording meta.json (engine/recording/recording_format.h).
#include "engine/recording/recording_format.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly([&] { tb::ParseMetaText(tb::fuzz::Text(data, size), "meta.json"); });
  return 0;
}
