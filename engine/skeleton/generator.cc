#include "engine/skeleton/generator.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "engine/core/csv.h"
#include "engine/core/error.h"

namespace tb {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kLimitMargin = 0.01;  // rad: a careful teacher keeps off the joint stops
constexpr uint64_t kBodyIdBase = 72057594037927936ull;  // 2^56, as NTU's Kinect body ids

// Kinect v2 intrinsics (approximate) for the depth and colour pixel columns.
constexpr double kDepthF = 365.0, kDepthCx = 256.0, kDepthCy = 212.0;
constexpr double kColorF = 1060.0, kColorCx = 960.0, kColorCy = 540.0;

uint64_t splitMix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

uint64_t mixSeed(uint64_t a, uint64_t b, uint64_t c) { return splitMix(splitMix(splitMix(a) ^ b) ^ c); }

// Uniform and normal draws defined here (not by the standard library's
// distributions, whose algorithms differ between implementations), so a seed
// gives the same clip everywhere.
class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}
  double uniform() { return double(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  int integer(int lo, int hi) { return lo + int(engine_() % uint64_t(hi - lo + 1)); }
  bool chance(double p) { return uniform() < p; }
  double normal() {  // Box-Muller
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = std::max(uniform(), 1e-300), u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * kPi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * kPi * u2);
  }
  Eigen::Vector3d normal3() {
    double x = normal(), y = normal(), z = normal();
    return {x, y, z};
  }

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

// Right-arm joint values (pitch, roll, elbow yaw, elbow roll, wrist yaw) to
// the left arm's: the NAO's left arm mirrors roll and yaw signs.
Eigen::Matrix<double, 5, 1> mirrorArm(const Eigen::Matrix<double, 5, 1>& r) {
  Eigen::Matrix<double, 5, 1> l;
  l << r[0], -r[1], -r[2], -r[3], -r[4];
  return l;
}

Eigen::Vector3d unitOr(const Eigen::Vector3d& v, const Eigen::Vector3d& fallback) {
  double n = v.norm();
  return n > 1e-9 ? Eigen::Vector3d(v / n) : fallback;
}

// Pixel columns and orientation of one joint line from its camera position.
void fillJoint(const Eigen::Vector3d& p, const Eigen::Quaterniond& orientation, bool leaf, int state,
               NtuJoint& j) {
  j.position = p;
  const double z = std::max(p.z(), 0.1);
  j.depth_xy = {kDepthCx + kDepthF * p.x() / z, kDepthCy - kDepthF * p.y() / z};
  j.color_xy = {kColorCx + kColorF * p.x() / z, kColorCy - kColorF * p.y() / z};
  // Kinect gives no orientation for the end joints (head, hand tips, thumbs, feet)
  if (leaf) j.orientation.setZero();
  else j.orientation = {orientation.w(), orientation.x(), orientation.y(), orientation.z()};
  j.tracking_state = state;
}

bool isLeafJoint(int ntu_joint) {
  return ntu_joint == kNtuHead || ntu_joint == kNtuLeftHandTip || ntu_joint == kNtuLeftThumb ||
         ntu_joint == kNtuRightHandTip || ntu_joint == kNtuRightThumb || ntu_joint == kNtuLeftFoot ||
         ntu_joint == kNtuRightFoot;
}

// Body (calibrated) frame -> Kinect camera space for a person facing the
// camera: forward -> -z, left -> -x (the sensor's x grows to its own left),
// up -> +y. Then the person's yaw about their vertical and the sensor's tilt.
Eigen::Matrix3d bodyToCamera(double yaw, double tilt) {
  Eigen::Matrix3d facing;
  facing.col(0) = Eigen::Vector3d(0, 0, -1);
  facing.col(1) = Eigen::Vector3d(-1, 0, 0);
  facing.col(2) = Eigen::Vector3d(0, 1, 0);
  return Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitX()).toRotationMatrix() * facing *
         Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

NtuBody makeBody(uint64_t id, const SkeletonJoints& body_joints, const Eigen::Matrix3d& rotation,
                 const Eigen::Vector3d& translation, double jitter_sigma, Rng& rng) {
  NtuBody b;
  b.body_id = id;
  b.hand_left_confidence = 1;
  b.hand_left_state = 2;  // open
  b.hand_right_confidence = 1;
  b.hand_right_state = 2;
  b.lean = {rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05)};
  b.tracking_state = kNtuTracked;
  const Eigen::Quaterniond q(rotation);
  for (int j = 0; j < kNtuJointCount; ++j) {
    Eigen::Vector3d p = rotation * body_joints[size_t(j)] + translation;
    if (jitter_sigma > 0) p += jitter_sigma * rng.normal3();
    fillJoint(p, q, isLeafJoint(j + 1), kNtuTracked, b.joints[size_t(j)]);
  }
  return b;
}

