// NTU RGB+D .skeleton text (engine/skeleton/ntu_skeleton.h).
#include <string_view>

#include "engine/skeleton/ntu_skeleton.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly([&] {
    tb::ParseNtuSkeleton(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.skeleton");
  });
  return 0;
}
