// Checks that DMP step and rollout do not touch the heap, by counting every
// allocation (malloc family and operator new) while a counter is alive.
#include <gtest/gtest.h>

#include "engine/motion/dmp.h"
#include "engine/motion/dmp_pose.h"
#include "tests/common/alloc_counter.h"
#include "tests/engine/motion/dmp_test_util.h"

namespace tb {
namespace {

TEST(DmpAllocation, StepAndRolloutDoNotAllocate) {
  for (ForcingMode mode : {ForcingMode::kGaussian, ForcingMode::kRosLinear}) {
    DmpLearnOptions o;
    o.forcing = mode;
    const Dmp dmp = LearnDmp(testing_util::MinJerkBumpDemo(1.0, 0.01), o);
    DmpState st = dmp.makeState();
    Coupling c;
    c.acceleration = Eigen::Vector2d(1, 2);
    c.position_offset = Eigen::Vector2d(0.1, 0);
    c.tracking_error = 0.1;
    c.slowdown_gain = 1.0;
    Eigen::MatrixXd out(500, 2);
    const Eigen::Vector2d start(0.0, 0.1);
    const Eigen::Vector2d goal(1.0, 0.3);
    long n = 0;
    {
      testing_util::AllocationCounter count;
      dmp.reset(st, start, goal, 2.0);
      for (int k = 0; k < 100; ++k) dmp.step(st, 0.001, c);
      dmp.rollout(st, 0.001, out);
      n = count.count();
    }
    EXPECT_EQ(n, 0) << forcingModeName(mode);
  }
}

TEST(DmpAllocation, PoseStepAndRolloutDoNotAllocate) {
  Trajectory demo{testing_util::QuaternionDemo(1.0, 0.01).times, Eigen::MatrixXd(101, 7)};
  demo.positions << testing_util::MinJerkBumpDemo(1.0, 0.01).positions,
      Eigen::VectorXd::Zero(101), testing_util::QuaternionDemo(1.0, 0.01).positions;
  for (OrientationMode m : {OrientationMode::kQuaternion, OrientationMode::kComponents}) {
    const PoseDmp dmp = LearnPoseDmp(demo, DmpLearnOptions{}, m);
    PoseDmpState st = dmp.makeState();
    const Eigen::VectorXd start = dmp.start();
    const Eigen::VectorXd goal = dmp.goal();
    PoseCoupling c;
    c.rotation_offset = Eigen::Vector3d(0.1, 0, 0);
    Eigen::MatrixXd out(300, 7);
    long n = 0;
    {
      testing_util::AllocationCounter count;
      dmp.reset(st, start, goal, 1.5);
      for (int k = 0; k < 100; ++k) dmp.step(st, 0.001, c);
      dmp.rollout(st, 0.001, out);
      n = count.count();
    }
    EXPECT_EQ(n, 0) << orientationModeName(m);
  }
}

}  // namespace
}  // namespace tb
