#include "engine/workflows/teachme/rewards.h"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include <gtest/gtest.h>

#include "engine/model/urdf_loader.h"
#include "engine/skeleton/calibration.h"
#include "engine/skeleton/generator.h"
#include "tests/common/alloc_counter.h"

namespace tb {
namespace {

constexpr double kPi = 3.14159265358979323846;

const RobotModel& Nao() {
  static const RobotModel model = LoadUrdf(std::string(TB_ASSETS_DIR) + "/robots/nao/nao_upper.urdf");
  return model;
}

Eigen::VectorXd SomePose() {
  Eigen::VectorXd q(kNaoArmJointCount);
  q << 0.4, 0.3, -0.8, -1.0, 0.2, -0.6, -0.9, 1.4, 1.1, 0.9;
  return q;
}

// A human-sized calibrated skeleton whose four arm segments point along
// `dirs` (ur, lr, ul, ll), other joints anywhere.
SkeletonJoints SkeletonAlong(const std::array<Eigen::Vector3d, kArmSegmentCount>& dirs) {
  SkeletonJoints s;
  for (int j = 0; j < kNtuJointCount; ++j) s[size_t(j)] = Eigen::Vector3d(0.01 * j, -0.02 * j, 0.03 * j);
  auto at = [&s](int ntu) -> Eigen::Vector3d& { return s[size_t(NtuIndex(ntu))]; };
  at(kNtuRightShoulder) = Eigen::Vector3d(0.0, -0.17, 0.18);
  at(kNtuRightElbow) = at(kNtuRightShoulder) + 0.28 * dirs[kUpperRight].normalized();
  at(kNtuRightWrist) = at(kNtuRightElbow) + 0.25 * dirs[kLowerRight].normalized();
  at(kNtuLeftShoulder) = Eigen::Vector3d(0.0, 0.17, 0.18);
  at(kNtuLeftElbow) = at(kNtuLeftShoulder) + 0.27 * dirs[kUpperLeft].normalized();
  at(kNtuLeftWrist) = at(kNtuLeftElbow) + 0.24 * dirs[kLowerLeft].normalized();
  return s;
}

std::array<Eigen::Vector3d, kArmSegmentCount> NaoSegments(const Eigen::VectorXd& q) {
  NaoArmKinematics k(Nao());
  std::array<Eigen::Vector3d, kArmSegmentCount> w;
  k.armSegments(q, w);
  return w;
}

TEST(SegmentAngle, HandCases) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY();
  EXPECT_DOUBLE_EQ(SegmentAngle(x, 3.0 * x), 0.0);
  EXPECT_DOUBLE_EQ(SegmentAngle(x, y), kPi / 2);
  EXPECT_DOUBLE_EQ(SegmentAngle(x, -2.0 * x), kPi);
  EXPECT_DOUBLE_EQ(SegmentAngle(x, x + y), kPi / 4);
  // tiny angles stay exact (acos of the cosine would give 0)
  EXPECT_NEAR(SegmentAngle(x, Eigen::Vector3d(1, 1e-9, 0)), 1e-9, 1e-22);
  EXPECT_DOUBLE_EQ(SegmentAngle(Eigen::Vector3d::Zero(), x), kPi);
}

TEST(Lp2, IdenticalSegmentsGiveOne) {
  Lp2Reward reward(Nao());
  const Eigen::VectorXd q = SomePose();
  Lp2Result r = reward.evaluate(SkeletonAlong(NaoSegments(q)), q);
  EXPECT_NEAR(r.L_p2, 1.0, 1e-12);
  for (double d : r.delta_rad) EXPECT_NEAR(d, 0.0, 1e-7);
  EXPECT_EQ(r.clamped_joints, 0u);
  EXPECT_EQ(r.degenerate_segments, 0u);
}

TEST(Lp2, NinetyDegreesInOneSegmentGivesThreePlusExpMinusPiOverFour) {
  Lp2Reward reward(Nao());
  const Eigen::VectorXd q = SomePose();
  for (int s = 0; s < kArmSegmentCount; ++s) {
    std::array<Eigen::Vector3d, kArmSegmentCount> dirs = NaoSegments(q);
    const Eigen::Vector3d axis = dirs[size_t(s)].cross(Eigen::Vector3d(0.3, -0.5, 0.8)).normalized();
    dirs[size_t(s)] = Eigen::AngleAxisd(kPi / 2, axis) * dirs[size_t(s)];
    Lp2Result r = reward.evaluate(SkeletonAlong(dirs), q);
    EXPECT_NEAR(r.L_p2, (3.0 + std::exp(-kPi)) / 4.0, 1e-12) << kArmSegmentNames[size_t(s)];
    for (int t = 0; t < kArmSegmentCount; ++t)
      EXPECT_NEAR(r.delta_rad[size_t(t)], t == s ? kPi / 2 : 0.0, 1e-7) << kArmSegmentNames[size_t(t)];
  }
  // the opposite way: exp(-2 pi)
  std::array<Eigen::Vector3d, kArmSegmentCount> dirs = NaoSegments(q);
  dirs[kLowerRight] = -dirs[kLowerRight];
  EXPECT_NEAR(reward.evaluate(SkeletonAlong(dirs), q).L_p2, (3.0 + std::exp(-2 * kPi)) / 4.0, 1e-12);
}

TEST(Lp2, ArmsHangingAgainstAStraightDownSkeletonByHand) {
  // ShoulderPitch pi/2: the NAO's upper arm is (0, ±0.015, -0.105) (URDF
  // offsets), so against a skeleton with arms straight down each upper arm is
  // off by atan(0.015 / 0.105); forearms with ElbowRoll ±0.0349 (its limit
  // nearest 0) and yaw 0 are off by that roll
  Eigen::VectorXd q = Eigen::VectorXd::Zero(kNaoArmJointCount);
  q[kLShoulderPitch] = q[kRShoulderPitch] = kPi / 2;
  q[kLElbowRoll] = -0.0349066;
  q[kRElbowRoll] = 0.0349066;
  const Eigen::Vector3d down(0, 0, -1);
  Lp2Reward reward(Nao());
  Lp2Result r = reward.evaluate(SkeletonAlong({down, down, down, down}), q);
  const double du = std::atan2(0.015, 0.105);
  EXPECT_NEAR(du, 0.14189705460416394, 1e-15);  // the URDF's own bicep angle
  EXPECT_NEAR(r.delta_rad[kUpperLeft], du, 1e-12);
  EXPECT_NEAR(r.delta_rad[kUpperRight], du, 1e-12);
  EXPECT_NEAR(r.delta_rad[kLowerLeft], 0.0349066, 1e-12);
  EXPECT_NEAR(r.delta_rad[kLowerRight], 0.0349066, 1e-12);
  EXPECT_NEAR(r.L_p2, (std::exp(-2 * du) + std::exp(-2 * 0.0349066)) / 2.0, 1e-12);
  EXPECT_EQ(r.clamped_joints, 0u);
}

TEST(Lp2, JointsOutsideTheLimitsAreClampedBeforeFkAndReported) {
  Lp2Reward reward(Nao());
  const SkeletonJoints s = SkeletonAlong(NaoSegments(SomePose()));
  Eigen::VectorXd q = SomePose(), q_limit = SomePose();
  q[kLShoulderRoll] = 2.5;
  q[kRElbowRoll] = -1.0;
  q_limit[kLShoulderRoll] = 1.32645;
  q_limit[kRElbowRoll] = 0.0349066;
  Lp2Result r = reward.evaluate(s, q), at_limit = reward.evaluate(s, q_limit);
  EXPECT_EQ(r.clamped_joints, (1u << kLShoulderRoll) | (1u << kRElbowRoll));
  EXPECT_EQ(at_limit.clamped_joints, 0u);
  EXPECT_EQ(r.L_p2, at_limit.L_p2);
  EXPECT_EQ(r.delta_rad, at_limit.delta_rad);
}

TEST(Lp2, ZeroLengthSkeletonSegmentCountsAsPi) {
  Lp2Reward reward(Nao());
  const Eigen::VectorXd q = SomePose();
  SkeletonJoints s = SkeletonAlong(NaoSegments(q));
  s[size_t(NtuIndex(kNtuLeftElbow))] = s[size_t(NtuIndex(kNtuLeftShoulder))];
  s[size_t(NtuIndex(kNtuLeftWrist))] = s[size_t(NtuIndex(kNtuLeftElbow))] + 0.24 * NaoSegments(q)[kLowerLeft].normalized();
  Lp2Result r = reward.evaluate(s, q);
  EXPECT_EQ(r.degenerate_segments, 1u << kUpperLeft);
  EXPECT_DOUBLE_EQ(r.delta_rad[kUpperLeft], kPi);
  EXPECT_NEAR(r.L_p2, (3.0 + std::exp(-2 * kPi)) / 4.0, 1e-12);
}

TEST(Lp2, EvaluateDoesNotAllocate) {
  Lp2Reward reward(Nao());
  const Eigen::VectorXd q = SomePose();
  const SkeletonJoints s = SkeletonAlong(NaoSegments(q));
  double sum = reward.evaluate(s, q).L_p2;  // warm up
  int64_t allocations = 0;
  {
    testing_util::AllocationCounter counter;
    for (int i = 0; i < 100; ++i) sum += reward.evaluate(s, q).L_p2;
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_NEAR(sum, 101.0, 1e-9);
}

// The generator lays the person's arms along the NAO's FK segments, so a
// clean clip scores 1 against its teacher poses up to rounding, and 1 cm of
// jitter costs about 0.05 rad per segment.
TEST(Lp2, GeneratedSkeletonAgainstItsTeacherPose) {
  Lp2Reward reward(Nao());
  for (SkeletonMotion m : {SkeletonMotion::kWaving, SkeletonMotion::kSaluting})
    for (int subject = 1; subject <= 6; ++subject) {
      SkeletonGeneratorOptions o;
      o.motion = m;
      o.subject = subject;
      o.seed = uint64_t(20 + subject);
      o.frames = 90;
      GeneratedClip noisy = GenerateSkeletonClip(Nao(), o);
      o.jitter_m = o.glitch_rate = o.passer_by_probability = o.empty_start_probability = 0;
      GeneratedClip clean = GenerateSkeletonClip(Nao(), o);
      for (const GeneratedClip* g : {&clean, &noisy}) {
        CalibratedClip cal = CalibrateClip(ExtractMainBody(g->clip));
        double sum = 0;
        for (const SkeletonFrame& f : cal.frames) {
          Lp2Result r = reward.evaluate(f.joints, g->teacher.row(f.frame).transpose());
          EXPECT_EQ(r.clamped_joints, 0u);
          if (g == &clean) {
            EXPECT_GT(r.L_p2, 1.0 - 1e-12) << "frame " << f.frame;
          }
          sum += r.L_p2;
        }
        if (g == &noisy) {
          EXPECT_GT(sum / double(cal.frames.size()), 0.85) << SkeletonMotionName(m) << " " << subject;
        }
      }
    }
}

TEST(Lp3, HandComputedValues) {
  Eigen::VectorXd gt = SomePose(), x = SomePose();
  EXPECT_DOUBLE_EQ(RewardLp3(x, gt), 1.0);
  x[0] += 0.3;
  x[7] -= 0.4;  // error norm 0.5
  EXPECT_NEAR(RewardLp3(x, gt), std::exp(-1.0), 1e-15);
  x = gt.array() + 0.1;  // 0.1 on every joint: norm 0.1 sqrt(10)
  EXPECT_NEAR(RewardLp3(x, gt), std::exp(-0.2 * std::sqrt(10.0)), 1e-15);
  // the wrist yaw alone off by 1 rad
  x = gt;
  x[kRWristYaw] += 1.0;
  EXPECT_NEAR(RewardLp3(x, gt), std::exp(-2.0), 1e-15);
  EXPECT_THROW(RewardLp3(Eigen::VectorXd::Zero(9), gt), std::invalid_argument);
}

}  // namespace
}  // namespace tb
