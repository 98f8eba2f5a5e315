#include "engine/model/package_path.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "tests/engine/model/test_util.h"

namespace tb {
namespace {

using testing_util::EnvGuard;
using testing_util::ScratchDir;
namespace fs = std::filesystem;

std::string Canon(const std::string& p) { return fs::weakly_canonical(p).string(); }

TEST(PackagePath, SplitSearchPathDropsEmptyEntries) {
  EXPECT_EQ(SplitSearchPath("a:b::c:"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_TRUE(SplitSearchPath("").empty());
}

TEST(PackagePath, FindsPackageAsSubfolderOfTeachbenchPackagePath) {
  ScratchDir dir("pkg");
  dir.write("share/mypkg/meshes/a.stl", "x");
  dir.write("elsewhere/robot.urdf", "<robot/>");
  EnvGuard env("TEACHBENCH_PACKAGE_PATH", "/nonexistent:" + dir.file("share"));
  EnvGuard ros("ROS_PACKAGE_PATH", std::nullopt);
  const ResolvedResource r =
      ResolveResourceUri("package://mypkg/meshes/a.stl", dir.file("elsewhere/robot.urdf"));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(Canon(r.path), Canon(dir.file("share/mypkg/meshes/a.stl")));
}

TEST(PackagePath, FindsPackageByPackageXmlName) {
  ScratchDir dir("pkgxml");
  // folder name differs from the package name: only package.xml says it
  dir.write("ws/src/some_folder/package.xml",
            "<?xml version=\"1.0\"?><package><name> real_name </name></package>");
  dir.write("ws/src/some_folder/m.obj", "x");
  EnvGuard env("TEACHBENCH_PACKAGE_PATH", dir.file("ws"));
  const ResolvedResource r = ResolveResourceUri("package://real_name/m.obj", dir.file("r.urdf"));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(Canon(r.path), Canon(dir.file("ws/src/some_folder/m.obj")));
}

TEST(PackagePath, TeachbenchPathComesBeforeRosPath) {
  ScratchDir dir("order");
  dir.write("tb/p/x.stl", "x");
  dir.write("ros/p/x.stl", "x");
  EnvGuard env("TEACHBENCH_PACKAGE_PATH", dir.file("tb"));
  EnvGuard ros("ROS_PACKAGE_PATH", dir.file("ros"));
  EXPECT_EQ(Canon(FindPackageDirectory("p", dir.file("r.urdf"))), Canon(dir.file("tb/p")));
}

TEST(PackagePath, FallsBackToRosPackagePath) {
  ScratchDir dir("ros");
  dir.write("ros/p/x.stl", "x");
  EnvGuard env("TEACHBENCH_PACKAGE_PATH", std::nullopt);
  EnvGuard ros("ROS_PACKAGE_PATH", dir.file("ros"));
  EXPECT_EQ(Canon(FindPackageDirectory("p", dir.file("r.urdf"))), Canon(dir.file("ros/p")));
}

TEST(PackagePath, WalksUpFromTheUrdfFolder) {
  ScratchDir dir("walk");
  // layout like a ROS package: my_robot/urdf/robot.urdf, my_robot/meshes/m.stl
  dir.write("my_robot/meshes/m.stl", "x");
  const std::string urdf = dir.write("my_robot/urdf/deep/robot.urdf", "<robot/>");
  EnvGuard env("TEACHBENCH_PACKAGE_PATH", std::nullopt);
  EnvGuard ros("ROS_PACKAGE_PATH", std::nullopt);
  const ResolvedResource r = ResolveResourceUri("package://my_robot/meshes/m.stl", urdf);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(Canon(r.path), Canon(dir.file("my_robot/meshes/m.stl")));
  // a sibling folder named like the package is found from a parent too
  dir.write("ws/other_pkg/x.stl", "x");
  const std::string urdf2 = dir.write("ws/robots/r.urdf", "<robot/>");
  EXPECT_EQ(Canon(FindPackageDirectory("other_pkg", urdf2)), Canon(dir.file("ws/other_pkg")));
}

TEST(PackagePath, BundledRobotsPackageIsFoundByFolderWalk) {
  EnvGuard env("TEACHBENCH_PACKAGE_PATH", std::nullopt);
  EnvGuard ros("ROS_PACKAGE_PATH", std::nullopt);
  const std::string urdf = std::string(TB_ASSETS_DIR) + "/robots/nao/nao_upper.urdf";
  EXPECT_EQ(Canon(FindPackageDirectory("teachbench_robots", urdf)),
            Canon(std::string(TB_ASSETS_DIR) + "/robots"));
}

TEST(PackagePath, UnknownPackageSaysWhereItLooked) {
  ScratchDir dir("unknown");
  EnvGuard env("TEACHBENCH_PACKAGE_PATH", std::nullopt);
  EnvGuard ros("ROS_PACKAGE_PATH", std::nullopt);
  const ResolvedResource r = ResolveResourceUri("package://no_such_pkg_xyz/a.stl", dir.file("r.urdf"));
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("unknown package 'no_such_pkg_xyz'"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("TEACHBENCH_PACKAGE_PATH"), std::string::npos) << r.error;
}

TEST(PackagePath, RelativeAndFileUrisAreRelativeToTheUrdfFolder) {
  ScratchDir dir("rel");
  const std::string urdf = dir.file("robots/r.urdf");
  EXPECT_EQ(ResolveResourceUri("meshes/a.stl", urdf).path,
            (dir.path() / "robots/meshes/a.stl").lexically_normal().string());
  EXPECT_EQ(ResolveResourceUri("file://../m/b.stl", urdf).path,
            (dir.path() / "m/b.stl").lexically_normal().string());
  EXPECT_EQ(ResolveResourceUri("file:///abs/c.stl", urdf).path, "/abs/c.stl");
  EXPECT_EQ(ResolveResourceUri("/abs/d.stl", urdf).path, "/abs/d.stl");
}

TEST(PackagePath, MalformedAndUnsupportedUrisAreErrors) {
  EXPECT_FALSE(ResolveResourceUri("package://", "r.urdf").ok);
  EXPECT_FALSE(ResolveResourceUri("package://only_name", "r.urdf").ok);
  EXPECT_FALSE(ResolveResourceUri("http://example.org/a.stl", "r.urdf").ok);
}

}  // namespace
}  // namespace tb

namespace tb {
namespace {

// package:// and relative paths stay inside their package after
// normalisation: "package://pkg/../outside.obj" and "../../x.obj" from a URDF
// in a package are errors that say where they lead; absolute paths are the
// user's own choice and allowed.
TEST(PackagePath, PathsMayNotLeaveTheirPackage) {
  ScratchDir dir("escape");
  const std::string urdf = dir.file("pkg/robots/r.urdf");
  dir.write("pkg/package.xml", "<package><name>pkg</name></package>");
  const ResolvedResource inside = ResolveResourceUri("package://pkg/meshes/a.obj", urdf);
  EXPECT_TRUE(inside.ok) << inside.error;
  const ResolvedResource up = ResolveResourceUri("package://pkg/../outside.obj", urdf);
  EXPECT_FALSE(up.ok);
  EXPECT_NE(up.error.find("leaves package 'pkg'"), std::string::npos) << up.error;
  EXPECT_NE(up.error.find((dir.path() / "outside.obj").lexically_normal().string()), std::string::npos) << up.error;
  EXPECT_TRUE(ResolveResourceUri("../meshes/b.obj", urdf).ok);  // still inside pkg/
  const ResolvedResource rel = ResolveResourceUri("../../../x.obj", urdf);
  EXPECT_FALSE(rel.ok);
  EXPECT_NE(rel.error.find("leaves the URDF's package"), std::string::npos) << rel.error;
  EXPECT_TRUE(ResolveResourceUri("/etc/hostname", urdf).ok);
}

}  // namespace
}  // namespace tb
