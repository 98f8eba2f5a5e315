#include "engine/motion/trajectory.h"

#include <gtest/gtest.h>

#include "engine/core/error.h"

namespace tb {
namespace {

// The central formula is exact for quadratics even on an uneven grid:
// x = 3t^2 - t + 2 -> x' = 6t - 1 at interior samples.
TEST(Trajectory, CentralDifferenceIsExactForQuadraticsOnUnevenGrid) {
  Eigen::VectorXd t(5);
  t << 0.0, 0.1, 0.35, 0.4, 1.0;
  Eigen::MatrixXd x(5, 1);
  for (int k = 0; k < 5; ++k) x(k, 0) = 3 * t[k] * t[k] - t[k] + 2;
  Eigen::MatrixXd d(5, 1);
  centralDifference(t, x, d);
  for (int k = 1; k < 4; ++k) EXPECT_NEAR(d(k, 0), 6 * t[k] - 1, 1e-12) << k;
  // ends: one-sided slopes of the first / last interval.
  EXPECT_NEAR(d(0, 0), (x(1, 0) - x(0, 0)) / 0.1, 1e-12);
  EXPECT_NEAR(d(4, 0), (x(4, 0) - x(3, 0)) / 0.6, 1e-12);
}

TEST(Trajectory, BackwardDifferenceIsRosStyle) {
  Eigen::VectorXd t(3);
  t << 0.0, 0.5, 1.0;
  Eigen::MatrixXd x(3, 2);
  x << 0, 1, 0.2, 1, 1.0, 0;
  Eigen::MatrixXd d(3, 2);
  backwardDifference(t, x, d);
  EXPECT_EQ(d(0, 0), 0.0);
  EXPECT_DOUBLE_EQ(d(1, 0), 0.4);
  EXPECT_DOUBLE_EQ(d(2, 0), 1.6);
  EXPECT_DOUBLE_EQ(d(2, 1), -2.0);
}

TEST(Trajectory, ValidateNamesTheBadSample) {
  Trajectory t{Eigen::Vector3d(0, 1, 2), Eigen::MatrixXd::Zero(3, 1)};
  t.positions(1, 0) = std::nan("");
  try {
    validateTrajectory(t, "demo");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_STREQ(e.what(), "demo: sample 1 (t=1): position is not finite");
  }
  Trajectory mismatch{Eigen::Vector3d(0, 1, 2), Eigen::MatrixXd::Zero(2, 1)};
  EXPECT_THROW(validateTrajectory(mismatch, "demo"), UserError);
}

}  // namespace
}  // namespace tb
