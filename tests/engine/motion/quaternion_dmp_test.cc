#include "engine/motion/quaternion_dmp.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/engine/motion/dmp_test_util.h"

namespace tb {
namespace {

using testing_util::angleBetween;
using testing_util::DemoRotation;
using testing_util::QuaternionDemo;

Eigen::Quaterniond rowQ(const Eigen::MatrixXd& m, Eigen::Index k) {
  return Eigen::Quaterniond(m(k, 0), m(k, 1), m(k, 2), m(k, 3));
}

TEST(QuaternionMath, LogIsHalfAngleAxisAndExpInvertsIt) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  const Eigen::Quaterniond q(Eigen::AngleAxisd(2.0, axis));
  EXPECT_LT((quaternionLog(q) - 1.0 * axis).norm(), 1e-14);
  // -q is the same rotation: same log.
  Eigen::Quaterniond mq(-q.w(), -q.x(), -q.y(), -q.z());
  EXPECT_LT((quaternionLog(mq) - 1.0 * axis).norm(), 1e-14);
  EXPECT_LT(quaternionExp(quaternionLog(q)).angularDistance(q), 1e-14);
  EXPECT_LT((quaternionLog(Eigen::Quaterniond::Identity())).norm(), 1e-300);
  // rotation error is the rotation vector from -> to (world frame).
  const Eigen::Quaterniond from(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  const Eigen::Quaterniond to = q * from;
  EXPECT_LT((rotationError(to, from) - 2.0 * axis).norm(), 1e-13);
}

TEST(QuaternionDmp, AngularVelocityOfConstantRotationIsItsRate) {
  const Eigen::Vector3d w(0.3, -0.2, 0.9);  // rad/s
  Trajectory d;
  d.times = Eigen::VectorXd::LinSpaced(11, 0.0, 1.0);
  d.positions.resize(11, 4);
  for (int k = 0; k < 11; ++k) {
    const Eigen::Quaterniond q = quaternionExp(0.5 * w * d.times[k]);
    d.positions.row(k) << q.w(), q.x(), q.y(), q.z();
  }
  const Eigen::MatrixXd omega = AngularVelocity(d.times, d.positions, ForcingMode::kGaussian);
  for (int k = 0; k < 11; ++k) EXPECT_LT((omega.row(k).transpose() - w).norm(), 1e-12);
}

// With f = 0 and a goal about one axis, the angle obeys the critically damped
// theta'' + 2 w theta' + w^2 (theta - theta_g) = 0 (w = sqrt(K)/tau):
// theta = theta_g + (theta_0 - theta_g)(1 + w t) e^{-w t}.
TEST(QuaternionDmp, ZeroForcingIsCriticallyDampedAboutTheGoalAxis) {
  const double tau = 1.0;
  const double theta_g = 1.0;
  const Eigen::Quaterniond g(Eigen::AngleAxisd(theta_g, Eigen::Vector3d::UnitZ()));
  const GaussianBases b = MakeGaussianBases(4, 1.0, kDefaultDmpAlpha);
  const QuaternionDmp dmp(DmpGains{}, Eigen::Quaterniond::Identity(), g, tau,
                          ForcingTerm::Gaussian(b, Eigen::MatrixXd::Zero(3, 4)));
  const double w = 10.0 / tau;
  auto worstError = [&](double dt) {
    QuaternionDmpState st = dmp.makeState();
    double worst = 0.0;
    const int steps = static_cast<int>(std::lround(1.5 / dt));
    for (int k = 1; k <= steps; ++k) {
      dmp.step(st, dt);
      const double t = k * dt;
      const double theta = theta_g - theta_g * (1 + w * t) * std::exp(-w * t);
      const Eigen::Quaterniond ref(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
      worst = std::max(worst, st.q.angularDistance(ref));
    }
    return worst;
  };
  const double e1 = worstError(1e-4);
  EXPECT_LT(e1, 2e-4);  // rad, Euler O(dt) error on a 1 rad turn
  EXPECT_NEAR(e1 / worstError(5e-5), 2.0, 0.05);  // first order
}

// 30 bases, dt 1 ms: within 2 mrad (0.11 deg) of the demo rotation everywhere.
TEST(QuaternionDmp, ReproducesDemoRotationWithin2mrad) {
  const Trajectory demo = QuaternionDemo();
  DmpLearnOptions o;
  o.bases = 30;
  const QuaternionDmp dmp = LearnQuaternionDmp(demo, o);
  QuaternionDmpState st = dmp.makeState();
  Eigen::MatrixXd out(demo.samples(), 4);
  dmp.rollout(st, 0.001, out);
  double worst = 0.0;
  for (Eigen::Index k = 0; k < demo.samples(); ++k) {
    worst = std::max(worst, angleBetween(rowQ(out, k), rowQ(demo.positions, k)));
  }
  EXPECT_LT(worst, 2e-3);
}

// f(s) still carries ~s * f(1) at 1.5 tau (s = 0.001): allow 0.5 % of the
// start-goal angle.
TEST(QuaternionDmp, ReachesANewGoalQuaternionAtOneAndAHalfTau) {
  const QuaternionDmp dmp = LearnQuaternionDmp(QuaternionDemo(), DmpLearnOptions{});
  const Eigen::Quaterniond start(Eigen::AngleAxisd(-0.5, Eigen::Vector3d::UnitY()));
  const Eigen::Quaterniond goal(Eigen::AngleAxisd(1.5, Eigen::Vector3d(1, 1, 0).normalized()));
  QuaternionDmpState st;
  dmp.reset(st, start, goal, 2.0);
  EXPECT_LT(st.y.angularDistance(start), 1e-15);
  for (int k = 0; k < 3000; ++k) dmp.step(st, 0.001);  // 1.5 tau
  EXPECT_LT(st.q.angularDistance(goal), 5e-3 * start.angularDistance(goal));
}

// Exp-map integration keeps |q| = 1 to rounding: 10^6 steps, with a goal
// half a turn away and phase slow-down coupling.
TEST(QuaternionDmp, UnitNormStaysWithin1e9OverAMillionSteps) {
  const QuaternionDmp dmp = LearnQuaternionDmp(QuaternionDemo(), DmpLearnOptions{});
  QuaternionDmpState st;
  dmp.reset(st, Eigen::Quaterniond::Identity(),
            Eigen::Quaterniond(Eigen::AngleAxisd(3.0, Eigen::Vector3d(0, 0.6, 0.8))), 50.0);
  PoseCoupling c;
  c.tracking_error = 0.1;
  c.slowdown_gain = 10.0;
  c.angular_acceleration = Eigen::Vector3d(0.5, 0.0, -0.5);
  double worst = 0.0;
  for (int k = 0; k < 1000000; ++k) {
    dmp.step(st, 0.001, c);
    worst = std::max(worst, std::abs(st.q.norm() - 1.0));
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(QuaternionDmp, DemoIsMadeContinuousAcrossSignFlips) {
  Trajectory demo = QuaternionDemo(1.0, 0.01);
  for (Eigen::Index k = 40; k < demo.samples(); k += 2) demo.positions.row(k) *= -1.0;
  const QuaternionDmp a = LearnQuaternionDmp(demo, DmpLearnOptions{});
  const QuaternionDmp b = LearnQuaternionDmp(QuaternionDemo(1.0, 0.01), DmpLearnOptions{});
  EXPECT_LT((a.forcing().weights() - b.forcing().weights()).cwiseAbs().maxCoeff(), 1e-9);
  Trajectory zero = demo;
  zero.positions.row(5).setZero();
  EXPECT_THROW(LearnQuaternionDmp(zero, DmpLearnOptions{}), UserError);
}

}  // namespace
}  // namespace tb
