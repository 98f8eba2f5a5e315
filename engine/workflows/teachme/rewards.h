// TeachMe's rewards (TeachMe, n.d.): L_p2 (eqs. 1-2), how well the NAO's four arm
// segments point along the calibrated skeleton's, and L_p3 (eqs. 4-5), how
// close a NAO pose is to the one a teacher gave.
#pragma once

#include <array>

#include <Eigen/Core>

#include "engine/model/robot_model.h"
#include "engine/skeleton/nao_arm.h"
#include "engine/skeleton/ntu_skeleton.h"

namespace tb {

struct Lp2Result {
  double L_p2 = 0.0;  // in [0, 1]; 1 when every segment is parallel
  std::array<double, kArmSegmentCount> delta_rad{};  // ur, lr, ul, ll
  // bit i set: joint i of kNaoArmJointNames was outside the NAO limits and
  // was clamped before FK
  unsigned clamped_joints = 0;
  // bit s set: the skeleton's segment s has zero length; its delta counts as pi
  unsigned degenerate_segments = 0;
};

// Angle between two vectors (rad, in [0, pi]), atan2(|v x w|, v . w): exact
// near 0 and pi where acos of the cosine is not. Zero vectors give pi.
double SegmentAngle(const Eigen::Vector3d& v, const Eigen::Vector3d& w);

// L_p2 = sum_i exp(-2 delta_i) / 4.
double Lp2FromDeltas(const std::array<double, kArmSegmentCount>& delta_rad);

// L_p2 of NAO poses against calibrated skeletons: the skeleton's segments are
// shoulder->elbow and elbow->wrist (NTU joints 9->10, 10->11, 5->6, 6->7);
// the NAO's run between the origins of the child links of ShoulderPitch,
// ElbowYaw and WristYaw, by FK on the model (torso frame, the calibrated
// frame's axes). Holds its FK buffers: evaluate() does not allocate. The
// model must outlive this object.
class Lp2Reward {
 public:
  explicit Lp2Reward(const RobotModel& nao);

  // `calibrated`: the skeleton in the NAO frame (CalibrateSkeleton); `q`: the
  // 10 NAO arm joints in kNaoArmJointNames order (rad).
  Lp2Result evaluate(const SkeletonJoints& calibrated, const Eigen::Ref<const Eigen::VectorXd>& q);

  NaoArmKinematics& kinematics() { return nao_; }

 private:
  NaoArmKinematics nao_;
  std::array<Eigen::Vector3d, kArmSegmentCount> segments_;
};

// L_p3 = exp(-2 ||x - x_gt||_2) over the 10 joint angles (rad). Sizes must
// match (std::invalid_argument otherwise: a programming error).
double RewardLp3(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::Ref<const Eigen::VectorXd>& x_gt);

}  // namespace tb
