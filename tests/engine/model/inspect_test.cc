#include "engine/model/inspect.h"

#include <cmath>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/model/urdf_loader.h"

namespace tb {
namespace {

using ::testing::HasSubstr;
using Json = nlohmann::ordered_json;

class InspectSawyer : public ::testing::Test {
 protected:
  void SetUp() override {
    sawyer_ = LoadUrdf(std::string(TB_ASSETS_DIR) + "/robots/sawyer/sawyer_arm.urdf");
  }
  RobotModel sawyer_;
};

TEST_F(InspectSawyer, JsonShapeAndValuesAtGivenQ) {
  const auto q = ParseJointValuesJson(sawyer_, R"({"right_j0": 0.5, "right_j1": -1})");
  ASSERT_EQ(q.size(), 2u);
  const Json out = Json::parse(InspectJson(sawyer_, q));
  // top-level keys in this order, and nothing else
  std::vector<std::string> keys;
  for (const auto& [k, v] : out.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"robot", "joints", "links"}));
  EXPECT_EQ(out["robot"], "sawyer_arm");

  ASSERT_TRUE(out["joints"].is_array());
  ASSERT_EQ(out["joints"].size(), sawyer_.joints.size());
  int revolute = 0;
  for (const auto& j : out["joints"]) {
    std::vector<std::string> jk;
    for (const auto& [k, v] : j.items()) jk.push_back(k);
    EXPECT_EQ(jk, (std::vector<std::string>{"name", "type", "parent", "child", "axis", "lower",
                                            "upper", "effort", "velocity"}));
    ASSERT_EQ(j["axis"].size(), 3u);
    if (j["type"] == "revolute") {
      ++revolute;
      EXPECT_TRUE(j["lower"].is_number());
    } else {
      EXPECT_EQ(j["type"], "fixed");
      EXPECT_TRUE(j["lower"].is_null());
      EXPECT_TRUE(j["upper"].is_null());
    }
  }
  EXPECT_EQ(revolute, 7);
  const Json* j1 = nullptr;
  for (const auto& j : out["joints"])
    if (j["name"] == "right_j1") j1 = &j;
  ASSERT_NE(j1, nullptr);
  EXPECT_EQ((*j1)["parent"], "right_l0");
  EXPECT_EQ((*j1)["child"], "right_l1");
  EXPECT_DOUBLE_EQ((*j1)["lower"].get<double>(), -3.8095);
  EXPECT_DOUBLE_EQ((*j1)["upper"].get<double>(), 2.2736);
  EXPECT_DOUBLE_EQ((*j1)["effort"].get<double>(), 80);
  EXPECT_DOUBLE_EQ((*j1)["velocity"].get<double>(), 1.328);
  EXPECT_EQ((*j1)["axis"], Json::parse("[0.0, 0.0, 1.0]"));

  ASSERT_TRUE(out["links"].is_object());
  EXPECT_EQ(out["links"].size(), sawyer_.links.size());
  for (const auto& [name, l] : out["links"].items()) {
    ASSERT_EQ(l["position"].size(), 3u) << name;
    ASSERT_EQ(l["quaternion"].size(), 4u) << name;
    double n2 = 0;
    for (const auto& c : l["quaternion"]) n2 += c.get<double>() * c.get<double>();
    EXPECT_NEAR(n2, 1.0, 1e-12) << name;
  }
  // right_l0: on the 0.75 m pedestal, 0.08 above the arm base, turned 0.5
  // rad about z: quaternion (cos 0.25, 0, 0, sin 0.25)
  const Json& l0 = out["links"]["right_l0"];
  EXPECT_NEAR(l0["position"][2].get<double>(), 0.83, 1e-12);
  EXPECT_NEAR(l0["quaternion"][0].get<double>(), std::cos(0.25), 1e-12);
  EXPECT_NEAR(l0["quaternion"][3].get<double>(), std::sin(0.25), 1e-12);
  // right_l1 sits at (0.081, 0.05) from the j0 axis, turned by 0.5 rad
  const Json& l1 = out["links"]["right_l1"];
  const double c = std::cos(0.5), s = std::sin(0.5);
  EXPECT_NEAR(l1["position"][0].get<double>(), 0.081 * c - 0.05 * s, 1e-12);
  EXPECT_NEAR(l1["position"][1].get<double>(), 0.081 * s + 0.05 * c, 1e-12);
  EXPECT_NEAR(l1["position"][2].get<double>(), 0.75 + 0.317, 1e-12);
  // the base link stays at the origin
  EXPECT_EQ(out["links"]["base"]["position"], Json::parse("[0.0, 0.0, 0.0]"));
}

TEST_F(InspectSawyer, ContinuousLimitsAreNull) {
  const RobotModel m = LoadUrdfFromString(R"(<robot name="c"><link name="a"/><link name="b"/>
    <joint name="spin" type="continuous"><parent link="a"/><child link="b"/></joint></robot>)",
                                          "c.urdf");
  const Json out = Json::parse(InspectJson(m, {{"spin", 1.0}}));
  EXPECT_EQ(out["joints"][0]["type"], "continuous");
  EXPECT_TRUE(out["joints"][0]["lower"].is_null());
  EXPECT_TRUE(out["joints"][0]["upper"].is_null());
}

TEST_F(InspectSawyer, BadQIsAUserError) {
  auto message = [&](const std::string& text) -> std::string {
    try {
      ParseJointValuesJson(sawyer_, text);
    } catch (const UserError& e) {
      return e.what();
    }
    return "";
  };
  const std::string unknown = message(R"({"elbow": 1})");
  EXPECT_THAT(unknown, HasSubstr("--q: unknown joint 'elbow'; joints are: right_j0, right_j1"));
  EXPECT_THAT(message("{\"right_j0\": "), HasSubstr("--q: "));
  EXPECT_THAT(message("[1, 2]"), HasSubstr("--q: expected a JSON object"));
  EXPECT_THAT(message(R"({"right_j0": "fast"})"), HasSubstr("--q: right_j0: expected a number"));
  EXPECT_THAT(message(R"({"right_hand": 0})"), HasSubstr("joint 'right_hand' is fixed"));
  EXPECT_THROW(InspectJson(sawyer_, {{"nope", 1.0}}), UserError);
  EXPECT_TRUE(ParseJointValuesJson(sawyer_, "{}").empty());
}

}  // namespace
}  // namespace tb
