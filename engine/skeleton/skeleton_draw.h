// Draws a calibrated skeleton into a DrawList beside the robot it teaches:
// bones as lines, joints as markers, the four L_p2 arm segments (ur, lr, ul,
// ll) each in its own colour, scaled to the robot's size.
#pragma once

#include <array>

#include <Eigen/Geometry>

#include "engine/scene/draw_list.h"
#include "engine/skeleton/nao_arm.h"
#include "engine/skeleton/ntu_skeleton.h"

namespace tb {

// Kinect v2's 24 bones as (parent, child) NTU joints (1-based).
constexpr int kNtuBoneCount = 24;
extern const std::array<std::array<int, 2>, kNtuBoneCount> kNtuBones;

// Colours of the L_p2 segments (kArmSegmentNames order), the other bones and
// the joint markers; the GUI's legend uses the same.
extern const std::array<Eigen::Vector4f, kArmSegmentCount> kArmSegmentColors;
extern const Eigen::Vector4f kSkeletonBoneColor;
extern const Eigen::Vector4f kSkeletonJointColor;

struct SkeletonDrawOptions {
  // World pose of the calibrated frame's origin (the skeleton's torso); the
  // skeleton's x forward, y left, z up are this frame's axes.
  Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();
  double scale = 1.0;             // world m per skeleton m
  double marker_radius_m = 0.008;  // world size of a joint marker
  bool overlay = false;           // draw the lines without depth test
};

// Placement beside a robot: the skeleton's torso at `robot_torso` (world pose
// of the robot's torso frame, NAO: x forward, y left, z up) moved by
// `offset_in_robot` (m, robot torso axes), facing the robot's way, scaled so
// its shoulder width equals `robot_shoulder_width_m` (the NAO's: 0.196 m).
// A skeleton with coincident shoulders keeps scale 0.5.
SkeletonDrawOptions SkeletonBesideRobot(const SkeletonJoints& calibrated, const Eigen::Isometry3d& robot_torso,
                                        double robot_shoulder_width_m,
                                        const Eigen::Vector3d& offset_in_robot = Eigen::Vector3d(0, -0.45, 0));

// Appends kNtuBoneCount bone lines and a marker per joint to `out`: with
// `meshes` a sphere item per joint (mesh added once under the key
// "skeleton_joint_marker"), without it a small 3-line cross per joint.
void AppendSkeletonDraw(const SkeletonJoints& calibrated, const SkeletonDrawOptions& options, DrawList& out,
                        MeshLibrary* meshes = nullptr);

}  // namespace tb
