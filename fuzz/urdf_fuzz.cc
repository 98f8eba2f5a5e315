// URDF text -> RobotModel (engine/model/urdf_loader.h), meshes resolved from
// the bundled robots' folder.
#include "engine/model/urdf_loader.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  tb::fuzz::ExpectUserErrorOnly(
      [&] { tb::LoadUrdfFromString(tb::fuzz::Text(data, size), tb::fuzz::AssetPath("robots/sawyer/fuzz.urdf")); });
  return 0;
}
