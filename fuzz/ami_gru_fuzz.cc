// AMI GRU generator STEM.generator.json (engine/workflows/ami/gru_generator.h);
// the network STEM.pt needs libtorch.
#include "engine/workflows/ami/gru_generator.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly(
      [&] { tb::AmiGruGeneratorFileFromJson(tb::fuzz::Text(data, size), "fuzz.generator.json"); });
  return 0;
}
