// The synthetic NAO reference motions: the paper's counts and patterns, inside
// the limits, and spanning the poses the generator's teachers give (wrist yaw
// included), which phase 3 needs to reach them through psi_r.
#include "engine/workflows/teachme/reference_motions.h"

#include <cstdio>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/workflows/teachme/datasets.h"
#include "tests/engine/workflows/teachme/teachme_test_util.h"

namespace tb {
namespace {

TEST(NaoReferenceMotions, CountsPatternsAndLimits) {
  const NaoArmKinematics nao(TestNao());
  NaoReferenceOptions o;  // the paper's 20k + 10k
  const NaoReferenceSet r = GenerateNaoReferenceMotions(nao, o);
  ASSERT_EQ(r.poses.rows(), 30000);
  EXPECT_EQ(r.waving_rows.size(), 20000u);
  EXPECT_EQ(r.saluting_rows.size(), 10000u);
  int per_pattern[kNaoReferencePatternCount] = {};
  for (NaoReferencePattern p : r.pattern) ++per_pattern[int(p)];
  for (int p = 0; p < 4; ++p) EXPECT_EQ(per_pattern[p], 5000) << NaoReferencePatternName(NaoReferencePattern(p));
  for (int p = 4; p < 6; ++p) EXPECT_EQ(per_pattern[p], 5000) << NaoReferencePatternName(NaoReferencePattern(p));
  for (int j = 0; j < kNaoArmJointCount; ++j) {
    EXPECT_GE(r.poses.col(j).minCoeff(), nao.lower()[j] + 0.01 - 1e-12) << kNaoArmJointNames[size_t(j)];
    EXPECT_LE(r.poses.col(j).maxCoeff(), nao.upper()[j] - 0.01 + 1e-12) << kNaoArmJointNames[size_t(j)];
  }
}

TEST(NaoReferenceMotions, SameOptionsSameFrames) {
  const NaoArmKinematics nao(TestNao());
  NaoReferenceOptions o;
  o.waving_frames = 300;
  o.saluting_frames = 200;
  EXPECT_EQ(GenerateNaoReferenceMotions(nao, o).poses, GenerateNaoReferenceMotions(nao, o).poses);
  NaoReferenceOptions other = o;
  other.seed = 2;
  EXPECT_NE(GenerateNaoReferenceMotions(nao, other).poses, GenerateNaoReferenceMotions(nao, o).poses);
}

// Every teacher pose of held-out generated frames has a reference frame nearby:
// the nearest one (10-joint Euclidean) within 0.3 rad on average and never
// beyond 0.5 rad, where a waving and a saluting teacher pose lie about 2 rad apart
// (checked here too); and per joint the references cover the teachers' range,
// the wrist yaws in particular.
TEST(NaoReferenceMotions, SpanTheTeachersPoses) {
  const NaoArmKinematics nao(TestNao());
  const NaoReferenceSet r = GenerateNaoReferenceMotions(nao, NaoReferenceOptions{});
  GeneratedFrameSetOptions g;
  g.frames_per_class = 300;
  g.first_subject = TeachMeSubjects::kEvalFirst;
  g.subjects = TeachMeSubjects::kEvalCount;
  g.stride = 5;
  const SkeletonFrameSet set = GenerateFrameSet(TestNao(), g);
  double worst = 0.0, sum = 0.0;
  for (int i = 0; i < set.rows(); ++i) {
    const double nearest = (r.poses.rowwise() - set.teacher.row(i)).rowwise().norm().minCoeff();
    worst = std::max(worst, nearest);
    sum += nearest;
  }
  EXPECT_LT(sum / set.rows(), 0.3);
  EXPECT_LT(worst, 0.5);
  const std::vector<int> w = set.rowsOf(SkeletonMotion::kWaving), s = set.rowsOf(SkeletonMotion::kSaluting);
  double apart = 0.0;
  for (size_t k = 0; k < 50; ++k) apart += (set.teacher.row(w[k * 5]) - set.teacher.row(s[k * 5])).norm() / 50;
  EXPECT_GT(apart, 1.5);
  std::printf("nearest reference: mean %.3f, worst %.3f rad; waving to saluting %.3f rad\n", sum / set.rows(), worst,
              apart);
  for (int j = 0; j < kNaoArmJointCount; ++j) {
    EXPECT_LE(r.poses.col(j).minCoeff(), set.teacher.col(j).minCoeff()) << kNaoArmJointNames[size_t(j)];
    EXPECT_GE(r.poses.col(j).maxCoeff(), set.teacher.col(j).maxCoeff()) << kNaoArmJointNames[size_t(j)];
  }
}

TEST(NaoReferenceMotions, BadCountsAreUserErrors) {
  const NaoArmKinematics nao(TestNao());
  NaoReferenceOptions o;
  o.waving_frames = 0;
  EXPECT_THROW(GenerateNaoReferenceMotions(nao, o), UserError);
  o = NaoReferenceOptions{};
  o.noise_rad = -1;
  EXPECT_THROW(GenerateNaoReferenceMotions(nao, o), UserError);
}

}  // namespace
}  // namespace tb
