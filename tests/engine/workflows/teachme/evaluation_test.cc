// The evaluation's numbers on hand-computed cases: clean generated frames
// predicted exactly by their teacher poses, then with a known wrist-yaw error.
#include "engine/workflows/teachme/evaluation.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/skeleton/calibration.h"
#include "tests/engine/workflows/teachme/teachme_test_util.h"

namespace tb {
namespace {

// Clean clips (no jitter, glitches, passers-by): the skeleton's arm segments are
// parallel to the NAO's at the teacher pose by construction (generator.h).
SkeletonFrameSet CleanFrames() {
  SkeletonFrameSet set;
  for (SkeletonMotion m : {SkeletonMotion::kWaving, SkeletonMotion::kSaluting}) {
    SkeletonGeneratorOptions g;
    g.motion = m;
    g.frames = 30;
    g.subject = 3;
    g.jitter_m = 0;
    g.glitch_rate = 0;
    g.passer_by_probability = 0;
    g.empty_start_probability = 0;
    const GeneratedClip clip = GenerateSkeletonClip(TestNao(), g);
    const SkeletonClip kept = ExtractMainBody(clip.clip);
    set.clips.push_back(SkeletonMotionName(m));
    for (const SkeletonFrame& f : kept.frames) {
      SkeletonJoints c;
      EXPECT_EQ(CalibrateSkeleton(f.joints, c), CalibrationStatus::kOk);
      const Eigen::VectorXd t = clip.teacher.row(f.frame).transpose();
      set.add(c, &t, m, int(set.clips.size()) - 1, f.frame);
    }
  }
  set.features.conservativeResize(set.rows(), kSkeletonFeatureCount);
  set.teacher.conservativeResize(set.rows(), kNaoArmJointCount);
  return set;
}

TEST(TeachMeEvaluation, TeacherPosesScoreOneAndNoError) {
  const SkeletonFrameSet set = CleanFrames();
  Lp2Reward reward(TestNao());
  const TeachMeEvaluation e = EvaluatePoses(set, set.teacher, reward);
  EXPECT_TRUE(e.has_teacher);
  EXPECT_EQ(e.all.frames, 60);
  EXPECT_EQ(e.waving.frames, 30);
  EXPECT_EQ(e.saluting.frames, 30);
  EXPECT_NEAR(e.all.L_p2, 1.0, 1e-6);
  EXPECT_NEAR(e.all.L_p3, 1.0, 1e-12);
  EXPECT_NEAR(e.all.teacher_error_rad, 0.0, 1e-12);
  EXPECT_NEAR(e.all.wrist_yaw_error_rad, 0.0, 1e-12);
  EXPECT_EQ(e.all.clamped_fraction, 0.0);
}

// +0.5 rad on the right wrist yaw alone: the wrist point does not move (it is the
// WristYaw child's origin), so L_p2 stays 1; the mean joint error is 0.5 / 10,
// the wrist error (mean over both wrists) 0.25 and L_p3 = exp(-2 * 0.5).
TEST(TeachMeEvaluation, AWristYawErrorIsInvisibleToLp2) {
  const SkeletonFrameSet set = CleanFrames();
  Lp2Reward reward(TestNao());
  Eigen::MatrixXd poses = set.teacher;
  poses.col(kRWristYaw).array() -= 0.5;  // teacher wrists are >= 0.75 - 0.25 - ... inside the limits
  const TeachMeEvaluation e = EvaluatePoses(set, poses, reward);
  EXPECT_NEAR(e.all.L_p2, 1.0, 1e-6);
  EXPECT_NEAR(e.all.teacher_error_rad, 0.05, 1e-12);
  EXPECT_NEAR(e.all.wrist_yaw_error_rad, 0.25, 1e-12);
  EXPECT_NEAR(e.all.L_p3, std::exp(-1.0), 1e-12);
}

// Beyond the limit the robot stops at it: the teacher error counts the clamped
// pose, L_p3 the decoded one (eq. 4 has no clamp).
TEST(TeachMeEvaluation, TeacherErrorUsesTheClampedPose) {
  SkeletonFrameSet set = CleanFrames().subset({0});
  Lp2Reward reward(TestNao());
  const double upper = reward.kinematics().upper()[kLWristYaw];
  set.teacher(0, kLWristYaw) = upper - 0.2;
  Eigen::MatrixXd poses = set.teacher;
  poses(0, kLWristYaw) = upper + 1.0;
  const TeachMeEvaluation e = EvaluatePoses(set, poses, reward);
  EXPECT_NEAR(e.all.teacher_error_rad, 0.2 / 10, 1e-12);
  EXPECT_NEAR(e.all.wrist_yaw_error_rad, 0.1, 1e-12);
  EXPECT_NEAR(e.all.L_p3, std::exp(-2.0 * 1.2), 1e-12);
  EXPECT_EQ(e.all.clamped_fraction, 1.0);
}

TEST(TeachMeEvaluation, JsonHasThePerClassTable) {
  const SkeletonFrameSet set = CleanFrames();
  Lp2Reward reward(TestNao());
  const std::string j = TeachMeEvaluationToJson(EvaluatePoses(set, set.teacher, reward));
  for (const char* key : {"\"L_p2\"", "\"L_p3\"", "\"teacher_error_rad\"", "\"wrist_yaw_error_rad\"", "\"waving\"",
                          "\"saluting\""})
    EXPECT_NE(j.find(key), std::string::npos) << key << " in " << j;
}

}  // namespace
}  // namespace tb
