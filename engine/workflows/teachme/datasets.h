// Skeleton frames as TeachMe's networks see them: calibrated skeletons (the
// NAO frame, TeachMe, n.d., §III-B) flattened to the skeleton VAE's 75 inputs, with
// the teacher's NAO pose where one is known. Built from generated clips (the
// training, teaching and evaluation sets: disjoint subjects) or from
// skeleton files.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/model/robot_model.h"
#include "engine/skeleton/generator.h"
#include "engine/skeleton/ntu_skeleton.h"

namespace tb {

inline constexpr int kSkeletonFeatureCount = 3 * kNtuJointCount;  // 75: x1 y1 z1 ... z25, m

// The 75 inputs of one calibrated skeleton (joint-major: x, y, z of joint 1, ...).
void SkeletonFeatures(const SkeletonJoints& calibrated, Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> out);

struct SkeletonFrameSet {
  std::vector<SkeletonJoints> calibrated;  // NAO frame, m
  Eigen::MatrixXd features;                // rows x 75
  Eigen::MatrixXd teacher;                 // rows x 10 (TeachMe order, rad); 0 columns when unknown
  std::vector<SkeletonMotion> motion;      // per row (generated sets; files: kWaving unless told)
  std::vector<int> clip;                   // index into `clips`
  std::vector<int> frame;                  // 0-based frame index in the clip's file
  std::vector<std::string> clips;          // clip names or paths

  int rows() const { return int(calibrated.size()); }
  bool hasTeacher() const { return teacher.cols() > 0; }
  // The rows of one class.
  std::vector<int> rowsOf(SkeletonMotion motion) const;
  // Appends one frame (teacher may be empty when the set has none).
  void add(const SkeletonJoints& calibrated_joints, const Eigen::VectorXd* teacher_pose, SkeletonMotion m,
           int clip_index, int frame_index);
  // A new set with the given rows (in that order).
  SkeletonFrameSet subset(const std::vector<int>& rows) const;
};

// Generated frames: clips of `clip_frames` frames from subjects first_subject ..
// first_subject + subjects - 1 (in turn), through the same reader, filter and
// calibration as real files; kept frames only, with their teacher poses, until
// `frames_per_class` of each listed class. Subject ranges of the training,
// teaching and evaluation sets do not overlap (TeachMeSubjects below).
struct GeneratedFrameSetOptions {
  int frames_per_class = 1000;
  std::vector<SkeletonMotion> motions = {SkeletonMotion::kWaving, SkeletonMotion::kSaluting};
  int first_subject = 1;
  int subjects = 40;
  int clip_frames = 90;
  std::uint64_t seed = 1;
  // Every this many kept frames of a clip is taken (1: all; a teacher
  // stepping through a clip skips frames).
  int stride = 1;
};
SkeletonFrameSet GenerateFrameSet(const RobotModel& nao, const GeneratedFrameSetOptions& options);

// Which generated subjects each set uses (disjoint).
struct TeachMeSubjects {
  static constexpr int kTrainFirst = 1, kTrainCount = 40;      // phases 1 and 2
  static constexpr int kTeachFirst = 201, kTeachCount = 20;    // the scripted teacher's clips
  static constexpr int kEvalFirst = 401, kEvalCount = 20;      // held-out evaluation
};

// The kept, calibrated frames of a skeleton file (no teacher poses).
SkeletonFrameSet LoadFrameSet(const std::string& path, SkeletonMotion motion = SkeletonMotion::kWaving);

// Interleaves the rows of the listed classes (a, b, a, b, ...) so that any
// prefix holds about equal shares; classes that run out leave the rest to
// the others.
std::vector<int> InterleaveClasses(const SkeletonFrameSet& set);

}  // namespace tb
