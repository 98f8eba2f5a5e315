// Replay script JSON -> runs (engine/runner/script.h), with every workflow's
// driver registered; paths resolved from the bundled scripts' folder.
#include "engine/runner/script.h"
#include "engine/workflows/workflows.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  tb::RegisterWorkflows();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly(
      [&] { tb::ParseReplayScript(tb::fuzz::Text(data, size), tb::fuzz::AssetPath("scripts/fuzz.json")); });
  return 0;
}
