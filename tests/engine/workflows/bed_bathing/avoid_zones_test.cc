#include "engine/workflows/bed_bathing/avoid_zones.h"

#include <cstdio>

#include <gtest/gtest.h>

#include "engine/core/error.h"

namespace tb {
namespace {

TEST(AvoidZones, JsonRoundTrip) {
  std::vector<AvoidZone> zones(2);
  zones[0].part = "right_forearm";
  zones[0].center = Eigen::Vector3d(0.1, 0.3, 0.62);
  zones[0].normal = Eigen::Vector3d(0, 0.6, 0.8);
  zones[0].radius_m = 0.04;
  zones[0].strength = 0.5;
  zones[1].part = "right_upper_arm";
  zones[1].center = Eigen::Vector3d(0.3, 0.25, 0.63);
  const std::string path = ::testing::TempDir() + "/zones_roundtrip.json";
  SaveAvoidZones(path, zones);
  std::vector<AvoidZone> back = LoadAvoidZones(path);
  ASSERT_EQ(back.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back[i].part, zones[i].part);
    EXPECT_EQ(back[i].center, zones[i].center);
    EXPECT_NEAR((back[i].normal - zones[i].normal).norm(), 0.0, 1e-15);
    EXPECT_EQ(back[i].radius_m, zones[i].radius_m);
    EXPECT_EQ(back[i].strength, zones[i].strength);
  }
  std::remove(path.c_str());
}

TEST(AvoidZones, BadFilesNameThePlace) {
  auto message = [](const std::string& text) {
    try {
      AvoidZonesFromJson(text, "z.json");
    } catch (const UserError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(R"({"format":"teachbench-avoid-zones","version":2,"zones":[]})"),
            "z.json: line 1: version: this file is version 2, newer than this teachbench reads (1); update teachbench "
            "or save the file from the newer version in the older format");
  EXPECT_EQ(message(R"({"format":"teachbench-avoid-zones","version":1,"zones":[{"center":[0,0,0],"radius_m":-1}]})"),
            "z.json: line 1: zones[0].radius_m: expected a positive number (m)");
  EXPECT_EQ(message(R"({"format":"teachbench-avoid-zones","version":1,"zones":[{"center":[0,0],"radius_m":1}]})"),
            "z.json: line 1: zones[0].center: expected 3 numbers (m, world)");
  EXPECT_NE(message("{not json").find("z.json: line 1, column 2: invalid JSON"), std::string::npos);
  // a bad value names its line
  EXPECT_EQ(message("{\"format\": \"teachbench-avoid-zones\", \"version\": 1, \"zones\": [\n"
                    "  {\"center\": [0, 0, 0], \"radius_m\": 0.1},\n"
                    "  {\"center\": [0, 0, 0], \"radius_m\": 0.1, \"strength\": 2}\n]}"),
            "z.json: line 3: zones[1].strength: expected a number in [0, 1]");
}

// A zone on a body part the person does not have was kept and drawn nowhere
// (its part is only a label): refused, naming the part it was meant to be.
TEST(AvoidZones, AnUnknownBodyPartIsRefused) {
  auto message = [](const std::string& part) {
    try {
      AvoidZonesFromJson("{\"format\": \"teachbench-avoid-zones\", \"version\": 1, \"zones\": [\n"
                         "  {\"part\": \"right_upper_arm\", \"center\": [0, 0, 0], \"radius_m\": 0.1},\n"
                         "  {\"part\": \"" + part + "\", \"center\": [0, 0, 0], \"radius_m\": 0.1}\n]}",
                         "z.json");
    } catch (const UserError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("right_forarm"),
            "z.json: line 3: zones[1].part: unknown body part 'right_forarm'; did you mean 'right_forearm'? the person's "
            "parts: pelvis, torso, neck, head, right_shoulder, right_upper_arm, right_forearm, right_hand, "
            "left_shoulder, left_upper_arm, left_forearm, left_hand, right_thigh, right_shin, right_foot, left_thigh, "
            "left_shin, left_foot");
  EXPECT_EQ(message("tail").rfind("z.json: line 3: zones[1].part: unknown body part 'tail'; the person's parts: pelvis", 0), 0u);
  EXPECT_EQ(message("left_hand"), "no error");
}

// An unknown key in a zone (a misspelt "strength" kept the full lift) or at
// the top of the file.
TEST(AvoidZones, UnknownKeysAreRefused) {
  auto message = [](const std::string& text) {
    try {
      AvoidZonesFromJson(text, "z.json");
    } catch (const UserError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("{\"format\": \"teachbench-avoid-zones\", \"version\": 1, \"zones\": [\n"
                    "  {\"center\": [0, 0, 0], \"radius_m\": 0.1, \"strenght\": 0.5}]}"),
            "z.json: line 2: zones[0].strenght: unknown key; did you mean 'strength'? known keys here: part, center, "
            "normal, radius_m, strength");
  EXPECT_EQ(message("{\"format\": \"teachbench-avoid-zones\", \"version\": 1, \"zone\": [], \"zones\": []}"),
            "z.json: line 1: zone: unknown key; did you mean 'zones'? known keys here: format, version, zones");
}

TEST(AvoidZones, InsideIsWithinTheRadius) {
  AvoidZone z;
  z.center = Eigen::Vector3d(1, 0, 0);
  z.radius_m = 0.1;
  EXPECT_TRUE(InsideZone(z, Eigen::Vector3d(1.09, 0, 0)));
  EXPECT_FALSE(InsideZone(z, Eigen::Vector3d(1.0, 0.11, 0)));
}

}  // namespace
}  // namespace tb
