// NTU RGB+D `.skeleton` files (Kinect v2, 25 joints): the raw per-frame,
// per-body records as read from or written to the file, and the main-body
// extraction with the corrupted-frame filter that every teachbench tool uses.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace tb {

constexpr int kNtuJointCount = 25;

// NTU joint numbers, 1-based as in the NTU RGB+D documentation. Arrays of
// joints are 0-based: use NtuIndex(kNtuLeftElbow).
constexpr int kNtuSpineBase = 1;
constexpr int kNtuSpineMid = 2;
constexpr int kNtuNeck = 3;
constexpr int kNtuHead = 4;
constexpr int kNtuLeftShoulder = 5;
constexpr int kNtuLeftElbow = 6;
constexpr int kNtuLeftWrist = 7;
constexpr int kNtuLeftHand = 8;
constexpr int kNtuRightShoulder = 9;
constexpr int kNtuRightElbow = 10;
constexpr int kNtuRightWrist = 11;
constexpr int kNtuRightHand = 12;
constexpr int kNtuLeftHip = 13;
constexpr int kNtuLeftKnee = 14;
constexpr int kNtuLeftAnkle = 15;
constexpr int kNtuLeftFoot = 16;
constexpr int kNtuRightHip = 17;
constexpr int kNtuRightKnee = 18;
constexpr int kNtuRightAnkle = 19;
constexpr int kNtuRightFoot = 20;
constexpr int kNtuSpineShoulder = 21;
constexpr int kNtuLeftHandTip = 22;
constexpr int kNtuLeftThumb = 23;
constexpr int kNtuRightHandTip = 24;
constexpr int kNtuRightThumb = 25;

constexpr int NtuIndex(int ntu_joint) { return ntu_joint - 1; }

// Kinect joint tracking states as stored in the files.
constexpr int kNtuNotTracked = 0;
constexpr int kNtuInferred = 1;
constexpr int kNtuTracked = 2;

// One joint line: 12 values.
struct NtuJoint {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // m, Kinect camera space
  Eigen::Vector2d depth_xy = Eigen::Vector2d::Zero();  // px in the depth image
  Eigen::Vector2d color_xy = Eigen::Vector2d::Zero();  // px in the colour image
  Eigen::Vector4d orientation = Eigen::Vector4d::Zero();  // w x y z
  int tracking_state = kNtuNotTracked;
};

// One body: the 10-value info line and its 25 joints.
struct NtuBody {
  uint64_t body_id = 0;
  int clipped_edges = 0;
  int hand_left_confidence = 0;
  int hand_left_state = 0;
  int hand_right_confidence = 0;
  int hand_right_state = 0;
  int is_restricted = 0;
  Eigen::Vector2d lean = Eigen::Vector2d::Zero();  // leanX, leanY
  int tracking_state = 0;
  std::array<NtuJoint, kNtuJointCount> joints;
};

struct NtuFrame {
  std::vector<NtuBody> bodies;  // may be empty
};

// A whole file, as stored.
struct NtuClip {
  std::vector<NtuFrame> frames;
};

// Parses `.skeleton` text (LF or CRLF). `source` names the file in errors.
// Throws UserError "SOURCE: line N: WHAT" for a truncated file, a line with
// the wrong number of values ("expected 12 values, got 11"), a body count
// that runs past the end of the file, a joint count other than 25, text that
// is not a number, NaN or infinite values, or content after the last frame.
NtuClip ParseNtuSkeleton(std::string_view text, const std::string& source);
NtuClip ReadNtuSkeleton(const std::string& path);

// The file text for `clip`, LF line ends, 7 significant digits for
// coordinates (NTU's own precision).
std::string FormatNtuSkeleton(const NtuClip& clip);
// Writes FormatNtuSkeleton(clip) through WriteFileAtomic.
void WriteNtuSkeleton(const std::string& path, const NtuClip& clip);

// Joint positions of one body in one frame (m), indexed NtuIndex(j).
using SkeletonJoints = std::array<Eigen::Vector3d, kNtuJointCount>;

// The main body of one kept frame.
struct SkeletonFrame {
  int frame = 0;  // 0-based index of the frame in the file
  SkeletonJoints joints;
};

// Why a frame was dropped (the counts in SkeletonClipInfo).
enum class DropReason { kNoMainBody, kUntrackedArmJoint, kBoneLengthJump };

// A body id seen in the clip, with how many frames it is in.
struct SeenBody {
  uint64_t body_id = 0;
  int frames = 0;
  long tracked_joints = 0;  // joints with state kNtuTracked, summed over its frames
};

struct SkeletonClipInfo {
  int frames = 0;        // frames in the file
  int valid_frames = 0;  // frames kept (main body present and not corrupted)
  int dropped_no_main_body = 0;
  int dropped_untracked_arm_joint = 0;  // a shoulder, elbow or wrist not tracked
  int dropped_bone_length_jump = 0;     // an arm bone > threshold off its median
  std::vector<SeenBody> bodies;         // in order of first appearance
  bool has_main_body = false;           // false only when no frame has a body
  uint64_t main_body_id = 0;
  // Median arm bone lengths of the main body (m): left upper, left lower,
  // right upper, right lower (0 when the clip has no usable frame).
  std::array<double, 4> median_arm_bone_m{};
};

// Filter settings: the paper's "corrupted skeleton data" filter, made exact.
struct SkeletonFilterOptions {
  double bone_jump_fraction = 0.30;  // drop when |length - median| > fraction * median
};

// The main body's kept frames, plus what was dropped and why.
struct SkeletonClip {
  SkeletonClipInfo info;
  std::vector<SkeletonFrame> frames;
  // reason for every dropped frame (file frame index -> reason)
  std::vector<std::pair<int, DropReason>> dropped;
};

// Picks the main body (the body id present in the most frames; ties: the most
// tracked joints over the clip; then the first seen) and keeps its frames
// unless they are corrupted: a shoulder, elbow or wrist with tracking state
// kNtuNotTracked, or an arm bone (shoulder-elbow, elbow-wrist, each side)
// whose length differs from its median over the clip's tracked frames by
// more than `bone_jump_fraction` of it.
SkeletonClip ExtractMainBody(const NtuClip& clip, const SkeletonFilterOptions& options = {});

// ReadNtuSkeleton + ExtractMainBody.
SkeletonClip LoadSkeletonClip(const std::string& path, const SkeletonFilterOptions& options = {});

// "no_main_body", "untracked_arm_joint", "bone_length_jump".
const char* DropReasonName(DropReason reason);

}  // namespace tb
