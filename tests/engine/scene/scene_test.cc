#include "engine/scene/scene.h"

#include <fstream>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/common/line_of.h"
#include "tests/common/temp_dir.h"

namespace tb {
namespace {

std::string ErrorOf(const std::string& json) {
  try {
    ParseScene(json, "test.json");
  } catch (const UserError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneTest, ParsesObjectsCameraAndPerson) {
  SceneDesc s = ParseScene(R"({"version": 1, "name": "t",
    "camera": {"target": [1, 2, 3], "distance": 4, "yaw_deg": 10, "pitch_deg": 20},
    "objects": [{"name": "b", "shape": "box", "size": [1, 2, 3], "position": [0, 0, 1], "rpy": [0, 0, 1.5707963267948966],
                 "color": [1, 0, 0]}],
    "person": {"arm": "flexed"}})", "t.json");
  EXPECT_EQ(s.name, "t");
  EXPECT_TRUE(s.camera.target.isApprox(Eigen::Vector3d(1, 2, 3)));
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_TRUE(s.objects[0].geometry.size.isApprox(Eigen::Vector3d(1, 2, 3)));
  // yaw of 90 deg maps x to y
  EXPECT_TRUE((s.objects[0].pose.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE(s.person.present);
  EXPECT_EQ(s.person.arm_pose, "flexed");
  EXPECT_DOUBLE_EQ(s.person.skin_stiffness_N_m, 2000.0);  // soft tissue by default
  EXPECT_DOUBLE_EQ(s.person.skin_damping_N_s_m, 20.0);
  SceneDesc rigid = ParseScene(R"({"version": 1, "person": {"skin_stiffness_N_m": 0}})", "r.json");
  EXPECT_DOUBLE_EQ(rigid.person.skin_stiffness_N_m, 0.0);
  EXPECT_DOUBLE_EQ(rigid.person.skin_damping_N_s_m, 0.0);  // no damper without a spring
}

TEST(SceneTest, ErrorsNameTheKeyAndTheFix) {
  EXPECT_NE(ErrorOf("{").find("test.json: line 1, column 2: invalid JSON"), std::string::npos);
  EXPECT_NE(ErrorOf("{}").find("version: missing"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"version": 9})").find("this file is version 9, newer than this teachbench reads (1)"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"version": 1, "objects": [{"shape": "box", "size": [1, 2]}]})").find("objects[0].size"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"version": 1, "objects": [{"shape": "blob"}]})").find("unknown shape 'blob'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"version": 1, "objetcs": []})").find("objetcs: unknown key"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"version": 1, "robots": [{"urdf": "nope.urdf"}]})").find("robots[0].urdf"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"version": 1, "person": {"arm": "up"}})").find("person.arm"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"version": 1, "camera": {"distance": -1}})").find("camera.distance"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"version": 1, "person": {"skin_stiffness_N_m": -5}})").find("person.skin_stiffness_N_m"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"version": 1, "person": {"skin_damping_N_s_m": "soft"}})").find("person.skin_damping_N_s_m"),
            std::string::npos);
}

// Numbers no room-sized scene has, which ODE cannot simulate (a 1e308 kg box
// overflows its normalisation; a robot 1e308 m away loses every digit), are
// refused where they are read.
TEST(SceneTest, HostileNumbersAreRefused) {
  EXPECT_NE(ErrorOf(R"({"version": 1, "objects": [{"shape": "box", "dynamic": true, "mass": 1e308}]})")
                .find("objects[0].mass: must be in (0, 1e6] kg"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"version": 1, "objects": [{"shape": "box", "position": [0, 1e308, 0]}]})")
                .find("objects[0].position: components must be within +-10000 m"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"version": 1, "objects": [{"shape": "box", "size": [1, 1, 1e6]}]})")
                .find("objects[0].size: components must be within +-1000 m"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"version": 1, "objects": [{"shape": "sphere", "radius": 1e9}]})").find("objects[0].radius"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"version": 1, "camera": {"target": [1e300, 0, 0]}})").find("camera.target"), std::string::npos);
  EXPECT_EQ(ErrorOf(R"({"version": 1, "objects": [{"shape": "box", "mass": 1e6, "position": [9999, 0, 0]}]})"), "");
}

