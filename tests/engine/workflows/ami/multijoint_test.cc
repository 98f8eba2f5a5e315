#include "engine/workflows/ami/multijoint.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/motion/dtw.h"

namespace tb {
namespace {

// Two joints with known harmonics at w = 2 pi / 60.
Eigen::MatrixXd Motion(int n, double w, double amp = 1.0) {
  Eigen::MatrixXd x(n, 2);
  for (int i = 0; i < n; ++i) {
    x(i, 0) = 0.3 + amp * (0.2 * std::cos(w * i) + 0.05 * std::sin(2 * w * i));
    x(i, 1) = 1.0 + amp * (0.4 * std::sin(w * i) + 0.1 * std::cos(3 * w * i));
  }
  return x;
}

TEST(GruInputFeatures, AmplitudesFrequencyAndRangeOfAKnownMotion) {
  const double w = 2 * M_PI / 60;
  const Eigen::MatrixXd x = Motion(180, w);
  const Eigen::VectorXd f = GruInputFeatures(x, 1, "test");
  ASSERT_EQ(f.size(), GruFeatureCount(2));
  EXPECT_NEAR(f[0], 0.2, 1e-9);
  EXPECT_NEAR(f[1], 0.05, 1e-9);
  EXPECT_NEAR(f[2], 0.4, 1e-9);
  EXPECT_NEAR(f[3], 0.1, 1e-9);
  EXPECT_NEAR(FeatureFrequency(f, 2), w, 1e-9);
  // ranges by brute force over a fine grid
  double lo[2] = {1e9, 1e9}, hi[2] = {-1e9, -1e9};
  for (int i = 0; i < 60000; ++i) {
    const double t = i / 1000.0;
    const double v0 = 0.2 * std::cos(w * t) + 0.05 * std::sin(2 * w * t), v1 = 0.4 * std::sin(w * t) + 0.1 * std::cos(3 * w * t);
    lo[0] = std::min(lo[0], v0), hi[0] = std::max(hi[0], v0), lo[1] = std::min(lo[1], v1), hi[1] = std::max(hi[1], v1);
  }
  EXPECT_NEAR(f[5], hi[0] - lo[0], 1e-4);
  EXPECT_NEAR(f[6], hi[1] - lo[1], 1e-4);
  const Eigen::VectorXd g = ApplyFactorsToFeatures(f, 2, 1.15, 0.8);
  EXPECT_NEAR(g[0], 0.23, 1e-9);
  EXPECT_NEAR(g[4], 0.8 * w, 1e-12);
  EXPECT_NEAR(g[6], 1.15 * f[6], 1e-12);
  EXPECT_THROW(GruInputFeatures(x, 2, "test"), UserError);
}

// A person repeating the reference exactly costs 0 per cycle; an offset person's
// segment costs are eq. (2) over the batch DTWs of the same segments.
TEST(MultiJointSodtw, ExactImitationCostsNothingAndAnOffsetCostsItsShare) {
  const double w = 2 * M_PI / 60;
  const Eigen::MatrixXd ref = Motion(180, w);
  const Eigen::Vector2d kappa(0.4, 0.6);
  const MultiJointCost same = MultiJointSodtw(ref, ref, kappa, "t");
  EXPECT_EQ(same.reference_samples, 60);
  ASSERT_GE(same.segments.size(), 2u);
  for (const SodtwSegment& s : same.segments) EXPECT_NEAR(s.cost, 0.0, 1e-9);
  Eigen::MatrixXd person = ref;
  person.col(1).array() += 0.5;  // joint 1 off by 0.5 rad
  const MultiJointCost off = MultiJointSodtw(ref, person, kappa, "t");
  // the batch DTW of each segment against the cycle gives the same numbers
  for (const SodtwSegment& s : off.segments) {
    DtwWorkspace ws;
    const Eigen::MatrixXd a0 = ref.col(0).head(60), b0 = person.col(0).segment(s.start, s.length);
    const Eigen::MatrixXd a1 = ref.col(1).head(60), b1 = person.col(1).segment(s.start, s.length);
    const double d0 = Dtw(a0, b0, DtwOptions{}, ws), d1 = Dtw(a1, b1, DtwOptions{}, ws);
    EXPECT_NEAR(s.cost, 0.4 * d0 + 0.6 * d1, 1e-9);
    EXPECT_GT(d1, 1.0);
  }
}

}  // namespace
}  // namespace tb
