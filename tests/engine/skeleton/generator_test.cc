#include "engine/skeleton/generator.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/core/csv.h"
#include "engine/core/error.h"
#include "engine/model/urdf_loader.h"
#include "engine/skeleton/calibration.h"

namespace tb {
namespace {

constexpr double kPi = 3.14159265358979323846;

const RobotModel& Nao() {
  static const RobotModel model = LoadUrdf(std::string(TB_ASSETS_DIR) + "/robots/nao/nao_upper.urdf");
  return model;
}

SkeletonGeneratorOptions Options(SkeletonMotion motion, int subject, uint64_t seed, int frames = 90) {
  SkeletonGeneratorOptions o;
  o.motion = motion;
  o.subject = subject;
  o.seed = seed;
  o.frames = frames;
  return o;
}

SkeletonGeneratorOptions Clean(SkeletonGeneratorOptions o) {
  o.jitter_m = 0;
  o.glitch_rate = 0;
  o.passer_by_probability = 0;
  o.empty_start_probability = 0;
  return o;
}

const Eigen::Vector3d& P(const SkeletonJoints& s, int ntu) { return s[size_t(NtuIndex(ntu))]; }

// L_p2 written out here from the paper's eqs. 1-2 (acos of the cosine), not
// through the reward code.
double PaperLp2(const SkeletonJoints& calibrated, const Eigen::VectorXd& q, NaoArmKinematics& nao) {
  std::array<Eigen::Vector3d, kArmSegmentCount> w;
  nao.armSegments(q, w);
  const int joints[4][2] = {{9, 10}, {10, 11}, {5, 6}, {6, 7}};  // ur, lr, ul, ll
  double sum = 0;
  for (int s = 0; s < 4; ++s) {
    const Eigen::Vector3d v = P(calibrated, joints[s][1]) - P(calibrated, joints[s][0]);
    const double c = std::clamp(v.dot(w[size_t(s)]) / (v.norm() * w[size_t(s)].norm()), -1.0, 1.0);
    sum += std::exp(-2.0 * std::acos(c)) / 4.0;
  }
  return sum;
}

// Mean and minimum L_p2 of a clip's kept frames against its teacher poses.
std::pair<double, double> TeacherLp2(const NtuClip& ntu, const Eigen::MatrixXd& teacher) {
  NaoArmKinematics nao(Nao());
  CalibratedClip cal = CalibrateClip(ExtractMainBody(ntu));
  double sum = 0, lo = 1;
  for (const SkeletonFrame& f : cal.frames) {
    const double r = PaperLp2(f.joints, teacher.row(f.frame).transpose(), nao);
    sum += r;
    lo = std::min(lo, r);
  }
  return {cal.frames.empty() ? 0 : sum / double(cal.frames.size()), lo};
}

TEST(Generator, SameOptionsSameClipOtherSeedOtherClip) {
  for (SkeletonMotion m : {SkeletonMotion::kWaving, SkeletonMotion::kSaluting}) {
    GeneratedClip a = GenerateSkeletonClip(Nao(), Options(m, 3, 42));
    GeneratedClip b = GenerateSkeletonClip(Nao(), Options(m, 3, 42));
    EXPECT_EQ(FormatNtuSkeleton(a.clip), FormatNtuSkeleton(b.clip));
    EXPECT_EQ(a.teacher, b.teacher);
    EXPECT_EQ(a.glitch_frames, b.glitch_frames);
    GeneratedClip c = GenerateSkeletonClip(Nao(), Options(m, 3, 43));
    EXPECT_NE(FormatNtuSkeleton(a.clip), FormatNtuSkeleton(c.clip));
    // the same subject is the same person in every clip
    EXPECT_EQ(a.style.upper_arm_m, c.style.upper_arm_m);
    EXPECT_EQ(a.style.pose, c.style.pose);
    GeneratedClip d = GenerateSkeletonClip(Nao(), Options(m, 4, 42));
    EXPECT_NE(a.style.upper_arm_m, d.style.upper_arm_m);
  }
}

TEST(Generator, TeacherPosesAreInsideTheNaoLimits) {
  NaoArmKinematics nao(Nao());
  for (SkeletonMotion m : {SkeletonMotion::kWaving, SkeletonMotion::kSaluting})
    for (int subject = 1; subject <= 40; ++subject) {
      GeneratedClip g = GenerateSkeletonClip(Nao(), Options(m, subject, uint64_t(subject), 120));
      ASSERT_EQ(g.teacher.rows(), 120);
      ASSERT_EQ(g.teacher.cols(), 10);
      for (int f = 0; f < g.teacher.rows(); ++f)
        for (int i = 0; i < kNaoArmJointCount; ++i) {
          ASSERT_GE(g.teacher(f, i), nao.lower()[i] + 0.01 - 1e-12) << kNaoArmJointNames[size_t(i)];
          ASSERT_LE(g.teacher(f, i), nao.upper()[i] - 0.01 + 1e-12) << kNaoArmJointNames[size_t(i)];
        }
    }
}

TEST(Generator, CleanSkeletonAgreesWithItsTeacherPoseExactly) {
  for (SkeletonMotion m : {SkeletonMotion::kWaving, SkeletonMotion::kSaluting})
    for (int subject = 1; subject <= 8; ++subject) {
      GeneratedClip g = GenerateSkeletonClip(Nao(), Clean(Options(m, subject, 5)));
      auto [mean, lo] = TeacherLp2(g.clip, g.teacher);
      // acos of a cosine near 1 resolves angles to ~1.5e-8 rad: L_p2 to ~1e-7
      EXPECT_GE(lo, 1.0 - 1e-7) << SkeletonMotionName(m) << " subject " << subject;
      // through the file's 7 significant digits: angles within ~1e-5 rad
      auto [mean_f, lo_f] = TeacherLp2(ParseNtuSkeleton(FormatNtuSkeleton(g.clip), "g"), g.teacher);
      EXPECT_GE(lo_f, 1.0 - 1e-4);
      (void)mean;
      (void)mean_f;
    }
}

TEST(Generator, JitteredSkeletonStaysCloseToItsTeacherPose) {
  // 1 cm RMS joint jitter on 25-28 cm bones: about 0.05 rad per segment,
  // exp(-0.1) = 0.90 on average
  double all = 0;
  int clips = 0;
  for (SkeletonMotion m : {SkeletonMotion::kWaving, SkeletonMotion::kSaluting})
    for (int subject = 1; subject <= 10; ++subject) {
      GeneratedClip g = GenerateSkeletonClip(Nao(), Options(m, subject, uint64_t(100 + subject)));
      auto [mean, lo] = TeacherLp2(g.clip, g.teacher);
      EXPECT_GE(mean, 0.85) << SkeletonMotionName(m) << " subject " << subject;
      EXPECT_GE(lo, 0.65) << SkeletonMotionName(m) << " subject " << subject;
      all += mean;
      ++clips;
    }
  EXPECT_NEAR(all / clips, 0.90, 0.03);
}

TEST(Generator, WristYawDoesNotChangeTheSkeleton) {
  NaoArmKinematics nao(Nao());
  SubjectStyle st = SubjectStyleFor(2, SkeletonMotion::kSaluting);
  Eigen::VectorXd q(kNaoArmJointCount);
  TeacherPose(st, SkeletonMotion::kSaluting, 1.5, 3.0, 0.0, nao, q);
  std::array<Eigen::Vector3d, kArmSegmentCount> seg_a, seg_b;
  nao.armSegments(q, seg_a);
  Eigen::VectorXd q2 = q;
  q2[kRWristYaw] = -1.0;
  q2[kLWristYaw] = 1.0;
  nao.armSegments(q2, seg_b);
  SkeletonJoints a, b;
  BuildSkeleton(st, seg_a, a);
  BuildSkeleton(st, seg_b, b);
  for (int j = 0; j < kNtuJointCount; ++j) EXPECT_EQ(a[size_t(j)], b[size_t(j)]);
}

TEST(Generator, FilterDropsExactlyTheGlitchAndEmptyFrames) {
  int passers = 0, glitches = 0, empties = 0;
  for (SkeletonMotion m : {SkeletonMotion::kWaving, SkeletonMotion::kSaluting})
    for (uint64_t seed = 1; seed <= 12; ++seed) {
      SkeletonGeneratorOptions o = Options(m, int(seed % 5) + 1, seed, 90);
      o.glitch_rate = 0.05;
      GeneratedClip g = GenerateSkeletonClip(Nao(), o);
      SkeletonClip c = ExtractMainBody(g.clip);
      std::set<int> expected(g.glitch_frames.begin(), g.glitch_frames.end());
      expected.insert(g.empty_frames.begin(), g.empty_frames.end());
      std::set<int> dropped;
      for (const auto& [f, reason] : c.dropped) {
        dropped.insert(f);
        const bool empty = std::count(g.empty_frames.begin(), g.empty_frames.end(), f) > 0;
        EXPECT_EQ(reason == DropReason::kNoMainBody, empty) << "frame " << f;
      }
      EXPECT_EQ(dropped, expected) << "seed " << seed;
      EXPECT_EQ(c.info.main_body_id, g.main_body_id);
      EXPECT_EQ(c.info.bodies.size(), g.passer_by_frames > 0 ? 2u : 1u);
      EXPECT_EQ(c.info.valid_frames, 90 - int(expected.size()));
      passers += g.passer_by_frames > 0;
      glitches += int(g.glitch_frames.size());
      empties += int(g.empty_frames.size());
    }
  // each kind of trouble happens somewhere in these 24 clips
  EXPECT_GT(passers, 3);
  EXPECT_GT(glitches, 20);
  EXPECT_GT(empties, 2);
}

TEST(Generator, PersonStandsTwoAndAHalfToThreeAndAHalfMetresAwayTurnedUpToThirtyDegrees) {
  double max_yaw = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    // clean: 1 cm jitter on the shoulders would turn the measured yaw by up to ~0.05 rad
    GeneratedClip g = GenerateSkeletonClip(Nao(), Clean(Options(SkeletonMotion::kWaving, 1, seed, 30)));
    SkeletonClip c = ExtractMainBody(g.clip);
    for (const SkeletonFrame& f : c.frames) {
      const double depth = P(f.joints, kNtuSpineMid).z();
      ASSERT_GE(depth, 2.5 - 0.01);  // the sway moves the person by 5 mm in depth
      ASSERT_LE(depth, 3.5 + 0.01);
      CalibrationFrame frame;
      ASSERT_EQ(ComputeCalibrationFrame(f.joints, frame), CalibrationStatus::kOk);
      // forward in camera space; facing the camera is -z (camera x grows to the sensor's left)
      const Eigen::Vector3d fwd = frame.rotation.row(0).transpose();
      const double yaw = std::atan2(-fwd.x(), -fwd.z());
      ASSERT_LE(std::abs(yaw), kPi / 6 + 0.005);  // the sensor tilt bends the measure a little
      max_yaw = std::max(max_yaw, std::abs(yaw));
      // up is camera +y, within the sensor tilt and sway
      EXPECT_GT(frame.rotation(2, 1), 0.98);
    }
  }
  EXPECT_GT(max_yaw, kPi / 6 * 0.8);  // the range is used
}

// The middle of the clip (after the 0.6 s ramp up, before the ramp down).
bool InMotion(int frame, int frames) { return frame >= 24 && frame < frames - 24; }

TEST(Generator, WavingLooksLikeWaving) {
  for (int subject = 1; subject <= 8; ++subject) {
    SubjectStyle st = SubjectStyleFor(subject, SkeletonMotion::kWaving);
    GeneratedClip g = GenerateSkeletonClip(Nao(), Clean(Options(SkeletonMotion::kWaving, subject, 9, 120)));
    CalibratedClip cal = CalibrateClip(ExtractMainBody(g.clip));
    for (bool right : {true, false}) {
      const bool moving = right ? st.arms != MovingArms::kLeft : st.arms != MovingArms::kRight;
      const int sh = right ? kNtuRightShoulder : kNtuLeftShoulder, el = right ? kNtuRightElbow : kNtuLeftElbow,
                wr = right ? kNtuRightWrist : kNtuLeftWrist;
      std::vector<double> sway;
      for (const SkeletonFrame& f : cal.frames) {
        if (!InMotion(f.frame, 120)) continue;
        const Eigen::Vector3d s = P(f.joints, sh), e = P(f.joints, el), w = P(f.joints, wr);
        if (moving) {
          EXPECT_GT(w.z(), s.z() + 0.05) << "subject " << subject << ": hand up";
          EXPECT_GT(w.z(), e.z() + 0.1) << "subject " << subject << ": forearm up";
          EXPECT_GT(std::abs(e.y()), std::abs(s.y())) << "elbow out to the side";
          sway.push_back(w.y() - e.y());
        } else {
          EXPECT_LT(w.z(), s.z() - 0.3) << "subject " << subject << ": the other arm hangs";
        }
      }
      if (!moving) continue;
      ASSERT_GT(sway.size(), 60u);
      // the forearm swings side to side: count crossings of its mean position
      double mean = 0;
      for (double v : sway) mean += v / double(sway.size());
      int crossings = 0;
      for (size_t i = 1; i < sway.size(); ++i) crossings += (sway[i - 1] - mean) * (sway[i] - mean) < 0;
      const double swings = 2.0 * st.frequency_hz * (sway.size() / 30.0);  // half periods in the window
      EXPECT_GE(crossings, int(swings) - 2) << "subject " << subject;
      const auto [lo, hi] = std::minmax_element(sway.begin(), sway.end());
      EXPECT_GT(*hi - *lo, 0.08) << "subject " << subject << ": swing amplitude";
    }
  }
}

TEST(Generator, SalutingLooksLikeSaluting) {
  for (int subject = 1; subject <= 8; ++subject) {
    GeneratedClip g = GenerateSkeletonClip(Nao(), Clean(Options(SkeletonMotion::kSaluting, subject, 9, 120)));
    CalibratedClip cal = CalibrateClip(ExtractMainBody(g.clip));
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
    for (const SkeletonFrame& f : cal.frames) {
      const auto& j = f.joints;
      if (InMotion(f.frame, 120)) {
        EXPECT_GT(P(j, kNtuRightWrist).z(), P(j, kNtuRightShoulder).z() + 0.1) << "right hand raised";
        EXPECT_GT(P(j, kNtuRightWrist).y(), P(j, kNtuRightElbow).y() + 0.05) << "forearm turned in";
        // the NAO's elbow bends 88° at most, a person's more: the hand is by the head, not on it
        EXPECT_LT((P(j, kNtuRightHandTip) - P(j, kNtuHead)).norm(), 0.32) << "hand near the head";
        EXPECT_GT(P(j, kNtuRightHandTip).z(), P(j, kNtuHead).z() - 0.05) << "hand up at the head";
        lo = lo.cwiseMin(P(j, kNtuRightWrist));
        hi = hi.cwiseMax(P(j, kNtuRightWrist));
      }
      EXPECT_LT(P(j, kNtuLeftWrist).z(), P(j, kNtuLeftShoulder).z() - 0.3) << "left arm hangs";
    }
    EXPECT_LT((hi - lo).maxCoeff(), 0.03) << "subject " << subject << ": the salute is held";
    // at rest at the start and the end, the hand is down
    EXPECT_LT(P(cal.frames.front().joints, kNtuRightWrist).z(), -0.05);
    EXPECT_LT(P(cal.frames.back().joints, kNtuRightWrist).z(), -0.05);
    // the teacher turns the right wrist (what the skeleton cannot show)
    EXPECT_GT(g.teacher(60, kRWristYaw), 1.0);
  }
}

TEST(Generator, BundledClipsAreWhatTheReadmeCommandsGenerate) {
  struct Bundled {
    const char* name;
    SkeletonMotion motion;
    int subject;
    uint64_t seed;
  };
  const Bundled clips[] = {{"waving_s04", SkeletonMotion::kWaving, 4, 1},
                           {"waving_s01", SkeletonMotion::kWaving, 1, 2},
                           {"saluting_s02", SkeletonMotion::kSaluting, 2, 3},
                           {"saluting_s03", SkeletonMotion::kSaluting, 3, 4}};
  const std::string dir = std::string(TB_ASSETS_DIR) + "/skeletons/";
  for (const Bundled& b : clips) {
    GeneratedClip g = GenerateSkeletonClip(Nao(), Options(b.motion, b.subject, b.seed, 60));
    EXPECT_EQ(FormatNtuSkeleton(g.clip), ReadFile(dir + b.name + ".skeleton")) << b.name;
    Eigen::MatrixXd m(g.teacher.rows(), 11);
    for (int r = 0; r < m.rows(); ++r) {
      m(r, 0) = r;
      m.row(r).tail(10) = g.teacher.row(r);
    }
    EXPECT_EQ(FormatCsv(TeacherCsvHeader(), m, 10), ReadFile(dir + b.name + "_teacher.csv")) << b.name;
  }
}

TEST(Generator, BadOptionsNameTheOption) {
  auto err = [](SkeletonGeneratorOptions o) {
    try {
      GenerateSkeletonClip(Nao(), o);
    } catch (const UserError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  SkeletonGeneratorOptions o;
  o.frames = 0;
  EXPECT_EQ(err(o), "--frames: expected at least 1 frame, got 0");
  o = SkeletonGeneratorOptions();
  o.subject = 0;
  EXPECT_EQ(err(o), "--subject: expected a subject number >= 1, got 0");
  o = SkeletonGeneratorOptions();
  o.jitter_m = std::nan("");
  EXPECT_EQ(err(o), "--jitter: expected 0 <= jitter < 0.5 m");
  o = SkeletonGeneratorOptions();
  o.glitch_rate = 2;
  EXPECT_EQ(err(o).substr(0, 14), "--glitch-rate:");
  o = SkeletonGeneratorOptions();
  o.frames = 1;  // one frame is fine
  EXPECT_EQ(err(o), "(no error)");
  EXPECT_EQ(ParseSkeletonMotion("saluting", "--motion"), SkeletonMotion::kSaluting);
  try {
    ParseSkeletonMotion("dance", "--motion");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_STREQ(e.what(), "--motion: expected waving or saluting, got 'dance'");
  }
}

TEST(Generator, TeacherCsvHasFrameThenTheTenJoints) {
  std::vector<std::string> h = TeacherCsvHeader();
  ASSERT_EQ(h.size(), 11u);
  EXPECT_EQ(h[0], "frame");
  for (int i = 0; i < kNaoArmJointCount; ++i) EXPECT_EQ(h[size_t(i + 1)], kNaoArmJointNames[size_t(i)]);
}

}  // namespace
}  // namespace tb
