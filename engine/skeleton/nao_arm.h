// The NAO's 10 arm joints as TeachMe orders them, and the arm points the
// rewards compare with a skeleton: per arm the origins of the child links of
// ShoulderPitch (shoulder), ElbowYaw (elbow) and WristYaw (wrist), from
// forward kinematics on the NAO URDF (torso frame: x forward, y left, z up).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/model/robot_model.h"

namespace tb {

constexpr int kNaoArmJointCount = 10;

// TeachMe's joint order (TeachMe, n.d., §III-C): left arm then right arm.
extern const std::array<const char*, kNaoArmJointCount> kNaoArmJointNames;
enum NaoArmJoint {
  kLShoulderPitch = 0, kLShoulderRoll, kLElbowYaw, kLElbowRoll, kLWristYaw,
  kRShoulderPitch, kRShoulderRoll, kRElbowYaw, kRElbowRoll, kRWristYaw,
};

// The four arm segments of L_p2, in the paper's order S = {ur, lr, ul, ll}.
constexpr int kArmSegmentCount = 4;
enum ArmSegment { kUpperRight = 0, kLowerRight, kUpperLeft, kLowerLeft };
extern const std::array<const char*, kArmSegmentCount> kArmSegmentNames;  // "ur", "lr", "ul", "ll"
// The skeleton's (from, to) NTU joints (1-based) of each segment:
// ur 9->10, lr 10->11, ul 5->6, ll 6->7.
extern const std::array<std::array<int, 2>, kArmSegmentCount> kArmSegmentNtuJoints;

// Index of `name` in kNaoArmJointNames, or -1.
int NaoArmJointIndex(const std::string& name);

// The bundled NAO model (assets/robots/nao/nao_upper.urdf).
std::string NaoUrdfPath();

// Shoulder, elbow and wrist points of both arms of a NAO model, by forward
// kinematics. Buffers are sized in the constructor: calls do not allocate.
// The model must outlive this object.
class NaoArmKinematics {
 public:
  // Throws UserError naming the model's file when a joint of
  // kNaoArmJointNames or a child link is missing.
  explicit NaoArmKinematics(const RobotModel& model);

  // Points (m, the model's root frame) for arm joints q (size 10, TeachMe
  // order, rad). Joints outside the model's limits are clamped first; the
  // returned bit mask has bit i set when joint i was clamped.
  // points[s] = {start, end} of segment s (ArmSegment order).
  unsigned armPoints(const Eigen::Ref<const Eigen::VectorXd>& q,
                     std::array<std::array<Eigen::Vector3d, 2>, kArmSegmentCount>& points);
  // Same, returning end - start of each segment.
  unsigned armSegments(const Eigen::Ref<const Eigen::VectorXd>& q,
                       std::array<Eigen::Vector3d, kArmSegmentCount>& segments);

  const Eigen::Matrix<double, kNaoArmJointCount, 1>& lower() const { return lower_; }
  const Eigen::Matrix<double, kNaoArmJointCount, 1>& upper() const { return upper_; }
  const RobotModel& model() const { return *model_; }
  // Link poses of the last call (indexed like model().links).
  const std::vector<Eigen::Isometry3d>& linkPoses() const { return poses_; }
  // Model dof of each TeachMe joint.
  const std::array<int, kNaoArmJointCount>& dofs() const { return dofs_; }

 private:
  const RobotModel* model_;
  std::array<int, kNaoArmJointCount> dofs_{};
  // link of the shoulder, elbow and wrist point of each arm: [left/right][0..2]
  std::array<std::array<int, 3>, 2> links_{};
  Eigen::Matrix<double, kNaoArmJointCount, 1> lower_, upper_;
  Eigen::VectorXd q_model_;
  std::vector<Eigen::Isometry3d> poses_;
};

// Parses a NAO arm pose given as a JSON object of joint names to angles
// (rad), e.g. {"LShoulderPitch": 0.3}; joints not named are 0. Throws
// UserError "SOURCE: NAME: ..." for an unknown joint, a value that is not a
// finite number, or text that is not a JSON object.
Eigen::VectorXd ParseNaoArmPoseJson(const std::string& json_text, const std::string& source);

// Names of the joints set in a clamp mask, comma-separated ("" when none).
std::string ClampedJointNames(unsigned mask);

}  // namespace tb
