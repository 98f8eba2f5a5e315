#include "engine/skeleton/calibration.h"

#include <Eigen/Geometry>

#include <nlohmann/json.hpp>

#include "engine/core/csv.h"

namespace tb {

const char* CalibrationStatusName(CalibrationStatus status) {
  switch (status) {
    case CalibrationStatus::kOk: return "ok";
    case CalibrationStatus::kTorsoOnPelvis: return "torso_on_pelvis";
    case CalibrationStatus::kShouldersAlongSpine: return "shoulders_along_spine";
  }
  return "?";
}

CalibrationStatus ComputeCalibrationFrame(const SkeletonJoints& p, CalibrationFrame& frame) {
  const Eigen::Vector3d& torso = p[size_t(NtuIndex(kCalibrationTorso))];
  const Eigen::Vector3d up = torso - p[size_t(NtuIndex(kCalibrationPelvis))];
  const double up_len = up.norm();
  if (!(up_len > kCalibrationMinLength)) return CalibrationStatus::kTorsoOnPelvis;
  const Eigen::Vector3d z = up / up_len;
  // left shoulder - right shoulder with its component along z removed
  const Eigen::Vector3d across =
      p[size_t(NtuIndex(kCalibrationLeftShoulder))] - p[size_t(NtuIndex(kCalibrationRightShoulder))];
  const Eigen::Vector3d left = across - across.dot(z) * z;
  const double left_len = left.norm();
  if (!(left_len > kCalibrationMinLength)) return CalibrationStatus::kShouldersAlongSpine;
  const Eigen::Vector3d y = left / left_len;
  const Eigen::Vector3d x = y.cross(z);
  frame.origin = torso;
  frame.rotation.row(0) = x.transpose();
  frame.rotation.row(1) = y.transpose();
  frame.rotation.row(2) = z.transpose();
  return CalibrationStatus::kOk;
}

CalibrationStatus CalibrateSkeleton(const SkeletonJoints& camera_joints, SkeletonJoints& out) {
  CalibrationFrame frame;
  CalibrationStatus status = ComputeCalibrationFrame(camera_joints, frame);
  if (status != CalibrationStatus::kOk) return status;
  for (int j = 0; j < kNtuJointCount; ++j)
    out[size_t(j)] = frame.rotation * (camera_joints[size_t(j)] - frame.origin);
  return status;
}

CalibratedClip CalibrateClip(const SkeletonClip& clip) {
  CalibratedClip out;
  out.frames.reserve(clip.frames.size());
  for (const SkeletonFrame& f : clip.frames) {
    SkeletonFrame c;
    c.frame = f.frame;
    CalibrationStatus s = CalibrateSkeleton(f.joints, c.joints);
    if (s == CalibrationStatus::kOk) out.frames.push_back(c);
    else out.degenerate.emplace_back(f.frame, s);
  }
  return out;
}

std::vector<std::string> CalibratedCsvHeader() {
  std::vector<std::string> names{"frame"};
  for (int j = 1; j <= kNtuJointCount; ++j)
    for (const char* axis : {"_x", "_y", "_z"}) names.push_back("j" + std::to_string(j) + axis);
  return names;
}

void WriteCalibratedCsv(const std::string& path, const std::vector<SkeletonFrame>& frames) {
  Eigen::MatrixXd m(Eigen::Index(frames.size()), 1 + 3 * kNtuJointCount);
  for (size_t r = 0; r < frames.size(); ++r) {
    m(Eigen::Index(r), 0) = frames[r].frame;
    for (int j = 0; j < kNtuJointCount; ++j)
      m.block<1, 3>(Eigen::Index(r), 1 + 3 * j) = frames[r].joints[size_t(j)].transpose();
  }
  WriteCsvAtomic(path, CalibratedCsvHeader(), m, 10);
}

std::string SkeletonInfoJson(const std::string& path, const SkeletonClip& clip, const CalibratedClip& calibrated) {
  const SkeletonClipInfo& i = clip.info;
  nlohmann::json j;
  j["file"] = path;
  j["frames"] = i.frames;
  j["valid_frames"] = i.valid_frames;
  j["dropped"] = {{"no_main_body", i.dropped_no_main_body},
                  {"untracked_arm_joint", i.dropped_untracked_arm_joint},
                  {"bone_length_jump", i.dropped_bone_length_jump}};
  j["bodies_seen"] = i.bodies.size();
  j["bodies"] = nlohmann::json::array();
  for (const SeenBody& b : i.bodies) j["bodies"].push_back({{"body_id", b.body_id}, {"frames", b.frames}});
  j["main_body_id"] = i.has_main_body ? nlohmann::json(i.main_body_id) : nlohmann::json(nullptr);
  j["median_arm_bone_m"] = {{"left_upper", i.median_arm_bone_m[0]},
                            {"left_lower", i.median_arm_bone_m[1]},
                            {"right_upper", i.median_arm_bone_m[2]},
                            {"right_lower", i.median_arm_bone_m[3]}};
  j["degenerate_calibration_frames"] = calibrated.degenerate.size();
  return j.dump(2);
}

}  // namespace tb
