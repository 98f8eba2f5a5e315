// ServoedArm against the dynamic arm World makes from the same model: the
// same default servo gains, and bodies whose mass matrix gives the tool the
// response World's joint-space solver gives it under a push.
#include "engine/physics/servoed_arm.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "engine/model/kinematics.h"
#include "engine/model/urdf_loader.h"
#include "engine/physics/world.h"

namespace tb {
namespace {

const std::string kSawyer = std::string(TB_ASSETS_DIR) + "/robots/sawyer/sawyer_arm.urdf";

Eigen::VectorXd SawyerPose() {
  Eigen::VectorXd q(7);
  q << 0.3, -0.6, 0.2, 1.3, -0.2, 0.8, 0.1;
  return q;
}

TEST(ServoedArm, GainsAreTheOnesWorldGivesTheDynamicArm) {
  const RobotModel m = LoadUrdf(kSawyer);
  for (double dt : {0.001, 0.0025}) {
    WorldOptions wo;
    wo.timestep = dt;
    World w(wo);
    const int r = w.addRobot(m, Eigen::Isometry3d::Identity(), SawyerPose());
    ServoedArm::Gains g;
    g.gain_timestep = dt;
    const ServoedArm a(m, Eigen::Isometry3d::Identity(), SawyerPose(), g);
    int capped = 0;
    for (int d = 0; d < 7; ++d) {
      EXPECT_NEAR(a.kp()[d], w.servoKp(r)[d], 1e-12 * w.servoKp(r)[d]) << d;
      EXPECT_NEAR(a.kd()[d], w.servoKd(r)[d], 1e-12 * w.servoKd(r)[d]) << d;
      EXPECT_EQ(a.damping()[d], m.dofJoint(d).damping) << d;
      capped += a.kp()[d] < m.dofJoint(d).effort * g.kp_per_effort;
    }
    if (dt > 0.002) {
      EXPECT_GT(capped, 0);  // (the caps themselves are compared too)
    }
  }
}

// One step of a push F at a point p of the tool on the arm at rest (servo
// error zero, gravity compensated): qd+ = h M^-1 J^T F, with M from the
// ServoedArm's forest at q and J the point's Jacobian (the model's own).
TEST(ServoedArm, ItsMassMatrixIsTheDynamicArms) {
  const RobotModel m = LoadUrdf(kSawyer);
  const int tool = m.linkIndex("tool_cloth");
  const Eigen::Isometry3d base(Eigen::Translation3d(0.1, -0.2, 0.3) * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  const ServoedArm a(m, base, SawyerPose(), ServoedArm::Gains{});
  JointSpaceDynamics js = a.forest();
  std::vector<Eigen::Isometry3d> fk;
  forwardKinematics(m, SawyerPose(), fk);
  for (int k = 0; k < js.size(); ++k) {
    const Eigen::Isometry3d t = base * fk[size_t(a.bodyLink(k))];
    const Joint& j = m.joints[size_t(m.links[size_t(a.bodyLink(k))].parent_joint)];
    js.rot[size_t(k)] = t.linear();
    js.com[size_t(k)] = t * a.bodyCom(k);
    js.axis[size_t(k)] = t.linear() * j.axis.normalized();
    js.anchor[size_t(k)] = t.translation();
  }
  js.velocities(Eigen::VectorXd::Zero(js.size()));
  const std::vector<Eigen::Vector3d> zero(size_t(js.size()), Eigen::Vector3d::Zero());
  js.dynamics(Eigen::Vector3d::Zero(), zero, zero);
  EXPECT_EQ(a.bodyOfLink(tool), js.size() - 1);  // the hand and tool ride on the last joint's body
  EXPECT_EQ(a.bodyOfLink(0), -1);

  const Eigen::Vector3d point_in_link(0.01, -0.005, 0.002);
  Eigen::MatrixXd jac(6, 7);
  pointJacobian(m, fk, tool, point_in_link, jac);
  for (const Eigen::Vector3d& f : {Eigen::Vector3d(2.0, 0, 0), Eigen::Vector3d(0, 0, -3.0), Eigen::Vector3d(1, -1, 1)}) {
    World w;
    const int r = w.addRobot(m, base, SawyerPose());
    const Eigen::Vector3d p = w.linkPose(r, tool) * point_in_link;
    w.addForce(w.linkBody(r, tool), f, p);
    ASSERT_EQ(w.step(), StepStatus::kOk);
    ASSERT_TRUE(w.jointSpaceActive());
    // (the Jacobian is in the root frame: the force turned into it)
    Eigen::VectorXd expect = w.options().timestep * js.M.ldlt().solve(jac.topRows(3).transpose() * (base.linear().transpose() * f));
    Eigen::VectorXd got(7);
    for (int k = 0; k < 7; ++k) got[a.bodyDof(k)] = w.qd(r)[a.bodyDof(k)];
    Eigen::VectorXd want(7);
    for (int k = 0; k < 7; ++k) want[a.bodyDof(k)] = expect[a.bodyDof(k)];
    EXPECT_LT((got - want).norm(), 1e-9 * want.norm()) << got.transpose() << " | " << want.transpose();
  }
}

TEST(ServoedArm, BadInputIsRefused) {
  const RobotModel m = LoadUrdf(kSawyer);
  ServoedArm::Gains g;
  EXPECT_THROW(ServoedArm(m, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(3), g), std::invalid_argument);
  Eigen::VectorXd q = SawyerPose();
  q[2] = std::nan("");
  EXPECT_THROW(ServoedArm(m, Eigen::Isometry3d::Identity(), q, g), std::invalid_argument);
  g.gain_timestep = std::nan("");
  EXPECT_THROW(ServoedArm(m, Eigen::Isometry3d::Identity(), SawyerPose(), g), std::invalid_argument);
  g = ServoedArm::Gains{};
  g.kp = Eigen::VectorXd::Constant(7, -1.0);
  EXPECT_THROW(ServoedArm(m, Eigen::Isometry3d::Identity(), SawyerPose(), g), std::invalid_argument);
}

}  // namespace
}  // namespace tb