TEST(SceneTest, BadValuesNameTheirLine) {
  const std::string head = "{\n  \"version\": 1,\n";
  EXPECT_EQ(ErrorOf(head + "  \"camera\": {\n    \"distance\": \"far\"\n  }\n}\n"),
            "test.json: line 4: camera.distance: expected a number, got string \"far\"");
  EXPECT_EQ(ErrorOf(head + "  \"objects\": [\n    {\"shape\": \"sphere\"},\n    {\"shape\": \"box\",\n     \"size\": [1, 0, 1]}\n  ]\n}"),
            "test.json: line 6: objects[1].size: all extents must be > 0");
  EXPECT_EQ(ErrorOf(head + "  \"person\": {\n    \"skin_stiffness_N_m\": 1e999\n  }\n}").rfind(
                "test.json: line 4, column 27: person.skin_stiffness_N_m: the number 1e999 is out of range", 0),
            0u);
  EXPECT_EQ(ErrorOf(head + "  \"ground\": true,\n  \"ground\": false\n}"),
            "test.json: line 4, column 3: ground: duplicate key (first given on line 3); keep one of them");
  // a scene file may say what it is; another kind of file is named as such
  EXPECT_EQ(ErrorOf(R"({"format": "teachbench-scene", "version": 1})"), "");
  EXPECT_NE(ErrorOf(R"({"format": "teachbench-dmp", "version": 1})").find("this is not a teachbench scene file"),
            std::string::npos);
}

TEST(SceneTest, BundledScenesLoad) {
  for (const char* name : {"bed_bathing", "bed_bathing_flexed"}) {
    SceneDesc s = LoadScene(ResolveScenePath(std::string(TB_ASSETS_DIR) + "/scenes/" + name + ".json"));
    EXPECT_TRUE(s.person.present) << name;
  }
}

// A misspelt key anywhere in a scene names the key it was meant to be.
TEST(SceneTest, UnknownKeysNameTheNearestKnownKey) {
  const std::string text = "{\"version\": 1,\n \"camera\": {\"distnce\": 2}}";
  EXPECT_EQ(ErrorOf(text), "test.json: line 2: camera.distnce: unknown key; did you mean 'distance'? known keys here: "
                           "target, distance, yaw_deg, pitch_deg, fov_deg (see assets/scenes/README.md)");
  EXPECT_NE(ErrorOf(R"({"version": 1, "objects": [{"shape": "box", "colour": [1, 0, 0]}]})")
                .find("objects[0].colour: unknown key; did you mean 'color'?"),
            std::string::npos);
}

// Two objects or two robots of one name: the Scene panel, the recorder's
// "robot/link" names and the workflow's "robot" key could not tell them apart.
TEST(SceneTest, DuplicateObjectAndRobotNamesAreRefused) {
  const std::string objects =
      "{\"version\": 1, \"objects\": [\n"
      "  {\"name\": \"cup\", \"shape\": \"box\"},\n"
      "  {\"name\": \"cup\", \"shape\": \"sphere\"}]}";
  EXPECT_EQ(ErrorOf(objects), "test.json: " + LineOf(objects, "\"cup\", \"shape\": \"sphere") +
                                  ": objects[1].name: duplicate object name 'cup' (objects[0] has it); give each object "
                                  "its own name");
  // the default names count too
  EXPECT_NE(ErrorOf(R"({"version": 1, "objects": [{"shape": "box"}, {"name": "object0", "shape": "box"}]})")
                .find("objects[1].name: duplicate object name 'object0'"),
            std::string::npos);
  TempDir dir;
  std::ofstream(dir / "arm.urdf") << "<robot name=\"arm\"/>";
  const std::string robots =
      "{\"version\": 1, \"robots\": [\n"
      "  {\"urdf\": \"arm.urdf\"},\n"
      "  {\"urdf\": \"arm.urdf\", \"position\": [1, 0, 0]}]}";
  try {
    ParseScene(robots, dir / "s.json");
    ADD_FAILURE() << "two robots named arm were accepted";
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()), dir / "s.json" + ": " + LineOf(robots, "\"position\"") +
                                         ": robots[1].urdf: duplicate robot name 'arm' (robots[0] has it); give each "
                                         "robot its own \"name\"");
  }
  std::ofstream(dir / "ok.json") << R"({"version": 1, "robots": [{"urdf": "arm.urdf"}, {"urdf": "arm.urdf", "name": "arm2"}]})";
  EXPECT_EQ(LoadScene(dir / "ok.json").robots.size(), 2u);
}

}  // namespace
}  // namespace tb
