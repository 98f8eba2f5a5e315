#include "engine/workflows/ami/fist_bump.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/motion/sodtw.h"
#include "engine/workflows/ami/multijoint.h"

namespace tb {
namespace {

double Range(const Eigen::VectorXd& x) { return x.maxCoeff() - x.minCoeff(); }

// The reference's ranges are Multi-Joint AMI, n.d., Table I's weights (rad), so its range
// weights keep alpha and gamma only (the paper's dominant joints), and the
// motion stays inside Zeno's URDF limits (assets/robots/zeno/zeno_arm.urdf).
TEST(FistBump, ReferenceRangesAreTableOneAndWithinZenosLimits) {
  const double table_one[4] = {0.795548411, 0.048682412, 0.131227326, 0.852457816};  // alpha, beta, theta, gamma
  const double lower[4] = {-0.785, -0.175, -1.571, 0.0}, upper[4] = {2.617, 1.745, 1.571, 2.094};
  for (int m = 0; m < 3; ++m) {
    const FourierMotion ref = FistBumpReference(static_cast<FistBumpSpeed>(m), 2000);
    const Eigen::MatrixXd x = ref.sample();
    for (int j = 0; j < 4; ++j) {
      EXPECT_NEAR(Range(x.col(j)), table_one[j], 0.006) << "joint " << j;
      EXPECT_GT(x.col(j).minCoeff(), lower[j]);
      EXPECT_LT(x.col(j).maxCoeff(), upper[j]);
    }
    EXPECT_NEAR(ref.joints[0].series.w, 2 * M_PI / FistBumpCycleSamples(static_cast<FistBumpSpeed>(m)), 1e-15);
  }
  const Eigen::VectorXd k = FistBumpWeights();
  // shares of the total range 1.828: alpha 0.435, gamma 0.466 kept; beta 0.027, theta 0.072 out
  EXPECT_NEAR(k[0], 0.7955 / (0.7955 + 0.8525), 0.005);
  EXPECT_EQ(k[1], 0.0);
  EXPECT_EQ(k[2], 0.0);
  EXPECT_NEAR(k[3], 0.8525 / (0.7955 + 0.8525), 0.005);
  EXPECT_EQ(FistBumpCycleSamples(FistBumpSpeed::kNormal), 60);
}

TEST(FistBump, FifteenSubjectsTenTrainFiveTestDeterministic) {
  const auto a = FistBumpSubjects(1), b = FistBumpSubjects(1), c = FistBumpSubjects(2);
  ASSERT_EQ(a.size(), 15u);
  int train = 0;
  for (const auto& s : a) train += s.train;
  EXPECT_EQ(train, 10);
  EXPECT_TRUE(a[9].train);
  EXPECT_FALSE(a[10].train);
  const JointRecording ra = GenerateFistBump(a[3], FistBumpSpeed::kSlow), rb = GenerateFistBump(b[3], FistBumpSpeed::kSlow);
  const JointRecording rc = GenerateFistBump(c[3], FistBumpSpeed::kSlow);
  EXPECT_EQ(ra.angles, rb.angles);
  EXPECT_NE(ra.angles, rc.angles);
  EXPECT_EQ(ra.joints.size(), 4u);
  EXPECT_EQ(ra.samples(), kFistBumpRecordingSamples);
}

// A deliberate variation shows in the recording: a 1.2x range, a 0.8x speed.
TEST(FistBump, VariationsChangeRangeAndSpeed) {
  const FistBumpSubject s = FistBumpSubjects()[11];
  const JointRecording base = GenerateFistBump(s, FistBumpSpeed::kNormal);
  const JointRecording big = GenerateFistBump(s, FistBumpSpeed::kNormal, 1.2, 1.0);
  const JointRecording slow = GenerateFistBump(s, FistBumpSpeed::kNormal, 1.0, 0.8);
  const Eigen::VectorXd f0 = GruInputFeatures(base.angles, 3, "base"), f1 = GruInputFeatures(big.angles, 3, "big");
  const Eigen::VectorXd f2 = GruInputFeatures(slow.angles, 3, "slow");
  EXPECT_NEAR(f1[12] / f0[12], 1.2, 0.03);  // gamma's range
  EXPECT_NEAR(FeatureFrequency(f2, 4) / FeatureFrequency(f0, 4), 0.8, 0.02);
}

// Fig. 7: resampling a sinusoid at f gives the sinusoid at f times its
// frequency (linear interpolation error only); amplitude scaled about the mean.
TEST(FistBump, ResampleIsOverAndUndersamplingAboutTheMean) {
  const int n = 400;
  Eigen::MatrixXd x(n, 1);
  const double w = 2 * M_PI / 60;
  for (int i = 0; i < n; ++i) x(i, 0) = 0.5 + 0.3 * std::sin(w * i);
  const double mean = x.col(0).mean();
  for (double f : {0.8, 1.25}) {
    const Eigen::MatrixXd y = ResampleMotion(x, f, 1.2, 180);
    for (int i = 0; i < 180; ++i)
      EXPECT_NEAR(y(i, 0), mean + 1.2 * (0.5 + 0.3 * std::sin(w * f * i) - mean), 1.2 * 0.3 * w * w / 8 + 1e-12);
  }
  EXPECT_THROW(ResampleMotion(x.topRows(100), 1.25, 1.0, 180), UserError);
  EXPECT_THROW(ResampleMotion(x, 0.0, 1.0, 180), UserError);
  EXPECT_EQ(TableThreeVariations().size(), 5u);
  EXPECT_EQ(TrainingVariations().size(), 9u);
}

// Multi-Joint AMI, n.d., Table II's ordering on the generated subjects: fast < normal < slow
// (the paper: 19.21, 32.46, 70.07). Our costs are rad summed over a DTW path
// (the paper does not give its units), so the ordering is what is compared.
TEST(FistBump, SodtwCostsOrderFastNormalSlowAsTableTwo) {
  const std::vector<FistBumpModeCost> t = FistBumpTableTwo();
  ASSERT_EQ(t.size(), 3u);
  const FistBumpModeCost &slow = t[0], &normal = t[1], &fast = t[2];
  EXPECT_DOUBLE_EQ(slow.paper_mean, 70.07);
  EXPECT_DOUBLE_EQ(normal.paper_mean, 32.46);
  EXPECT_DOUBLE_EQ(fast.paper_mean, 19.21);
  EXPECT_LT(fast.mean, normal.mean);
  EXPECT_LT(normal.mean, slow.mean);
  // and apart by more than their spread, as the paper's are
  EXPECT_GT(slow.mean - normal.mean, slow.std + normal.std);
  int ordered = 0;
  for (size_t k = 0; k < 15; ++k) ordered += slow.costs[k] > normal.costs[k] && normal.costs[k] > fast.costs[k];
  EXPECT_EQ(ordered, 15) << "subjects whose own costs order fast < normal < slow";
}

}  // namespace
}  // namespace tb
