// Saved poses poses_<robot>.json (engine/model/pose_library.h), for a robot
// with two joints.
#include <string>
#include <vector>

#include "engine/model/pose_library.h"
#include "fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::vector<std::string> joints = {"j1", "j2"};
  std::vector<std::string> skipped;
  tb::fuzz::ExpectUserErrorOnly(
      [&] { tb::PoseLibraryFromJson(tb::fuzz::Text(data, size), "poses_fuzz.json", "fuzz", joints, &skipped); });
  return 0;
}
