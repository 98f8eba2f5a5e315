// The --q text of `teachbench inspect ROBOT.urdf --q JSON` (engine/model/inspect.h):
// ParseJointValuesJson on the bundled Sawyer, then InspectJson at those joint values.
#include "engine/model/inspect.h"
#include "engine/model/urdf_loader.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const tb::RobotModel model = tb::LoadUrdf(tb::fuzz::AssetPath("robots/sawyer/sawyer_arm.urdf"));
  tb::fuzz::ExpectUserErrorOnly(
      [&] { tb::InspectJson(model, tb::ParseJointValuesJson(model, tb::fuzz::Text(data, size))); });
  return 0;
}
