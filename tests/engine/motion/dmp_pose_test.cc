#include "engine/motion/dmp_pose.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/engine/motion/dmp_test_util.h"

namespace tb {
namespace {

using testing_util::DemoRotation;
using testing_util::minJerk;
using testing_util::MinJerkBumpDemo;

Trajectory PoseDemo(double dt = 0.001) {
  const Trajectory xy = MinJerkBumpDemo(1.0, dt);
  Trajectory d;
  d.times = xy.times;
  d.positions.resize(xy.samples(), 7);
  for (Eigen::Index k = 0; k < xy.samples(); ++k) {
    const Eigen::Quaterniond q = DemoRotation(xy.times[k]);
    d.positions.row(k) << xy.positions(k, 0), xy.positions(k, 1),
        0.8 - 0.1 * minJerk(xy.times[k]), q.w(), q.x(), q.y(), q.z();
  }
  return d;
}

double worstPositionError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a.leftCols<3>() - b.leftCols<3>()).rowwise().norm().maxCoeff();
}

double worstAngleError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  double worst = 0.0;
  for (Eigen::Index k = 0; k < a.rows(); ++k) {
    const Eigen::Quaterniond qa(a(k, 3), a(k, 4), a(k, 5), a(k, 6));
    const Eigen::Quaterniond qb(b(k, 3), b(k, 4), b(k, 5), b(k, 6));
    worst = std::max(worst, qa.angularDistance(qb));
  }
  return worst;
}

// 30 bases, dt 1 ms: position within 1 mm, orientation within 2 mrad.
TEST(PoseDmp, QuaternionModeReproducesTheDemoPose) {
  const Trajectory demo = PoseDemo();
  DmpLearnOptions o;
  o.bases = 30;
  const PoseDmp dmp = LearnPoseDmp(demo, o, OrientationMode::kQuaternion);
  DmpRolloutOptions r;
  r.dt = 0.001;
  const Trajectory out = dmp.rollout(r);
  ASSERT_EQ(out.samples(), demo.samples());
  EXPECT_LT(worstPositionError(out.positions, demo.positions), 1e-3);
  EXPECT_LT(worstAngleError(out.positions, demo.positions), 2e-3);
  for (Eigen::Index k = 0; k < out.samples(); ++k) {
    EXPECT_NEAR(out.positions.row(k).tail<4>().norm(), 1.0, 1e-9);
  }
}

// Per-component mode (the ROS dmp package's, as in RL for Robotic Assisted
// Tasks, n.d., §4.2): the raw 4 components leave
// the unit sphere while the output is renormalised.
TEST(PoseDmp, ComponentsModeDriftsOffUnitNormBeforeRenormalising) {
  const Trajectory demo = PoseDemo();
  DmpLearnOptions o;
  o.bases = 30;
  const PoseDmp dmp = LearnPoseDmp(demo, o, OrientationMode::kComponents);
  ASSERT_EQ(dmp.orientationMode(), OrientationMode::kComponents);
  PoseDmpState st = dmp.makeState();
  // a new goal half a turn from the start makes the chord cut through the sphere.
  Eigen::VectorXd goal = dmp.goal();
  const Eigen::Quaterniond g(Eigen::AngleAxisd(2.5, Eigen::Vector3d::UnitX()));
  goal.tail<4>() << g.w(), g.x(), g.y(), g.z();
  dmp.reset(st, dmp.start(), goal, dmp.tau());
  double worst_raw = 0.0;
  for (int k = 0; k < 1500; ++k) {
    dmp.step(st, 0.001);
    worst_raw = std::max(worst_raw, std::abs(st.components.y.norm() - 1.0));
    EXPECT_NEAR(st.q.norm(), 1.0, 1e-12);
  }
  EXPECT_GT(worst_raw, 0.05);
  // at 1.5 tau, within 0.5 % of the start-goal angle (as QuaternionDmp).
  const Eigen::Quaterniond q0(dmp.start()[3], dmp.start()[4], dmp.start()[5], dmp.start()[6]);
  EXPECT_LT(st.q.angularDistance(g), 5e-3 * q0.angularDistance(g));
}

