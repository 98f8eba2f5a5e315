// Scene JSON -> SceneDesc (engine/scene/scene.h), paths resolved from the
// bundled scenes' folder.
#include "engine/scene/scene.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly(
      [&] { tb::ParseScene(tb::fuzz::Text(data, size), tb::fuzz::AssetPath("scenes/fuzz.json")); });
  return 0;
}
