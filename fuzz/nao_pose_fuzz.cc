// NAO arm pose JSON {"LShoulderPitch": 0.3, ...} (engine/skeleton/nao_arm.h).
#include "engine/skeleton/nao_arm.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly([&] { tb::ParseNaoArmPoseJson(tb::fuzz::Text(data, size), "pose.json"); });
  return 0;
}