void checkOptions(const SkeletonGeneratorOptions& o) {
  if (o.frames < 1) ThrowUserError("--frames", "", "expected at least 1 frame, got " + std::to_string(o.frames));
  if (o.subject < 1) ThrowUserError("--subject", "", "expected a subject number >= 1, got " + std::to_string(o.subject));
  if (!(o.fps > 0 && o.fps < 1e4)) ThrowUserError("--fps", "", "expected 0 < fps < 10000");
  if (!(o.jitter_m >= 0 && o.jitter_m < 0.5)) ThrowUserError("--jitter", "", "expected 0 <= jitter < 0.5 m");
  for (double p : {o.glitch_rate, o.passer_by_probability, o.empty_start_probability})
    if (!(p >= 0 && p <= 1)) ThrowUserError("--glitch-rate", "", "probabilities must be in [0, 1]");
  if (!(o.min_distance_m > 0.5 && o.max_distance_m >= o.min_distance_m && o.max_distance_m < 10))
    ThrowUserError("--distance", "", "expected 0.5 < min <= max < 10 m");
  if (!(o.max_yaw_rad >= 0 && o.max_yaw_rad <= kPi)) ThrowUserError("--yaw", "", "expected 0..pi rad");
}

}  // namespace

SkeletonMotion ParseSkeletonMotion(const std::string& text, const std::string& option) {
  if (text == "waving") return SkeletonMotion::kWaving;
  if (text == "saluting") return SkeletonMotion::kSaluting;
  ThrowUserError(option, "", "expected waving or saluting, got '" + text + "'");
}

const char* SkeletonMotionName(SkeletonMotion motion) {
  return motion == SkeletonMotion::kWaving ? "waving" : "saluting";
}

SubjectStyle SubjectStyleFor(int subject, SkeletonMotion motion) {
  // body from the subject alone; style from subject and class
  Rng body(mixSeed(0x5B1EC7B0D1ull, uint64_t(subject), 0));
  Rng r(mixSeed(0x5B1EC75717ull, uint64_t(subject), uint64_t(motion)));
  SubjectStyle s;
  s.subject = subject;
  // Kinect v2 / NTU adult bone lengths, scaled by the person's size
  const double size = body.uniform(0.9, 1.1);
  auto bone = [&](double nominal) { return nominal * size * body.uniform(0.96, 1.04); };
  s.spine_lower_m = bone(0.28);
  s.spine_upper_m = bone(0.21);
  s.shoulder_half_width_m = bone(0.17);
  s.upper_arm_m = bone(0.28);
  s.forearm_m = bone(0.25);
  s.hand_m = bone(0.075);
  s.thigh_m = bone(0.42);
  s.shin_m = bone(0.40);

  // arms hanging, elbows a little bent
  Eigen::Matrix<double, 5, 1> rest;
  rest << r.uniform(1.35, 1.55), -r.uniform(0.05, 0.2), r.uniform(1.0, 1.4), r.uniform(0.15, 0.4),
      r.uniform(-0.15, 0.15);
  Eigen::Matrix<double, 5, 1> rest_left = mirrorArm(rest);
  rest_left[0] += r.uniform(-0.05, 0.05);
  s.rest << rest_left, rest;

  if (motion == SkeletonMotion::kWaving) {
    double u = r.uniform();
    s.arms = u < 0.6 ? MovingArms::kRight : (u < 0.85 ? MovingArms::kLeft : MovingArms::kBoth);
    // upper arm out to the side and a little raised, forearm up, swinging in
    // the frontal plane; the palm turned to face forward (the wrist yaw)
    s.pose << r.uniform(-0.5, 0.1), r.uniform(-1.25, -0.7), r.uniform(1.25, 1.8), r.uniform(0.85, 1.05),
        0.9 + r.uniform(-0.15, 0.15);
    s.amplitude_rad = r.uniform(0.25, 0.45);
    s.frequency_hz = r.uniform(1.6, 2.6);
    s.wrist_swing_rad = r.uniform(0.1, 0.25);
  } else {
    s.arms = MovingArms::kRight;
    // right hand up by the forehead: upper arm raised forward and out, elbow
    // bent as far as the NAO's goes (88°, less than a person's, so the hand
    // stays 20-30 cm from the head centre), palm turned down (wrist yaw)
    s.pose << r.uniform(-0.9, -0.6), r.uniform(-0.85, -0.55), r.uniform(0.25, 0.6), r.uniform(1.40, 1.50),
        1.2 + r.uniform(-0.15, 0.15);
    s.amplitude_rad = 0.02;  // hand tremor while holding
    s.frequency_hz = r.uniform(3.0, 5.0);
    s.wrist_swing_rad = 0.0;
  }
  return s;
}

