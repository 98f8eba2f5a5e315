#include "engine/skeleton/nao_arm.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/model/urdf_loader.h"

namespace tb {
namespace {

constexpr double kPi = 3.14159265358979323846;

const RobotModel& Nao() {
  static const RobotModel model = LoadUrdf(std::string(TB_ASSETS_DIR) + "/robots/nao/nao_upper.urdf");
  return model;
}

TEST(NaoArm, JointOrderAndSegmentJoints) {
  const char* names[] = {"LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw",
                         "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw"};
  for (int i = 0; i < kNaoArmJointCount; ++i) {
    EXPECT_STREQ(kNaoArmJointNames[size_t(i)], names[i]);
    EXPECT_EQ(NaoArmJointIndex(names[i]), i);
  }
  EXPECT_EQ(NaoArmJointIndex("HeadYaw"), -1);
  EXPECT_STREQ(kArmSegmentNames[kUpperRight], "ur");
  EXPECT_STREQ(kArmSegmentNames[kLowerLeft], "ll");
  EXPECT_EQ(kArmSegmentNtuJoints[kUpperRight], (std::array<int, 2>{9, 10}));
  EXPECT_EQ(kArmSegmentNtuJoints[kLowerRight], (std::array<int, 2>{10, 11}));
  EXPECT_EQ(kArmSegmentNtuJoints[kUpperLeft], (std::array<int, 2>{5, 6}));
  EXPECT_EQ(kArmSegmentNtuJoints[kLowerLeft], (std::array<int, 2>{6, 7}));
}

TEST(NaoArm, LimitsAreTheUrdfs) {
  NaoArmKinematics k(Nao());
  EXPECT_DOUBLE_EQ(k.lower()[kLShoulderPitch], -2.08567);
  EXPECT_DOUBLE_EQ(k.upper()[kLShoulderRoll], 1.32645);
  EXPECT_DOUBLE_EQ(k.upper()[kLElbowRoll], -0.0349066);
  EXPECT_DOUBLE_EQ(k.lower()[kRElbowRoll], 0.0349066);
  EXPECT_DOUBLE_EQ(k.upper()[kRWristYaw], 1.82387);
}

// Points from the URDF's offsets by hand: torso -> shoulder (0, ±0.098, 0.1),
// shoulder -> elbow (0.105, ±0.015, 0) in the bicep frame, elbow -> wrist
// 0.05595 along the forearm.
TEST(NaoArm, PointsMatchTheUrdfOffsets) {
  NaoArmKinematics k(Nao());
  std::array<std::array<Eigen::Vector3d, 2>, kArmSegmentCount> p;
  // arms hanging down: ShoulderPitch +pi/2 turns x into -z; ElbowRoll in limits
  Eigen::VectorXd q = Eigen::VectorXd::Zero(kNaoArmJointCount);
  q[kLShoulderPitch] = q[kRShoulderPitch] = kPi / 2;
  q[kLElbowRoll] = -0.5;
  q[kRElbowRoll] = 0.5;
  EXPECT_EQ(k.armPoints(q, p), 0u);
  EXPECT_NEAR((p[kUpperLeft][0] - Eigen::Vector3d(0, 0.098, 0.1)).norm(), 0, 1e-12);
  EXPECT_NEAR((p[kUpperLeft][1] - Eigen::Vector3d(0, 0.113, 0.1 - 0.105)).norm(), 0, 1e-12);
  EXPECT_NEAR((p[kUpperRight][0] - Eigen::Vector3d(0, -0.098, 0.1)).norm(), 0, 1e-12);
  EXPECT_NEAR((p[kUpperRight][1] - Eigen::Vector3d(0, -0.113, 0.1 - 0.105)).norm(), 0, 1e-12);
  EXPECT_EQ(p[kLowerLeft][0], p[kUpperLeft][1]);
  // left forearm: the elbow frame is R_y(pi/2) (yaw 0), the roll turns the
  // forearm (0.05595, 0, 0) by R_z(-0.5) inside it
  const Eigen::Vector3d f(0.05595 * std::cos(-0.5), 0.05595 * std::sin(-0.5), 0.0);
  const Eigen::Vector3d f_world(f.z(), f.y(), -f.x());  // R_y(pi/2) (x, y, z) = (z, y, -x)
  EXPECT_NEAR((p[kLowerLeft][1] - (p[kLowerLeft][0] + f_world)).norm(), 0, 1e-12);

  // q = 0: arms forward; both ElbowRolls are outside their limits (0 is not in
  // [-1.54, -0.035] / [0.035, 1.54]) and clamped, which the mask reports
  q.setZero();
  const unsigned mask = k.armPoints(q, p);
  EXPECT_EQ(mask, (1u << kLElbowRoll) | (1u << kRElbowRoll));
  EXPECT_EQ(ClampedJointNames(mask), "LElbowRoll,RElbowRoll");
  const double c = 0.0349066;
  EXPECT_NEAR((p[kLowerLeft][1] - Eigen::Vector3d(0.105 + 0.05595 * std::cos(c), 0.113 - 0.05595 * std::sin(c), 0.1))
                  .norm(),
              0, 1e-12);
}

TEST(NaoArm, OutOfLimitAndNaNJointsAreClampedAndReported) {
  NaoArmKinematics k(Nao());
  std::array<Eigen::Vector3d, kArmSegmentCount> a, b;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(kNaoArmJointCount);
  q[kLElbowRoll] = -0.3;
  q[kRElbowRoll] = 0.3;
  Eigen::VectorXd q_out = q, q_limit = q;
  q_out[kLShoulderPitch] = 3.0;
  q_limit[kLShoulderPitch] = 2.08567;
  EXPECT_EQ(k.armSegments(q_out, a), 1u << kLShoulderPitch);
  EXPECT_EQ(k.armSegments(q_limit, b), 0u);
  for (int s = 0; s < kArmSegmentCount; ++s) EXPECT_EQ(a[size_t(s)], b[size_t(s)]);
  q_out = q;
  q_out[kRWristYaw] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(k.armSegments(q_out, a), 1u << kRWristYaw);
  for (const auto& v : a) EXPECT_TRUE(v.allFinite());
}

TEST(NaoArm, ParsesPoseJson) {
  Eigen::VectorXd q = ParseNaoArmPoseJson(R"({"LShoulderPitch": 0.3, "RWristYaw": -1})", "--q");
  Eigen::VectorXd e = Eigen::VectorXd::Zero(kNaoArmJointCount);
  e[kLShoulderPitch] = 0.3;
  e[kRWristYaw] = -1;
  EXPECT_EQ(q, e);
  EXPECT_EQ(ParseNaoArmPoseJson("{}", "--q"), Eigen::VectorXd::Zero(kNaoArmJointCount));
  auto err = [](const std::string& text) {
    try {
      ParseNaoArmPoseJson(text, "--q");
    } catch (const UserError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(err(R"({"LShoulderPich": 0.3})").substr(0, 77),
            "--q: LShoulderPich: unknown joint; did you mean 'LShoulderPitch'? the NAO arm");
  EXPECT_EQ(err(R"({"LElbowRoll": "a"})"), "--q: LElbowRoll: expected a finite number (rad), got \"a\"");
  EXPECT_EQ(err("[1, 2]"), "--q: expected a JSON object like {\"LShoulderPitch\": 0.3}");
  EXPECT_EQ(err("{"), "--q: column 2: invalid JSON: unexpected end of the text; expected an object like {\"LShoulderPitch\": 0.3}");
  EXPECT_EQ(err(R"({"LElbowRoll": 1e999})").rfind("--q: column 16: LElbowRoll: the number 1e999 is out of range", 0), 0u);
}

TEST(NaoArm, ModelWithoutTheArmJointsIsAUserError) {
  RobotModel zeno = LoadUrdf(std::string(TB_ASSETS_DIR) + "/robots/zeno/zeno_arm.urdf");
  try {
    NaoArmKinematics k(zeno);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find(": LShoulderPitch: the NAO arm joint is missing"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace tb
