// Calibration of Kinect skeletons into the NAO torso frame (TeachMe, n.d., §III-B),
// made exact so every tool agrees: origin at the torso (NTU joint 2, spine
// mid), z up along torso - pelvis (joint 1, spine base), y to the person's
// left along the shoulder line made orthogonal to z (the yaw correction),
// x = y × z forward. No mirroring: the person's left stays +y.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/skeleton/ntu_skeleton.h"

namespace tb {

// The joints that define the frame.
constexpr int kCalibrationTorso = kNtuSpineMid;
constexpr int kCalibrationPelvis = kNtuSpineBase;
constexpr int kCalibrationLeftShoulder = kNtuLeftShoulder;
constexpr int kCalibrationRightShoulder = kNtuRightShoulder;

// Vectors shorter than this (m) cannot define an axis.
constexpr double kCalibrationMinLength = 1e-9;

enum class CalibrationStatus {
  kOk,
  kTorsoOnPelvis,        // torso - pelvis has zero length: no up axis
  kShouldersAlongSpine,  // the shoulder line is zero or parallel to the spine: no left axis
};

// "ok", "torso_on_pelvis", "shoulders_along_spine".
const char* CalibrationStatusName(CalibrationStatus status);

// The frame of one skeleton: p' = rotation * (p - origin), rotation's rows
// are x, y, z (the DCM [x y z]ᵀ).
struct CalibrationFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // the torso in camera space, m
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

// Computes the frame of `camera_joints` (Kinect camera space, m). Returns
// kOk and fills `frame`, or the reason it is degenerate (frame untouched).
CalibrationStatus ComputeCalibrationFrame(const SkeletonJoints& camera_joints, CalibrationFrame& frame);

// Calibrates one skeleton into `out` (NAO frame, m). On a degenerate skeleton
// returns the reason and leaves `out` untouched (never NaN). `out` may alias
// `camera_joints`. Does not allocate.
CalibrationStatus CalibrateSkeleton(const SkeletonJoints& camera_joints, SkeletonJoints& out);

// A clip's kept frames calibrated; degenerate frames are left out and listed.
struct CalibratedClip {
  std::vector<SkeletonFrame> frames;  // NAO frame; `frame` is still the file index
  std::vector<std::pair<int, CalibrationStatus>> degenerate;  // file frame index, reason
};
CalibratedClip CalibrateClip(const SkeletonClip& clip);

// CSV header `frame,j1_x,j1_y,j1_z,...,j25_z` and one row per frame.
std::vector<std::string> CalibratedCsvHeader();
// Writes the calibrated frames as that CSV (atomic).
void WriteCalibratedCsv(const std::string& path, const std::vector<SkeletonFrame>& frames);

// `teachbench skeleton info --json` of a clip read from `path` (indented by 2):
// {"file", "frames", "valid_frames", "dropped": {"no_main_body",
// "untracked_arm_joint", "bone_length_jump"}, "bodies_seen", "bodies":
// [{"body_id", "frames"}], "main_body_id" (null without one),
// "median_arm_bone_m": {"left_upper", ..}, "degenerate_calibration_frames"}.
std::string SkeletonInfoJson(const std::string& path, const SkeletonClip& clip, const CalibratedClip& calibrated);

}  // namespace tb
