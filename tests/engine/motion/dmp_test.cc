#include "engine/motion/dmp.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/engine/motion/dmp_test_util.h"

namespace tb {
namespace {

using testing_util::MinJerkBumpDemo;

double maxAbsDiff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

// Mean speed of a sampled path: path length / duration.
double meanSpeed(const Trajectory& t) {
  double len = 0.0;
  for (Eigen::Index k = 1; k < t.samples(); ++k) {
    len += (t.positions.row(k) - t.positions.row(k - 1)).norm();
  }
  return len / (t.times[t.samples() - 1] - t.times[0]);
}

TEST(Dmp, DefaultsAreTheSpecsDefaults) {
  DmpLearnOptions o;
  const DmpGains g = ResolveGains(o);
  EXPECT_DOUBLE_EQ(g.K, 100.0);
  EXPECT_DOUBLE_EQ(g.D, 20.0);  // 2 sqrt(100)
  EXPECT_NEAR(std::exp(-g.alpha), 0.01, 1e-15);  // s(tau) = 0.01
  EXPECT_EQ(o.bases, 4);
}

// With 30 Gaussian bases the learned start/goal/tau rollout (dt = 1 ms, the
// demo's period) stays within 1 mm of a 0.5 m min-jerk + bump demonstration
// (0.2 % of the amplitude); the error is Euler's O(dt) plus the fit residual.
TEST(Dmp, RolloutReproducesDemoWithin1mmWith30Bases) {
  const Trajectory demo = MinJerkBumpDemo();
  DmpLearnOptions o;
  o.bases = 30;
  const Dmp dmp = LearnDmp(demo, o);
  EXPECT_DOUBLE_EQ(dmp.tau(), 1.0);
  EXPECT_EQ(dmp.start(), demo.positions.row(0).transpose());
  EXPECT_EQ(dmp.goal(), demo.positions.row(demo.samples() - 1).transpose());
  DmpRolloutOptions r;
  r.dt = 0.001;
  const Trajectory out = dmp.rollout(r);
  ASSERT_EQ(out.samples(), demo.samples());
  EXPECT_LT(maxAbsDiff(out.positions, demo.positions), 1e-3);
}

// The default 4 bases capture the shape only roughly: within 3.5 cm (7 % of
// the 0.5 m amplitude) of the demonstration.
TEST(Dmp, RolloutWithDefaultFourBasesIsWithin7PercentOfDemo) {
  const Trajectory demo = MinJerkBumpDemo();
  const Dmp dmp = LearnDmp(demo, DmpLearnOptions{});
  DmpRolloutOptions r;
  r.dt = 0.001;
  const Trajectory out = dmp.rollout(r);
  EXPECT_LT(maxAbsDiff(out.positions, demo.positions), 0.035);
}

// In this DMP form the -K(g - x0)s term decays with the phase, slower than the
// spring: from the closed form below its lag at t = 1.5 tau is
// C e^{-1.5 alpha} = 3.44 * 0.001 (g - x0), so we allow 0.5 % of |g - x0|.
TEST(Dmp, GoalChangeReachesNewGoalAtOneAndAHalfTau) {
  const Trajectory demo = MinJerkBumpDemo();
  DmpLearnOptions o;
  o.bases = 10;
  const Dmp dmp = LearnDmp(demo, o);
  DmpRolloutOptions r;
  r.start = Eigen::Vector2d(0.0, 0.3);
  r.goal = Eigen::Vector2d(0.9, -0.2);
  r.dt = 0.001;
  r.duration = 1.5 * dmp.tau();
  const Trajectory out = dmp.rollout(r);
  EXPECT_EQ(out.positions.row(0), r.start.transpose());
  const Eigen::VectorXd end = out.positions.row(out.samples() - 1).transpose();
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT(std::abs(end[i] - r.goal[i]), 5e-3 * std::abs(r.goal[i] - r.start[i])) << i;
  }
  const Eigen::VectorXd before = out.positions.row(out.samples() - 2).transpose();
  EXPECT_LT((end - before).norm() / r.dt, 0.02);
}

// tau -> 2 tau with dt -> 2 dt leaves every Euler update (dt / tau) unchanged,
// so the path is identical and takes twice as long; with the same dt the
// path agrees to O(dt) and the mean speed halves.
TEST(Dmp, DoublingTauDoublesDurationAndHalvesMeanSpeed) {
  const Trajectory demo = MinJerkBumpDemo();
  const Dmp dmp = LearnDmp(demo, DmpLearnOptions{});
  DmpRolloutOptions a;
  a.tau = 1.5;
  a.dt = 0.001;
  DmpRolloutOptions b = a;
  b.tau = 3.0;
  b.dt = 0.002;
  const Trajectory ta = dmp.rollout(a);
  const Trajectory tb = dmp.rollout(b);
  ASSERT_EQ(ta.samples(), tb.samples());
  EXPECT_NEAR(tb.times[tb.samples() - 1], 2.0 * ta.times[ta.samples() - 1], 1e-12);
  EXPECT_LT(maxAbsDiff(ta.positions, tb.positions), 1e-12);

  DmpRolloutOptions c = b;
  c.dt = 0.001;
  const Trajectory tc = dmp.rollout(c);
  EXPECT_EQ(tc.samples(), 2 * ta.samples() - 1);
  EXPECT_NEAR(tc.times[tc.samples() - 1], 3.0, 1e-12);
  EXPECT_NEAR(meanSpeed(tc) / meanSpeed(ta), 0.5, 1e-3);
  for (Eigen::Index k = 0; k < ta.samples(); k += 100) {
    EXPECT_LT((tc.positions.row(2 * k) - ta.positions.row(k)).norm(), 1e-3) << k;
  }
}

// Closed form of the f = 0 system with the -K(g - x0)s term (time t, e = x - g,
// w = sqrt(K)/tau, a = alpha/tau): e'' + 2w e' + w^2 e = -w^2 (g - x0) e^{-a t},
// so e = (A + B t) e^{-w t} + C e^{-a t} with C = -w^2 (g - x0) / (w - a)^2,
// A = -(g - x0) - C, B = w A + a C (from e(0) = x0 - g, e'(0) = 0).
double closedForm(double t, double x0, double g, double k, double alpha, double tau) {
  const double w = std::sqrt(k) / tau;
  const double a = alpha / tau;
  const double c = -w * w * (g - x0) / ((w - a) * (w - a));
  const double A = -(g - x0) - c;
  const double B = w * A + a * c;
  return g + (A + B * t) * std::exp(-w * t) + c * std::exp(-a * t);
}

TEST(Dmp, ZeroForcingIsTheCriticallyDampedClosedForm) {
  const double x0 = 0.3;
  const double g = -0.5;
  const double tau = 2.0;
  DmpGains gains;  // K 100, D 20 (critical), alpha ln 100
  GaussianBases bases = MakeGaussianBases(4, 1.0, gains.alpha);
  const Dmp dmp(gains, Eigen::VectorXd::Constant(1, x0), Eigen::VectorXd::Constant(1, g), tau,
                ForcingTerm::Gaussian(bases, Eigen::MatrixXd::Zero(1, 4)));
  auto maxError = [&](double dt, DmpIntegrator integ) {
    DmpGains gi = gains;
    gi.integrator = integ;
    const Dmp d(gi, dmp.start(), dmp.goal(), tau, dmp.forcing());
    DmpRolloutOptions r;
    r.dt = dt;
    r.duration = 2.0 * tau;
    const Trajectory out = d.rollout(r);
    double err = 0.0;
    for (Eigen::Index k = 0; k < out.samples(); ++k) {
      err = std::max(err, std::abs(out.positions(k, 0) -
                                   closedForm(out.times[k], x0, g, gains.K, gains.alpha, tau)));
    }
    return err;
  };
  for (DmpIntegrator integ : {DmpIntegrator::kEuler, DmpIntegrator::kSemiImplicitEuler}) {
    const double e1 = maxError(1e-4, integ);
    const double e2 = maxError(5e-5, integ);
    EXPECT_LT(e1, 1e-4 * std::abs(g - x0));
    // first-order method: halving dt halves the error.
    EXPECT_NEAR(e1 / e2, 2.0, 0.05);
  }
}

// ROS dmp on a 3-sample demo, worked by hand (K 100, D 20, tau 1, alpha ln 100):
// t = 0, .5, 1; x = 0, .2, 1. Backward differences: v = 0, .4, 1.6; a = 0, .8, 2.4.
// s = 1, 0.1, 0.01 (100^-t). f_target/s:
//   k=0: (0 + 0)/100 - 1 + 1*1 = 0
//   k=1: ((0.8 + 20*0.4)/100 - 0.8 + 0.1) / 0.1 = (0.088 - 0.7)/0.1 = -6.12
//   k=2: ((2.4 + 20*1.6)/100 - 0 + 0.01) / 0.01 = 0.354/0.01 = 35.4
TEST(Dmp, RosModeMatchesHandComputationOnTinyDemo) {
  Trajectory demo;
  demo.times = Eigen::Vector3d(0.0, 0.5, 1.0);
  demo.positions = Eigen::Vector3d(0.0, 0.2, 1.0);
  DmpLearnOptions o;
  o.forcing = ForcingMode::kRosLinear;
  const Dmp dmp = LearnDmp(demo, o);
  const ForcingTerm& f = dmp.forcing();
  ASSERT_EQ(f.mode(), ForcingMode::kRosLinear);
  ASSERT_EQ(f.rosDomain().size(), 3);
  EXPECT_DOUBLE_EQ(f.rosDomain()[1], 0.5);
  EXPECT_NEAR(f.rosTargets()(0, 0), 0.0, 1e-12);
  EXPECT_NEAR(f.rosTargets()(1, 0), -6.12, 1e-12);
  EXPECT_NEAR(f.rosTargets()(2, 0), 35.4, 1e-10);

  // Euler steps of dt = 0.25 from x = v = 0 (v is tau * dx/dt):
  //  step 1, t=0: f = 0 (ROS: interp is 0 at t/tau = 0); rhs = 100(1-0) - 0 - 100*1*1 = 0
  //          -> x = 0, v = 0
  //  step 2, t=.25: s = 100^-0.25 = 0.31622776601683794, interp = -6.12/2 = -3.06,
  //          f = -0.96765696401152...; rhs = 100 - 31.6227766... - 96.7656964... = -28.3884730...
  //          -> x = 0 + 0*0.25 = 0, v = -28.3884730 * 0.25 = -7.09711825...
  //  step 3, t=.5: s = 0.1, f = -0.612; rhs = 100 + 20*7.09711825 - 10 - 61.2 = 170.7423650...
  //          -> x = -7.09711825*0.25 = -1.77427956..., v = -7.09711825 + 42.6855912... = 35.588473...
  const double s1 = 0.31622776601683794;
  const double f1 = -3.06 * s1;
  const double v2 = (100.0 - 100.0 * s1 + 100.0 * f1) * 0.25;
  const double rhs2 = 100.0 * 1.0 - 20.0 * v2 - 100.0 * 0.1 + 100.0 * -0.612;
  const double x3 = v2 * 0.25;
  const double v3 = v2 + rhs2 * 0.25;
  EXPECT_NEAR(v2, -7.0971182507, 1e-9);  // the hand values above
  EXPECT_NEAR(x3, -1.7742795627, 1e-9);

  DmpState st = dmp.makeState();
  dmp.step(st, 0.25);
  EXPECT_DOUBLE_EQ(st.x[0], 0.0);
  EXPECT_DOUBLE_EQ(st.v[0], 0.0);
  dmp.step(st, 0.25);
  EXPECT_NEAR(st.x[0], 0.0, 1e-12);
  EXPECT_NEAR(st.v[0], v2, 1e-10);
  EXPECT_NEAR(st.f[0], f1, 1e-12);
  dmp.step(st, 0.25);
  EXPECT_NEAR(st.x[0], x3, 1e-10);
  EXPECT_NEAR(st.v[0], v3, 1e-9);
  EXPECT_NEAR(st.f[0], -0.612, 1e-12);
  dmp.step(st, 0.25);  // t = .75: interp = -6.12 + 0.5 * 41.52 = 14.64, s = 100^-0.75
  EXPECT_NEAR(st.f[0], 14.64 * 0.031622776601683791, 1e-12);
  dmp.step(st, 0.25);  // t = 1 = tau: ROS sets f = 0
  EXPECT_EQ(st.f[0], 0.0);
}

TEST(Dmp, RosModeIgnoresTheNumberOfBases) {
  const Trajectory demo = MinJerkBumpDemo(1.0, 0.01);
  DmpLearnOptions a;
  a.forcing = ForcingMode::kRosLinear;
  a.bases = 4;
  DmpLearnOptions b = a;
  b.bases = 50;
  DmpRolloutOptions r;
  r.dt = 0.01;
  EXPECT_EQ(LearnDmp(demo, a).rollout(r).positions, LearnDmp(demo, b).rollout(r).positions);
  EXPECT_EQ(LearnDmp(demo, a).forcing().rosDomain().size(), demo.samples());
}

// The ROS table interpolates the forcing targets, so rolled out at the demo's
// own step it tracks the demonstration up to first-order errors (backward
// differences, Euler): within 1.5 cm at 10 ms and 7.5 mm at 5 ms for a 0.5 m move.
TEST(Dmp, RosModeRolloutFollowsDemoToFirstOrderInDt) {
  for (double dt : {0.01, 0.005}) {
    const Trajectory demo = MinJerkBumpDemo(1.0, dt);
    DmpLearnOptions o;
    o.forcing = ForcingMode::kRosLinear;
    const Dmp dmp = LearnDmp(demo, o);
    DmpRolloutOptions r;
    r.dt = dt;
    EXPECT_LT(maxAbsDiff(dmp.rollout(r).positions, demo.positions), 1.5 * dt) << dt;
  }
}

TEST(Dmp, PhaseSlowdownFollowsItsClosedForm) {
  const Dmp dmp = LearnDmp(MinJerkBumpDemo(), DmpLearnOptions{});
  DmpState st = dmp.makeState();
  Coupling c;
  c.tracking_error = 0.05;
  c.slowdown_gain = 400.0;  // 1 + 400 * 0.0025 = 2: half speed
  for (int k = 0; k < 300; ++k) dmp.step(st, 0.001, c);
  EXPECT_NEAR(st.canonical.phase, std::exp(-dmp.gains().alpha * 0.3 / 2.0), 1e-12);
  EXPECT_NEAR(st.canonical.time, 0.3, 1e-12);
}

// A constant coupling c in tau*dv shifts the equilibrium to g + c/K.
TEST(Dmp, AccelerationCouplingShiftsEquilibriumByCOverK) {
  const Dmp dmp = LearnDmp(MinJerkBumpDemo(), DmpLearnOptions{});
  DmpState st = dmp.makeState();
  Coupling c;
  c.acceleration = Eigen::Vector2d(5.0, -2.0);
  for (int k = 0; k < 4000; ++k) dmp.step(st, 0.001, c);
  EXPECT_NEAR(st.x[0], dmp.goal()[0] + 0.05, 1e-6);
  EXPECT_NEAR(st.x[1], dmp.goal()[1] - 0.02, 1e-6);
}

TEST(Dmp, PositionOffsetMovesOutputButNotDynamics) {
  const Dmp dmp = LearnDmp(MinJerkBumpDemo(), DmpLearnOptions{});
  DmpState a = dmp.makeState();
  DmpState b = dmp.makeState();
  Coupling c;
  c.position_offset = Eigen::Vector2d(0.01, 0.0);
  for (int k = 0; k < 200; ++k) {
    dmp.step(a, 0.001);
    dmp.step(b, 0.001, c);
  }
  EXPECT_EQ(a.x, b.x);
  EXPECT_DOUBLE_EQ(b.y[0], b.x[0] + 0.01);
  EXPECT_DOUBLE_EQ(b.y[1], b.x[1]);
}

TEST(Dmp, LearnRejectsBadDemonstrationsWithClearErrors) {
  Trajectory d = MinJerkBumpDemo(1.0, 0.1);
  d.times[3] = d.times[2];
  DmpLearnOptions o;
  o.source = "demo.csv";
  try {
    LearnDmp(d, o);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_STREQ(e.what(), "demo.csv: sample 3 (t=0.2): times must increase strictly "
                           "(previous sample t=0.200000)");
  }
  Trajectory one{Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Zero(1, 2)};
  EXPECT_THROW(LearnDmp(one, o), UserError);
  o.K = -1.0;
  EXPECT_THROW(LearnDmp(MinJerkBumpDemo(), o), UserError);
}

TEST(Dmp, RolloutSampleCountCoversDuration) {
  EXPECT_EQ(rolloutSampleCount(1.0, 0.001), 1001);
  EXPECT_EQ(rolloutSampleCount(1.0, 0.3), 5);  // 0, .3, .6, .9, 1.2
  EXPECT_EQ(rolloutSampleCount(0.0, 0.1), 1);
}

}  // namespace
}  // namespace tb
