// TeachMe model-folder manifest teachme.json (engine/workflows/teachme/models.h);
// the networks' files need libtorch (model_spec fuzzes their JSON).
#include "engine/workflows/teachme/models.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly([&] { tb::TeachMeManifestFromJson(tb::fuzz::Text(data, size), "teachme.json"); });
  return 0;
}