void TeacherPose(const SubjectStyle& style, SkeletonMotion motion, double t, double duration, double phase,
                 const NaoArmKinematics& nao, Eigen::Ref<Eigen::VectorXd> q) {
  // rest -> motion over `ramp` s, motion, then back to rest
  const double ramp = std::min(0.6, 0.25 * duration);
  const double s = std::min(smoothstep(t / ramp), smoothstep((duration - t) / ramp));
  const double w = 2.0 * kPi * style.frequency_hz * t + phase;
  Eigen::Matrix<double, 5, 1> m = style.pose;
  m[3] += style.amplitude_rad * std::sin(w);
  m[4] += style.wrist_swing_rad * std::sin(w);
  (void)motion;  // the class is in the style; kept for callers' clarity
  const Eigen::Matrix<double, 5, 1> rest_l = style.rest.head<5>(), rest_r = style.rest.tail<5>();
  const bool right = style.arms != MovingArms::kLeft, left = style.arms != MovingArms::kRight;
  q.head<5>() = left ? Eigen::Matrix<double, 5, 1>(rest_l + s * (mirrorArm(m) - rest_l)) : rest_l;
  q.tail<5>() = right ? Eigen::Matrix<double, 5, 1>(rest_r + s * (m - rest_r)) : rest_r;
  for (int i = 0; i < kNaoArmJointCount; ++i)
    q[i] = std::clamp(q[i], nao.lower()[i] + kLimitMargin, nao.upper()[i] - kLimitMargin);
}

void BuildSkeleton(const SubjectStyle& st, const std::array<Eigen::Vector3d, kArmSegmentCount>& seg,
                   SkeletonJoints& j) {
  auto at = [&j](int ntu) -> Eigen::Vector3d& { return j[size_t(NtuIndex(ntu))]; };
  const double k = st.spine_upper_m / 0.21;  // head and hip offsets scale with the person
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  // torso: spine base straight below spine mid, shoulders level and symmetric,
  // so this frame is exactly the one calibration finds
  at(kNtuSpineMid) = Eigen::Vector3d::Zero();
  at(kNtuSpineBase) = Eigen::Vector3d(0, 0, -st.spine_lower_m);
  at(kNtuSpineShoulder) = Eigen::Vector3d(0.015 * k, 0, st.spine_upper_m);
  at(kNtuNeck) = at(kNtuSpineShoulder) + Eigen::Vector3d(0.01, 0, 0.075) * k;
  at(kNtuHead) = at(kNtuNeck) + Eigen::Vector3d(0.02, 0, 0.12) * k;
  const double shoulder_z = st.spine_upper_m - 0.035 * k;
  at(kNtuLeftShoulder) = Eigen::Vector3d(0, st.shoulder_half_width_m, shoulder_z);
  at(kNtuRightShoulder) = Eigen::Vector3d(0, -st.shoulder_half_width_m, shoulder_z);

  struct Arm {
    int shoulder, elbow, wrist, hand, tip, thumb;
    int upper_seg, lower_seg;
    double side;  // +1 left, -1 right
  };
  const Arm arms[2] = {
      {kNtuLeftShoulder, kNtuLeftElbow, kNtuLeftWrist, kNtuLeftHand, kNtuLeftHandTip, kNtuLeftThumb, kUpperLeft,
       kLowerLeft, 1.0},
      {kNtuRightShoulder, kNtuRightElbow, kNtuRightWrist, kNtuRightHand, kNtuRightHandTip, kNtuRightThumb,
       kUpperRight, kLowerRight, -1.0}};
  for (const Arm& a : arms) {
    const Eigen::Vector3d u = unitOr(seg[size_t(a.upper_seg)], -up);
    const Eigen::Vector3d l = unitOr(seg[size_t(a.lower_seg)], u);
    at(a.elbow) = at(a.shoulder) + st.upper_arm_m * u;
    at(a.wrist) = at(a.elbow) + st.forearm_m * l;
    // the hand continues the forearm; the thumb sits to the body side of it,
    // whatever the wrist yaw (the skeleton cannot show it)
    at(a.hand) = at(a.wrist) + st.hand_m * l;
    at(a.tip) = at(a.hand) + 0.06 * k * l;
    const Eigen::Vector3d across = unitOr(l.cross(up) * a.side, unitOr(l.cross(Eigen::Vector3d::UnitX()), up));
    at(a.thumb) = at(a.hand) + 0.045 * k * unitOr(0.5 * l + across, l);
  }
  // legs standing straight
  for (double side : {1.0, -1.0}) {
    const bool left = side > 0;
    Eigen::Vector3d hip = at(kNtuSpineBase) + Eigen::Vector3d(0, side * 0.075 * k, -0.06 * k);
    Eigen::Vector3d knee = hip + Eigen::Vector3d(0.01, 0.01 * side, -st.thigh_m);
    Eigen::Vector3d ankle = knee + Eigen::Vector3d(-0.01, 0.0, -st.shin_m);
    at(left ? kNtuLeftHip : kNtuRightHip) = hip;
    at(left ? kNtuLeftKnee : kNtuRightKnee) = knee;
    at(left ? kNtuLeftAnkle : kNtuRightAnkle) = ankle;
    at(left ? kNtuLeftFoot : kNtuRightFoot) = ankle + Eigen::Vector3d(0.09, 0.01 * side, -0.04) * k;
  }
}

