#include "engine/workflows/teachme/datasets.h"

#include <algorithm>
#include <string>

#include "engine/core/error.h"
#include "engine/skeleton/calibration.h"

namespace tb {

void SkeletonFeatures(const SkeletonJoints& calibrated, Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> out) {
  for (int j = 0; j < kNtuJointCount; ++j)
    for (int c = 0; c < 3; ++c) out[3 * j + c] = calibrated[size_t(j)][c];
}

std::vector<int> SkeletonFrameSet::rowsOf(SkeletonMotion m) const {
  std::vector<int> rows;
  for (int i = 0; i < this->rows(); ++i)
    if (motion[size_t(i)] == m) rows.push_back(i);
  return rows;
}

void SkeletonFrameSet::add(const SkeletonJoints& joints, const Eigen::VectorXd* teacher_pose, SkeletonMotion m,
                           int clip_index, int frame_index) {
  const int r = rows();
  // grow by doubling: conservativeResize per row would copy the whole matrix each time
  if (features.rows() <= r) {
    const Eigen::Index cap = std::max<Eigen::Index>(64, 2 * features.rows());
    features.conservativeResize(cap, kSkeletonFeatureCount);
    if (teacher_pose || hasTeacher()) teacher.conservativeResize(cap, kNaoArmJointCount);
  }
  calibrated.push_back(joints);
  SkeletonFeatures(joints, features.row(r));
  if (teacher_pose) teacher.row(r) = teacher_pose->transpose();
  motion.push_back(m);
  clip.push_back(clip_index);
  frame.push_back(frame_index);
}

SkeletonFrameSet SkeletonFrameSet::subset(const std::vector<int>& rows_wanted) const {
  SkeletonFrameSet s;
  s.clips = clips;
  s.calibrated.reserve(rows_wanted.size());
  s.features.resize(Eigen::Index(rows_wanted.size()), kSkeletonFeatureCount);
  if (hasTeacher()) s.teacher.resize(Eigen::Index(rows_wanted.size()), kNaoArmJointCount);
  for (size_t k = 0; k < rows_wanted.size(); ++k) {
    const int r = rows_wanted[k];
    s.calibrated.push_back(calibrated[size_t(r)]);
    s.features.row(Eigen::Index(k)) = features.row(r);
    if (hasTeacher()) s.teacher.row(Eigen::Index(k)) = teacher.row(r);
    s.motion.push_back(motion[size_t(r)]);
    s.clip.push_back(clip[size_t(r)]);
    s.frame.push_back(frame[size_t(r)]);
  }
  return s;
}

namespace {

// Trims the matrices grown by add() to the rows in use.
void Trim(SkeletonFrameSet& s) {
  s.features.conservativeResize(s.rows(), kSkeletonFeatureCount);
  if (s.teacher.cols() > 0) s.teacher.conservativeResize(s.rows(), kNaoArmJointCount);
}

std::uint64_t Mix(std::uint64_t a, std::uint64_t b) {
  std::uint64_t x = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull + (a << 6) + (a >> 2));
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

SkeletonFrameSet GenerateFrameSet(const RobotModel& nao, const GeneratedFrameSetOptions& o) {
  if (o.frames_per_class < 1) ThrowUserError("frames_per_class", "", "expected at least 1 frame per class");
  if (o.subjects < 1 || o.first_subject < 1) ThrowUserError("subjects", "", "expected subjects >= 1");
  if (o.clip_frames < 10) ThrowUserError("clip_frames", "", "expected clips of at least 10 frames");
  if (o.stride < 1) ThrowUserError("stride", "", "expected a stride >= 1");
  SkeletonFrameSet set;
  Eigen::VectorXd teacher(kNaoArmJointCount);
  for (SkeletonMotion m : o.motions) {
    int taken = 0;
    for (int k = 0; taken < o.frames_per_class; ++k) {
      SkeletonGeneratorOptions g;
      g.motion = m;
      g.frames = o.clip_frames;
      g.subject = o.first_subject + k % o.subjects;
      g.seed = Mix(o.seed, std::uint64_t(k) * 2 + std::uint64_t(m));
      const GeneratedClip clip = GenerateSkeletonClip(nao, g);
      const SkeletonClip kept = ExtractMainBody(clip.clip);
      const int clip_index = int(set.clips.size());
      set.clips.push_back(std::string(SkeletonMotionName(m)) + "/subject" + std::to_string(g.subject) + "/clip" +
                          std::to_string(k));
      int index = 0;
      for (const SkeletonFrame& f : kept.frames) {
        if (index++ % o.stride != 0) continue;
        SkeletonJoints calibrated;
        if (CalibrateSkeleton(f.joints, calibrated) != CalibrationStatus::kOk) continue;
        teacher = clip.teacher.row(f.frame).transpose();
        set.add(calibrated, &teacher, m, clip_index, f.frame);
        if (++taken == o.frames_per_class) break;
      }
    }
  }
  Trim(set);
  return set;
}

SkeletonFrameSet LoadFrameSet(const std::string& path, SkeletonMotion motion) {
  const SkeletonClip clip = LoadSkeletonClip(path);
  const CalibratedClip calibrated = CalibrateClip(clip);
  SkeletonFrameSet set;
  set.clips.push_back(path);
  for (const SkeletonFrame& f : calibrated.frames) set.add(f.joints, nullptr, motion, 0, f.frame);
  Trim(set);
  return set;
}

std::vector<int> InterleaveClasses(const SkeletonFrameSet& set) {
  std::vector<std::vector<int>> by_class;
  std::vector<SkeletonMotion> order;
  for (int i = 0; i < set.rows(); ++i) {
    const SkeletonMotion m = set.motion[size_t(i)];
    auto it = std::find(order.begin(), order.end(), m);
    if (it == order.end()) {
      order.push_back(m);
      by_class.emplace_back();
      it = order.end() - 1;
    }
    by_class[size_t(it - order.begin())].push_back(i);
  }
  std::vector<int> rows;
  rows.reserve(size_t(set.rows()));
  for (size_t k = 0; rows.size() < size_t(set.rows()); ++k)
    for (const std::vector<int>& c : by_class)
      if (k < c.size()) rows.push_back(c[k]);
  return rows;
}

}  // namespace tb
