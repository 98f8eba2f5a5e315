// AMI generated-subjects manifest subjects.json (engine/workflows/ami/people.h).
#include "engine/workflows/ami/people.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly([&] { tb::SubjectManifestFromJson(tb::fuzz::Text(data, size), "subjects.json"); });
  return 0;
}