GeneratedClip GenerateSkeletonClip(const RobotModel& nao_model, const SkeletonGeneratorOptions& o) {
  checkOptions(o);
  NaoArmKinematics nao(nao_model);
  GeneratedClip out;
  out.style = SubjectStyleFor(o.subject, o.motion);
  Rng rng(mixSeed(o.seed, uint64_t(o.subject), 0xC11Bull + uint64_t(o.motion)));

  const int n = o.frames;
  const double duration = n / o.fps;
  const double phase = rng.uniform(0.0, 2.0 * kPi);
  // the sway turns the person a little too: the yaw with the sway stays within the bound
  const double sway_yaw = std::min(0.03, 0.5 * o.max_yaw_rad);
  const double yaw = rng.uniform(-(o.max_yaw_rad - sway_yaw), o.max_yaw_rad - sway_yaw);
  const double tilt = rng.uniform(-0.08, 0.08);
  const Eigen::Vector3d place(rng.uniform(-0.4, 0.4), rng.uniform(-0.15, 0.25),
                              rng.uniform(o.min_distance_m, o.max_distance_m));
  const double sway_hz = rng.uniform(0.2, 0.5), sway_phase = rng.uniform(0.0, 2.0 * kPi);
  out.main_body_id = kBodyIdBase + uint64_t(rng.integer(1000, 60000));
  const double sigma = o.jitter_m / std::sqrt(3.0);  // RMS displacement jitter_m

  // frames with no body at the start, and the span of the passer-by
  int empty = 0;
  if (n > 4 && rng.chance(o.empty_start_probability)) empty = rng.integer(1, 3);
  int passer_start = 0, passer_len = 0;
  bool passer_first = false, passer_leftward = false;
  double passer_depth = 0;
  uint64_t passer_id = 0;
  if (n >= 10 && rng.chance(o.passer_by_probability)) {
    passer_len = std::max(1, int(std::lround(rng.uniform(0.2, 0.4) * n)));
    passer_start = rng.integer(0, n - passer_len);
    passer_first = rng.chance(0.5);
    passer_leftward = rng.chance(0.5);
    passer_depth = rng.uniform(3.8, 4.6);
    passer_id = out.main_body_id + uint64_t(rng.integer(1, 500));
  }
  const SubjectStyle passer_style = SubjectStyleFor(o.subject + 100000, o.motion);

  out.teacher.resize(n, kNaoArmJointCount);
  out.clip.frames.resize(size_t(n));
  Eigen::VectorXd q(kNaoArmJointCount);
  std::array<Eigen::Vector3d, kArmSegmentCount> segments;
  SkeletonJoints joints;
  for (int f = 0; f < n; ++f) {
    const double t = f / o.fps;
    TeacherPose(out.style, o.motion, t, duration, phase, nao, q);
    out.teacher.row(f) = q.transpose();
    NtuFrame& frame = out.clip.frames[size_t(f)];
    if (f < empty) {
      out.empty_frames.push_back(f);
      continue;
    }
    nao.armSegments(q, segments);
    BuildSkeleton(out.style, segments, joints);
    // a slow sway of the whole body (removed by calibration, as it is rigid)
    const double sway = std::sin(2.0 * kPi * sway_hz * t + sway_phase);
    const Eigen::Matrix3d rotation = bodyToCamera(yaw + sway_yaw * sway, tilt) *
                                     Eigen::AngleAxisd(0.015 * sway, Eigen::Vector3d::UnitX()).toRotationMatrix();
    const Eigen::Vector3d translation = place + Eigen::Vector3d(0.01 * sway, 0.0, 0.005 * sway);
    NtuBody main = makeBody(out.main_body_id, joints, rotation, translation, sigma, rng);

    if (rng.chance(o.glitch_rate)) {
      out.glitch_frames.push_back(f);
      // Kinect's two failures: an arm joint lost (collapsed onto its parent,
      // not tracked) or one that jumps along its bone (inferred)
      static const int kChain[6][2] = {{kNtuLeftShoulder, kNtuSpineShoulder}, {kNtuLeftElbow, kNtuLeftShoulder},
                                       {kNtuLeftWrist, kNtuLeftElbow},       {kNtuRightShoulder, kNtuSpineShoulder},
                                       {kNtuRightElbow, kNtuRightShoulder},  {kNtuRightWrist, kNtuRightElbow}};
      if (rng.chance(0.5)) {
        const auto& c = kChain[rng.integer(0, 5)];
        NtuJoint& j = main.joints[size_t(NtuIndex(c[0]))];
        j.position = main.joints[size_t(NtuIndex(c[1]))].position;
        j.tracking_state = kNtuNotTracked;
      } else {
        const int pick = rng.integer(0, 3);
        const auto& c = kChain[pick < 2 ? pick + 1 : pick + 2];  // an elbow or a wrist
        NtuJoint& j = main.joints[size_t(NtuIndex(c[0]))];
        const Eigen::Vector3d& parent = main.joints[size_t(NtuIndex(c[1]))].position;
        j.position += rng.uniform(0.45, 0.7) * (j.position - parent);
        j.tracking_state = kNtuInferred;
      }
    }

    const bool passer = passer_len > 0 && f >= passer_start && f < passer_start + passer_len;
    if (passer) {
      ++out.passer_by_frames;
      // walks across behind the main person, facing where it goes, arms swinging
      const double a = (f - passer_start + 0.5) / passer_len;
      const double x = passer_leftward ? 1.6 - 3.2 * a : -1.6 + 3.2 * a;
      Eigen::VectorXd qp(kNaoArmJointCount);
      qp << passer_style.rest;
      const double swing = 0.3 * std::sin(2.0 * kPi * 1.0 * t);
      qp[kLShoulderPitch] += swing;
      qp[kRShoulderPitch] -= swing;
      nao.armSegments(qp, segments);
      SkeletonJoints pj;
      BuildSkeleton(passer_style, segments, pj);
      const double facing = passer_leftward ? -0.5 * kPi : 0.5 * kPi;
      NtuBody other = makeBody(passer_id, pj, bodyToCamera(facing, tilt), Eigen::Vector3d(x, place.y(), passer_depth),
                               sigma, rng);
      if (passer_first) frame.bodies.push_back(other);
      frame.bodies.push_back(main);
      if (!passer_first) frame.bodies.push_back(other);
    } else {
      frame.bodies.push_back(main);
    }
  }
  return out;
}

std::vector<std::string> TeacherCsvHeader() {
  std::vector<std::string> names{"frame"};
  for (const char* n : kNaoArmJointNames) names.emplace_back(n);
  return names;
}

void WriteTeacherCsv(const std::string& path, const Eigen::MatrixXd& teacher) {
  Eigen::MatrixXd m(teacher.rows(), 1 + kNaoArmJointCount);
  for (Eigen::Index r = 0; r < teacher.rows(); ++r) {
    m(r, 0) = double(r);
    m.row(r).tail(kNaoArmJointCount) = teacher.row(r);
  }
  WriteCsvAtomic(path, TeacherCsvHeader(), m, 10);
}

}  // namespace tb
