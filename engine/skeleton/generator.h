// A generator of NTU-format skeleton clips for TeachMe's two classes, hand
// waving and saluting, with the NAO pose a careful teacher would give every
// frame. The NAO joint trajectory comes first; the person's upper and lower
// arms point where the NAO's do (FK on the NAO model, in the calibrated frame:
// x forward, y left, z up), with human bone lengths; the person is then placed
// in Kinect camera space. So the teacher pose matches the skeleton exactly
// (before jitter), and adds the wrist yaw the skeleton cannot show.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/skeleton/nao_arm.h"
#include "engine/skeleton/ntu_skeleton.h"

namespace tb {

enum class SkeletonMotion { kWaving, kSaluting };

// "waving" | "saluting"; throws UserError "OPTION: ..." otherwise.
SkeletonMotion ParseSkeletonMotion(const std::string& text, const std::string& option);
const char* SkeletonMotionName(SkeletonMotion motion);

// Which arm moves.
enum class MovingArms { kRight, kLeft, kBoth };

// How one subject performs a class: the style of the motion (joint targets,
// speed, wrist yaw) and the body (bone lengths). Drawn from the subject
// number alone, so subject K is the same person in every clip.
struct SubjectStyle {
  int subject = 1;
  MovingArms arms = MovingArms::kRight;
  // NAO joints of the moving (right-arm convention) arm at the middle of the
  // motion, rad: shoulder pitch, shoulder roll, elbow yaw, elbow roll, wrist yaw.
  Eigen::Matrix<double, 5, 1> pose;
  double amplitude_rad = 0.0;  // waving: elbow roll swing (±)
  double frequency_hz = 0.0;   // waving: swings per second; saluting: hand tremor
  double wrist_swing_rad = 0.0;  // waving: wrist yaw swing with the wave (±)
  Eigen::Matrix<double, 10, 1> rest;  // both arms at rest (TeachMe order)
  // Human body, m.
  double spine_lower_m = 0.0;  // spine base -> spine mid
  double spine_upper_m = 0.0;  // spine mid -> spine shoulder
  double shoulder_half_width_m = 0.0;
  double upper_arm_m = 0.0;
  double forearm_m = 0.0;
  double hand_m = 0.0;
  double thigh_m = 0.0, shin_m = 0.0;
};
SubjectStyle SubjectStyleFor(int subject, SkeletonMotion motion);

// The teacher's NAO pose (TeachMe order, rad) at time `t` of a clip lasting
// `duration` s: rest -> motion -> rest, with `phase` (rad) shifting the wave;
// kept 0.01 rad inside `nao`'s joint limits.
void TeacherPose(const SubjectStyle& style, SkeletonMotion motion, double t, double duration, double phase,
                 const NaoArmKinematics& nao, Eigen::Ref<Eigen::VectorXd> q);

// Builds the person's 25 joints in the calibrated frame (m; origin spine mid,
// x forward, y left, z up) whose arm segments point along `nao_segments`
// (kArmSegmentNames order, any length).
void BuildSkeleton(const SubjectStyle& style, const std::array<Eigen::Vector3d, kArmSegmentCount>& nao_segments,
                   SkeletonJoints& joints);

struct SkeletonGeneratorOptions {
  SkeletonMotion motion = SkeletonMotion::kWaving;
  int frames = 90;
  int subject = 1;     // >= 1
  uint64_t seed = 1;   // clip randomness (placement, yaw, phase, noise, glitches)
  double fps = 30.0;   // Kinect v2
  double jitter_m = 0.01;      // RMS displacement of each joint (per coordinate: jitter / sqrt 3)
  double glitch_rate = 0.03;   // chance per frame of a corrupted arm joint
  double passer_by_probability = 0.5;  // a second body walks by behind
  double empty_start_probability = 0.3;  // the clip starts with 1..3 frames with no body
  double min_distance_m = 2.5, max_distance_m = 3.5;  // camera -> spine mid (depth)
  double max_yaw_rad = 0.5235987755982988;            // ±30°, about the person's vertical
};

// One generated clip: the file contents and, per frame of the file, the
// teacher's pose (frames x 10, TeachMe order; defined also for frames the
// filter drops).
struct GeneratedClip {
  NtuClip clip;
  Eigen::MatrixXd teacher;
  uint64_t main_body_id = 0;
  std::vector<int> glitch_frames;  // corrupted on purpose (the filter drops them)
  std::vector<int> empty_frames;   // no body at all
  int passer_by_frames = 0;        // frames with the second body
  SubjectStyle style;
};

// Deterministic: the same options give the same clip on every run and
// machine (own uniform/normal draws from std::mt19937_64). Throws UserError
// naming the option for frames < 1, subject < 1, fps <= 0 or bad rates.
GeneratedClip GenerateSkeletonClip(const RobotModel& nao, const SkeletonGeneratorOptions& options);

// Teacher CSV: `frame` then the 10 NAO joint names, one row per file frame.
std::vector<std::string> TeacherCsvHeader();
void WriteTeacherCsv(const std::string& path, const Eigen::MatrixXd& teacher);

}  // namespace tb
