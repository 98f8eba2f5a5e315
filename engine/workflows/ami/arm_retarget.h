// A person's arm from a skeleton clip (NTU `.skeleton`: shoulder, elbow and
// wrist positions) as joint angles of a robot arm, the way Taghavi et al., n.d., feeds
// Zeno and Baxter: the robot's inverse kinematics on the person's arm scaled
// to the robot (equivalently, the robot's kinematic model scaled to the
// person's arm: the same angles). Per frame, in the skeleton's calibrated
// frame (engine/skeleton/calibration.h: x forward, y left, z up, the robot
// base's convention), the upper arm's direction puts the robot's elbow at
// shoulder + L1 u, the forearm's direction its wrist at elbow + L2 f (L1, L2
// the robot's segment lengths), solved for both points at once by damped
// least squares over the arm's joints (kinematics.h's forward kinematics and
// point Jacobians; IkSolver takes one point), within the joint limits: the
// arm's configuration is chosen at the middle frame (restarts over the upper
// arm's roll), then each frame is seeded with its neighbour's answer. The frames (30 per second, dropped frames
// bridged linearly) are resampled to AMI's 22 ms.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/model/robot_model.h"
#include "engine/skeleton/ntu_skeleton.h"
#include "engine/workflows/ami/joint_recording.h"

namespace tb {

class Simulation;

// The robot an AMI task drives: the scene's workflow robot, or its first
// robot when the scene names none. UserError naming the scene file when there
// is none; `task` names the task in that message ("the AMI replay").
int FindAmiRobot(const Simulation& sim, const std::string& task);

constexpr double kNtuFrameRateHz = 30.0;  // Kinect v2

// The robot arm retargeting works on: three links whose origins are the
// shoulder, the elbow and the wrist (the scene's workflow "arm_links").
struct RobotArm {
  int shoulder_link = -1, elbow_link = -1, wrist_link = -1;
  std::vector<int> upper_dofs;  // dofs that move the elbow point
  // dofs that move the wrist point but not the elbow's, and the upper arm's
  // roll (an upper dof whose axis runs along the upper arm): they set the
  // forearm's direction
  std::vector<int> lower_dofs;
  double upper_length_m = 0.0, lower_length_m = 0.0;  // at the robot's initial pose
  bool right = true;  // the shoulder is on the robot's right (y < 0 in its base frame)
};

// Finds the links of `arm_links` ({shoulder, elbow, wrist}) in `model` and the
// dofs between them, at the joint values `q0` (and two poses within the
// limits, so a straight arm hides no joint). Throws UserError naming
// `source` and `place` when a link is missing or the chain is not
// shoulder -> elbow -> wrist.
RobotArm FindRobotArm(const RobotModel& model, const std::vector<std::string>& arm_links,
                      const Eigen::Ref<const Eigen::VectorXd>& q0, const std::string& source,
                      const std::string& place);

struct ArmRetargetOptions {
  std::string side;  // the person's arm: "right" | "left" | "" = the robot arm's side (no mirroring)
  // Seconds dropped at each end of the clip: a clip that starts and ends at
  // rest (NTU's, teachbench's generated ones: 0.6 s ramps) is cyclic only in
  // between, and Taghavi et al.'s fit and first-cycle DTW assume a cyclic motion.
  double trim_s = 0.0;
  double frame_rate_hz = kNtuFrameRateHz;
  double sample_period_s = kAmiSamplePeriod;
};

// The clip's kept frames as a recording of every dof of the robot (columns:
// the robot's joint names, 22 ms samples from the first kept frame). `q0`
// seeds the first frame's IK. Throws UserError naming `source` for fewer than
// two usable frames or a degenerate arm (zero-length bones).
JointRecording RetargetSkeleton(const SkeletonClip& clip, const RobotModel& model, const RobotArm& arm,
                                const Eigen::Ref<const Eigen::VectorXd>& q0, const ArmRetargetOptions& options,
                                const std::string& source);

// A robot to retarget onto: a scene's workflow robot (its "robot", else the
// first), its initial joints and its "arm_links".
struct RetargetRobot {
  std::string scene;  // the scene file
  std::string joint;  // its workflow joint ("" none): AMI's default joint for skeleton inputs
  RobotModel model;
  RobotArm arm;
  Eigen::VectorXd q0;
};
// Throws UserError naming the scene file and "workflow.arm_links".
RetargetRobot LoadRetargetRobot(const std::string& scene_name_or_path);
// The same from a loaded model and its current joints (a running simulation).
RetargetRobot MakeRetargetRobot(const RobotModel& model, const std::vector<std::string>& arm_links,
                                const Eigen::Ref<const Eigen::VectorXd>& q0, const std::string& scene);

// A person's recording or the robot's default motion from any of AMI's
// inputs: a recording CSV, a Fourier JSON (default only), or a `.skeleton`
// clip retargeted onto `robot` (null: a UserError asking for a scene).
JointRecording LoadAmiRecording(const std::string& path, const RetargetRobot* robot,
                                const ArmRetargetOptions& options = {});
DefaultMotion LoadAmiDefaultMotion(const std::string& path, const RetargetRobot* robot,
                                   const ArmRetargetOptions& options = {});

// True for a path ending in ".skeleton" (case-insensitive).
bool IsSkeletonPath(const std::string& path);

}  // namespace tb
