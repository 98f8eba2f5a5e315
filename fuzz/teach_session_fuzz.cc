// TeachMe teaching-session manifest session.json (engine/workflows/teachme/session.h),
// relative paths resolved against a folder that does not exist.
#include "engine/workflows/teachme/session.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly([&] {
    tb::TeachMeSessionManifestFromJson(tb::fuzz::Text(data, size), "session.json", "/nonexistent/fuzz-session");
  });
  return 0;
}