// withDefaults only changes what a rollout without options uses: it equals
// the original DMP rolled out with that start, goal and tau, in both modes.
TEST(PoseDmp, WithDefaultsIsARolloutWithThoseOptions) {
  for (OrientationMode mode : {OrientationMode::kQuaternion, OrientationMode::kComponents}) {
    const PoseDmp dmp = LearnPoseDmp(PoseDemo(0.01), DmpLearnOptions{}, mode);
    Eigen::VectorXd start = dmp.start(), goal = dmp.goal();
    start.head<3>() += Eigen::Vector3d(0.1, -0.05, 0.02);
    goal.head<3>() += Eigen::Vector3d(-0.03, 0.2, 0.0);
    const Eigen::Quaterniond turn(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
    const Eigen::Quaterniond qg = turn * Eigen::Quaterniond(goal[3], goal[4], goal[5], goal[6]);
    goal.tail<4>() << qg.w(), qg.x(), qg.y(), qg.z();
    DmpRolloutOptions ro;
    ro.start = start;
    ro.goal = goal;
    ro.tau = 1.7;
    ro.dt = 0.01;
    const Trajectory a = dmp.rollout(ro);
    const PoseDmp edited = dmp.withDefaults(start, goal, 1.7);
    EXPECT_DOUBLE_EQ(edited.tau(), 1.7);
    DmpRolloutOptions plain;
    plain.dt = 0.01;
    const Trajectory b = edited.rollout(plain);
    ASSERT_EQ(a.samples(), b.samples());
    EXPECT_LT((a.positions - b.positions).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(PoseDmp, PhaseIsShared) {
  const PoseDmp dmp = LearnPoseDmp(PoseDemo(0.01), DmpLearnOptions{}, OrientationMode::kQuaternion);
  PoseDmpState st = dmp.makeState();
  PoseCoupling c;
  c.tracking_error = 0.02;
  c.slowdown_gain = 2500.0;  // 1 + 2500 * 4e-4 = 2
  for (int k = 0; k < 100; ++k) dmp.step(st, 0.001, c);
  EXPECT_NEAR(st.canonical.progress, 0.05, 1e-12);
  EXPECT_EQ(st.position.canonical.phase, st.canonical.phase);
  EXPECT_EQ(st.orientation.canonical.phase, st.canonical.phase);
}

TEST(PoseDmp, OffsetsMoveTheOutputOnly) {
  const PoseDmp dmp = LearnPoseDmp(PoseDemo(0.01), DmpLearnOptions{}, OrientationMode::kQuaternion);
  PoseDmpState a = dmp.makeState();
  PoseDmpState b = dmp.makeState();
  PoseCoupling c;
  c.position_offset = Eigen::Vector3d(0, 0, 0.1);  // the avoid-zone lift
  c.rotation_offset = Eigen::Vector3d(0, 0, 0.2);
  for (int k = 0; k < 50; ++k) {
    dmp.step(a, 0.001);
    dmp.step(b, 0.001, c);
  }
  EXPECT_LT((b.p - a.p - Eigen::Vector3d(0, 0, 0.1)).norm(), 1e-15);
  EXPECT_NEAR(b.q.angularDistance(a.q), 0.2, 1e-12);
  EXPECT_EQ(b.position.x, a.position.x);
}

// The bed-bathing thesis's setup (RL for Robotic Assisted Tasks, n.d., §4.2):
// ROS forcing and per-component orientation; at the demo
// step (10 ms) it follows the demo within 2 cm and 20 mrad (first-order errors,
// see Dmp.RosModeRolloutFollowsDemoToFirstOrderInDt).
TEST(PoseDmp, RosComponentsModeFollowsTheDemo) {
  const Trajectory demo = PoseDemo(0.01);
  DmpLearnOptions o;
  o.forcing = ForcingMode::kRosLinear;
  const PoseDmp dmp = LearnPoseDmp(demo, o, OrientationMode::kComponents);
  DmpRolloutOptions r;
  r.dt = 0.01;
  const Trajectory out = dmp.rollout(r);
  EXPECT_LT(worstPositionError(out.positions, demo.positions), 0.02);
  EXPECT_LT(worstAngleError(out.positions, demo.positions), 0.02);
}

TEST(PoseDmp, NeedsSevenColumns) {
  try {
    LearnPoseDmp(MinJerkBumpDemo(), DmpLearnOptions{}, OrientationMode::kQuaternion);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_STREQ(e.what(), "demonstration: a pose demonstration needs 7 columns "
                           "(x, y, z, qw, qx, qy, qz), got 2");
  }
  EXPECT_THROW(ParseOrientationMode("euler", "--orientation", ""), UserError);
}

}  // namespace
}  // namespace tb
