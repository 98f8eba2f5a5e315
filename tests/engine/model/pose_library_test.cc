// The saved poses of a robot: round trip, and one-line errors naming the line.
#include "engine/model/pose_library.h"

#include <string>

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "tests/common/temp_dir.h"

namespace tb {
namespace {

std::string ErrorOf(const std::string& path) {
  try {
    LoadPoseLibrary(path, "arm", {"j0", "j1"});
  } catch (const UserError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PoseLibrary, RoundTripAndSkippedPoses) {
  TempDir tmp;
  PoseLibrary lib;
  lib.robot = "arm";
  lib.joints = {"j0", "j1"};
  lib.set("home", {0.0, 0.5});
  lib.set("up", {1.0, -0.25});
  SavePoseLibrary(tmp / "poses_arm.json", lib);
  const PoseLibrary back = LoadPoseLibrary(tmp / "poses_arm.json", "arm", {"j0", "j1"});
  EXPECT_EQ(back.poses, lib.poses);
  // another joint list: the poses do not fit and are reported as skipped
  std::vector<std::string> skipped;
  EXPECT_TRUE(LoadPoseLibrary(tmp / "poses_arm.json", "arm", {"j0", "j1", "j2"}, &skipped).poses.empty());
  EXPECT_EQ(skipped, (std::vector<std::string>{"home", "up"}));
  // no file: no poses
  EXPECT_TRUE(LoadPoseLibrary(tmp / "none.json", "arm", {"j0"}).poses.empty());
}

TEST(PoseLibrary, BadFilesNameTheLine) {
  TempDir tmp;
  const std::string p = tmp / "poses_arm.json";
  WriteFileAtomic(p, "{\n  \"version\": 1,\n  \"poses\": {\n    \"home\": [0, 0],\n    \"up\": [1, \"x\"]\n  }\n}\n");
  EXPECT_EQ(ErrorOf(p), p + ": line 5: poses.up[1]: expected a number, got string \"x\"");
  WriteFileAtomic(p, "{\"version\": 2, \"poses\": {}}");
  EXPECT_EQ(ErrorOf(p), p + ": line 1: version: this file is version 2, newer than this teachbench reads (1); update "
                            "teachbench or save the file from the newer version in the older format");
  WriteFileAtomic(p, "{\"version\": 1, \"poses\": {\n \"home\": [0, 0,]}}");
  EXPECT_EQ(ErrorOf(p).rfind(p + ": line 2, column 16: invalid JSON", 0), 0u) << ErrorOf(p);
  EXPECT_NE(ErrorOf(p).find("delete the file or fix it (it holds the saved poses of arm)"), std::string::npos);
  WriteFileAtomic(p, "{\"version\": 1}");
  EXPECT_EQ(ErrorOf(p), p + ": line 1: poses: missing; expected {\"name\": [values]}");
}

}  // namespace
}  // namespace tb
