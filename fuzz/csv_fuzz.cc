// Numeric CSV (engine/core/csv.h).
#include <string_view>

#include "engine/core/csv.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly(
      [&] { tb::ParseCsv(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.csv"); });
  return 0;
}
