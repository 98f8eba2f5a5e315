#include "engine/model/kinematics.h"

#include <cmath>
#include <cstdlib>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "engine/model/urdf_loader.h"
#include "tests/common/alloc_counter.h"

namespace tb {
namespace {

const std::string kRobots = std::string(TB_ASSETS_DIR) + "/robots/";
constexpr double kPi = 3.14159265358979323846;

// Elementary rotations written out, independent of Eigen's AngleAxis and of
// the URDF loader's rpy conversion.
Eigen::Matrix3d Rx(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, c, -s, 0, s, c;
  return r;
}
Eigen::Matrix3d Ry(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << c, 0, s, 0, 1, 0, -s, 0, c;
  return r;
}
Eigen::Matrix3d Rz(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d r;
  r << c, -s, 0, s, c, 0, 0, 0, 1;
  return r;
}
// URDF rpy: fixed-axis roll about x, then pitch about y, then yaw about z
Eigen::Matrix3d Rpy(double r, double p, double y) { return Rz(y) * Ry(p) * Rx(r); }

Eigen::Vector3d V(double x, double y, double z) { return Eigen::Vector3d(x, y, z); }

Eigen::Vector3d LinkPos(const RobotModel& m, const std::vector<Eigen::Isometry3d>& poses,
                        const std::string& link) {
  const int i = m.linkIndex(link);
  EXPECT_GE(i, 0) << link;
  return poses[i].translation();
}

Eigen::VectorXd RandomInLimits(const RobotModel& m, std::mt19937& rng, double margin = 0.0) {
  Eigen::VectorXd q(m.numDofs());
  for (int d = 0; d < m.numDofs(); ++d) {
    double lo = m.dofJoint(d).lower, hi = m.dofJoint(d).upper;
    if (!std::isfinite(lo)) lo = -kPi;
    if (!std::isfinite(hi)) hi = kPi;
    std::uniform_real_distribution<double> u(lo + margin * (hi - lo), hi - margin * (hi - lo));
    q[d] = u(rng);
  }
  return q;
}

// Rotation vector of a (small) rotation matrix, via the skew part.
Eigen::Vector3d Vee(const Eigen::Matrix3d& r) {
  return 0.5 * Eigen::Vector3d(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
}

class NaoKinematics : public ::testing::Test {
 protected:
  void SetUp() override { nao_ = LoadUrdf(kRobots + "nao/nao_upper.urdf"); }
  int dof(const std::string& name) { return nao_.joints[nao_.jointIndex(name)].dof; }
  RobotModel nao_;
};

TEST_F(NaoKinematics, ZeroPoseIsTheSumOfOffsets) {
  std::vector<Eigen::Isometry3d> poses;
  forwardKinematics(nao_, Eigen::VectorXd::Zero(10), poses);
  ASSERT_EQ(poses.size(), nao_.links.size());
  // left arm: torso->shoulder (0, 0.098, 0.100), ->elbow (0.105, 0.015, 0),
  // ->wrist (0.05595, 0, 0), ->hand (0.05775, 0, -0.01231)
  EXPECT_TRUE(LinkPos(nao_, poses, "LShoulder").isApprox(V(0, 0.098, 0.100), 1e-12));
  EXPECT_TRUE(LinkPos(nao_, poses, "LElbow").isApprox(V(0.105, 0.113, 0.100), 1e-12));
  EXPECT_TRUE(LinkPos(nao_, poses, "l_wrist").isApprox(V(0.16095, 0.113, 0.100), 1e-12));
  EXPECT_TRUE(LinkPos(nao_, poses, "l_gripper").isApprox(V(0.2187, 0.113, 0.08769), 1e-12));
  // right arm mirrors y
  EXPECT_TRUE(LinkPos(nao_, poses, "RElbow").isApprox(V(0.105, -0.113, 0.100), 1e-12));
  EXPECT_TRUE(LinkPos(nao_, poses, "r_gripper").isApprox(V(0.2187, -0.113, 0.08769), 1e-12));
  EXPECT_TRUE(LinkPos(nao_, poses, "Head").isApprox(V(0, 0, 0.1265), 1e-12));
  for (const auto& p : poses) EXPECT_TRUE(p.linear().isApprox(Eigen::Matrix3d::Identity()));
}

TEST_F(NaoKinematics, ShoulderPitchDownByHand) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(10);
  q[dof("LShoulderPitch")] = kPi / 2;  // about +y: the arm's +x turns to -z
  std::vector<Eigen::Isometry3d> poses;
  forwardKinematics(nao_, q, poses);
  EXPECT_TRUE(LinkPos(nao_, poses, "LElbow").isApprox(V(0, 0.113, 0.100 - 0.105), 1e-12));
  // hand offset (0.05775, 0, -0.01231) turns into (-0.01231, 0, -0.05775)
  EXPECT_TRUE(LinkPos(nao_, poses, "l_gripper")
                  .isApprox(V(-0.01231, 0.113, 0.100 - 0.105 - 0.05595 - 0.05775), 1e-12));
  // the right arm did not move
  EXPECT_TRUE(LinkPos(nao_, poses, "r_gripper").isApprox(V(0.2187, -0.113, 0.08769), 1e-12));
}

TEST_F(NaoKinematics, AllArmJointsMatchHandChain) {
  std::mt19937 rng(7);
  std::vector<Eigen::Isometry3d> poses;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = RandomInLimits(nao_, rng);
    forwardKinematics(nao_, q, poses);
    for (const char* side : {"L", "R"}) {
      const std::string s = side;
      const double sign = s == "L" ? 1.0 : -1.0;
      const double t1 = q[dof(s + "ShoulderPitch")], t2 = q[dof(s + "ShoulderRoll")];
      const double t3 = q[dof(s + "ElbowYaw")], t4 = q[dof(s + "ElbowRoll")];
      const double t5 = q[dof(s + "WristYaw")];
      const Eigen::Vector3d shoulder = V(0, sign * 0.098, 0.100);
      const Eigen::Matrix3d r_bicep = Ry(t1) * Rz(t2);
      const Eigen::Vector3d elbow = shoulder + r_bicep * V(0.105, sign * 0.015, 0);
      const Eigen::Matrix3d r_fore = r_bicep * Rx(t3) * Rz(t4);
      const Eigen::Vector3d wrist = elbow + r_fore * V(0.05595, 0, 0);
      const Eigen::Matrix3d r_wrist = r_fore * Rx(t5);
      const Eigen::Vector3d hand = wrist + r_wrist * V(0.05775, 0, -0.01231);
      const std::string lo = s == "L" ? "l" : "r";
      EXPECT_TRUE(LinkPos(nao_, poses, s + "Elbow").isApprox(elbow, 1e-12));
      EXPECT_TRUE(LinkPos(nao_, poses, lo + "_wrist").isApprox(wrist, 1e-12));
      EXPECT_TRUE(LinkPos(nao_, poses, lo + "_gripper").isApprox(hand, 1e-12));
      EXPECT_TRUE(poses[nao_.linkIndex(lo + "_gripper")].linear().isApprox(r_wrist, 1e-12));
    }
  }
}

class SawyerKinematics : public ::testing::Test {
 protected:
  void SetUp() override { sawyer_ = LoadUrdf(kRobots + "sawyer/sawyer_arm.urdf"); }
  RobotModel sawyer_;
};

TEST_F(SawyerKinematics, ZeroPoseByHand) {
  std::vector<Eigen::Isometry3d> poses;
  forwardKinematics(sawyer_, Eigen::VectorXd::Zero(7), poses);
  // Arm base on a 0.75 m pedestal. At q = 0 the rpy's turn each offset:
  // j0 (0,0,0.08); j1 +(0.081,0.05,0.237); after j1's rpy (-pi/2, pi/2, 0)
  // the l1 frame has x = -z0... so j2's (0,-0.14,0.1425) adds (0.14, 0.1425, 0),
  // j3's (0,-0.042,0.26) adds (0.26, -0.042, 0), j4's (0,-0.125,-0.1265) adds
  // (0.125, -0.1265, 0), j5's (0,0.031,0.275) adds (0.275, 0.031, 0), j6's
  // (0,-0.11,0.1053) adds (0.11, 0.1053, 0), the hand's 0.0245 adds (0.0245, 0, 0).
  const double z0 = 0.75;
  EXPECT_TRUE(LinkPos(sawyer_, poses, "right_l0").isApprox(V(0, 0, z0 + 0.08), 1e-12));
  EXPECT_TRUE(LinkPos(sawyer_, poses, "right_l1").isApprox(V(0.081, 0.05, z0 + 0.317), 1e-12));
  EXPECT_TRUE(LinkPos(sawyer_, poses, "right_l2").isApprox(V(0.221, 0.1925, z0 + 0.317), 1e-12));
  EXPECT_TRUE(LinkPos(sawyer_, poses, "right_l3").isApprox(V(0.481, 0.1505, z0 + 0.317), 1e-12));
  EXPECT_TRUE(LinkPos(sawyer_, poses, "right_l4").isApprox(V(0.606, 0.024, z0 + 0.317), 1e-12));
  EXPECT_TRUE(LinkPos(sawyer_, poses, "right_l5").isApprox(V(0.881, 0.055, z0 + 0.317), 1e-12));
  EXPECT_TRUE(LinkPos(sawyer_, poses, "right_l6").isApprox(V(0.991, 0.1603, z0 + 0.317), 1e-12));
  EXPECT_TRUE(LinkPos(sawyer_, poses, "right_hand").isApprox(V(1.0155, 0.1603, z0 + 0.317), 1e-12));
  // the hand's z points along +x, so the tool stacks forward: cloth centre at
  // hand + 0.03 + 0.035 + 0.0075 m along x
  EXPECT_TRUE(LinkPos(sawyer_, poses, "tool_cloth")
                  .isApprox(V(1.0155 + 0.0725, 0.1603, z0 + 0.317), 1e-12));
}

TEST_F(SawyerKinematics, BaseRotationByHand) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[0] = kPi / 2;  // j0 about the vertical through the arm base: (x, y) -> (-y, x)
  std::vector<Eigen::Isometry3d> poses;
  forwardKinematics(sawyer_, q, poses);
  EXPECT_TRUE(LinkPos(sawyer_, poses, "right_hand").isApprox(V(-0.1603, 1.0155, 0.75 + 0.317), 1e-12));
}

TEST_F(SawyerKinematics, RandomPosesMatchHandChain) {
  struct Origin {
    Eigen::Vector3d xyz, rpy;
  };
  const Origin origins[] = {{V(0, 0, 0.08), V(0, 0, 0)},
                            {V(0.081, 0.05, 0.237), V(-kPi / 2, kPi / 2, 0)},
                            {V(0, -0.14, 0.1425), V(kPi / 2, 0, 0)},
                            {V(0, -0.042, 0.26), V(-kPi / 2, 0, 0)},
                            {V(0, -0.125, -0.1265), V(kPi / 2, 0, 0)},
                            {V(0, 0.031, 0.275), V(-kPi / 2, 0, 0)},
                            {V(0, -0.11, 0.1053), V(-kPi / 2, -0.17453, kPi)}};
  std::mt19937 rng(11);
  std::vector<Eigen::Isometry3d> poses;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = RandomInLimits(sawyer_, rng);
    forwardKinematics(sawyer_, q, poses);
    Eigen::Vector3d p = V(0, 0, 0.75);
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    for (int i = 0; i < 7; ++i) {
      p += r * origins[i].xyz;
      r = r * Rpy(origins[i].rpy.x(), origins[i].rpy.y(), origins[i].rpy.z()) * Rz(q[i]);
      const Eigen::Isometry3d& f = poses[sawyer_.linkIndex("right_l" + std::to_string(i))];
      EXPECT_TRUE(f.translation().isApprox(p, 1e-12)) << i;
      EXPECT_TRUE(f.linear().isApprox(r, 1e-12)) << i;
    }
    const Eigen::Vector3d hand = p + r * V(0, 0, 0.0245);
    EXPECT_TRUE(LinkPos(sawyer_, poses, "right_hand").isApprox(hand, 1e-12));
  }
}

// ---- Jacobian against central differences of FK

void CheckJacobian(const RobotModel& m, const std::string& link_name,
                   const Eigen::Vector3d& point, int seed) {
  const int link = m.linkIndex(link_name);
  ASSERT_GE(link, 0);
  std::mt19937 rng(seed);
  std::vector<Eigen::Isometry3d> poses, plus, minus;
  Eigen::MatrixXd jac(6, m.numDofs());
  const double h = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = RandomInLimits(m, rng, 0.05);
    forwardKinematics(m, q, poses);
    pointJacobian(m, poses, link, point, jac);
    for (int d = 0; d < m.numDofs(); ++d) {
      Eigen::VectorXd qp = q, qm = q;
      qp[d] += h;
      qm[d] -= h;
      forwardKinematics(m, qp, plus);
      forwardKinematics(m, qm, minus);
      const Eigen::Vector3d dp = (plus[link] * point - minus[link] * point) / (2 * h);
      const Eigen::Vector3d dw =
          Vee(plus[link].linear() * minus[link].linear().transpose()) / (2 * h);
      EXPECT_LT((jac.col(d).head<3>() - dp).norm(), 1e-7) << link_name << " dof " << d;
      EXPECT_LT((jac.col(d).tail<3>() - dw).norm(), 1e-7) << link_name << " dof " << d;
    }
  }
}

TEST_F(SawyerKinematics, JacobianMatchesFiniteDifferences) {
  CheckJacobian(sawyer_, "tool_cloth", V(0.01, -0.02, 0.0025), 3);
  CheckJacobian(sawyer_, "right_l3", V(0.05, 0.0, 0.1), 4);
}

TEST_F(NaoKinematics, JacobianMatchesFiniteDifferencesAndIgnoresOtherArm) {
  CheckJacobian(nao_, "l_gripper", V(0.02, 0.01, -0.01), 5);
  CheckJacobian(nao_, "RForeArm", V(0.03, 0.0, 0.0), 6);
  std::vector<Eigen::Isometry3d> poses;
  forwardKinematics(nao_, Eigen::VectorXd::Constant(10, 0.1), poses);
  Eigen::MatrixXd jac(6, 10);
  pointJacobian(nao_, poses, nao_.linkIndex("l_gripper"), V(0, 0, 0), jac);
  for (int d = 0; d < 10; ++d) {
    if (nao_.dofJoint(d).name[0] == 'R') {
      EXPECT_EQ(jac.col(d).norm(), 0.0) << d;
    }
  }
}

TEST(Kinematics, PrismaticAndContinuousJoints) {
  const RobotModel m = LoadUrdfFromString(R"(<robot name="pc">
    <link name="a"/><link name="b"/><link name="c"/>
    <joint name="slide" type="prismatic"><parent link="a"/><child link="b"/>
      <origin xyz="1 0 0"/><axis xyz="0 1 0"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <joint name="spin" type="continuous"><parent link="b"/><child link="c"/>
      <origin xyz="0 0 1"/><axis xyz="1 0 0"/></joint>
  </robot>)", "pc.urdf");
  std::vector<Eigen::Isometry3d> poses;
  forwardKinematics(m, V(0.5, kPi / 2, 0).head<2>(), poses);
  EXPECT_TRUE(poses[1].translation().isApprox(V(1, 0.5, 0)));
  EXPECT_TRUE(poses[2].translation().isApprox(V(1, 0.5, 1)));
  EXPECT_TRUE(poses[2].linear().isApprox(Rx(kPi / 2), 1e-12));
  CheckJacobian(m, "c", V(0, 0.3, 0.2), 9);
}

// ---- inverse kinematics

TEST_F(SawyerKinematics, IkReachesRandomReachableFullPoseTargets) {
  const int hand = sawyer_.linkIndex("tool_cloth");
  IkOptions opt;
  opt.max_iterations = 200;
  IkSolver solver(sawyer_, opt);
  std::mt19937 rng(2024);
  std::vector<Eigen::Isometry3d> poses;
  const Eigen::VectorXd lo = lowerLimits(sawyer_), hi = upperLimits(sawyer_);
  int reached = 0;
  for (int t = 0; t < 50; ++t) {
    const Eigen::VectorXd q_true = RandomInLimits(sawyer_, rng, 0.02);
    forwardKinematics(sawyer_, q_true, poses);
    IkTarget target;
    target.link = hand;
    target.point_in_link = V(0, 0, 0.0025);  // the cloth's contact face
    target.position = poses[hand] * target.point_in_link;
    target.orientation = poses[hand].linear();
    // start from a perturbed copy of the answer's neighbourhood: a nearby
    // seed as in tracking, but far enough (up to 0.6 rad per joint) to need
    // many iterations
    Eigen::VectorXd q = q_true;
    std::uniform_real_distribution<double> noise(-0.6, 0.6);
    for (int d = 0; d < 7; ++d) q[d] += noise(rng);
    const IkResult r = solver.solve(target, q);
    EXPECT_TRUE(r.success) << "target " << t << " pos err " << r.position_error << " rot err "
                           << r.orientation_error << " after " << r.iterations;
    reached += r.success;
    EXPECT_TRUE(((q - lo).array() >= 0).all() && ((hi - q).array() >= 0).all());
    // check the claim independently with a fresh FK
    forwardKinematics(sawyer_, q, poses);
    if (r.success) {
      EXPECT_LE((poses[hand] * target.point_in_link - target.position).norm(), 1e-3);
      const double angle = Eigen::AngleAxisd(poses[hand].linear().transpose() *
                                             target.orientation).angle();
      EXPECT_LE(std::abs(angle), 0.5 * kPi / 180);
    }
  }
  EXPECT_EQ(reached, 50);
}

TEST_F(SawyerKinematics, IkFromHomePoseReachesRandomTargets) {
  // a harder start: always the same home pose, far from most targets; a few
  // of those need the random restarts to leave a local minimum
  const int hand = sawyer_.linkIndex("right_hand");
  IkOptions opt;
  opt.max_iterations = 300;
  opt.random_restarts = 10;
  IkSolver solver(sawyer_, opt);
  std::mt19937 rng(99);
  std::vector<Eigen::Isometry3d> poses;
  int reached = 0;
  const int kTargets = 50;
  for (int t = 0; t < kTargets; ++t) {
    const Eigen::VectorXd q_true = RandomInLimits(sawyer_, rng, 0.02);
    forwardKinematics(sawyer_, q_true, poses);
    IkTarget target;
    target.link = hand;
    target.position = poses[hand].translation();
    target.orientation = poses[hand].linear();
    Eigen::VectorXd q(7);
    q << 0, -0.8, 0, 1.6, 0, 0.8, 0;
    reached += solver.solve(target, q).success;
  }
  EXPECT_EQ(reached, kTargets);
}

TEST_F(NaoKinematics, PositionOnlyIkRespectsLimitsAndWeights) {
  const int hand = nao_.linkIndex("l_gripper");
  IkOptions opt;
  opt.max_iterations = 200;
  Eigen::VectorXd w = Eigen::VectorXd::Ones(10);
  w[dof("LWristYaw")] = 0.0;  // frozen
  opt.joint_weights = w;
  opt.random_restarts = 5;  // a 4-dof arm with tight limits has local minima
  IkSolver solver(nao_, opt);
  std::mt19937 rng(5);
  std::vector<Eigen::Isometry3d> poses;
  const Eigen::VectorXd lo = lowerLimits(nao_), hi = upperLimits(nao_);
  for (int t = 0; t < 50; ++t) {
    Eigen::VectorXd q_true = RandomInLimits(nao_, rng, 0.02);
    q_true[dof("LWristYaw")] = 0.0;
    forwardKinematics(nao_, q_true, poses);
    IkTarget target;
    target.link = hand;
    target.point_in_link = V(0.03, 0, 0);
    target.position = poses[hand] * target.point_in_link;
    target.position_only = true;
    Eigen::VectorXd q = Eigen::VectorXd::Zero(10);
    q[dof("LElbowRoll")] = -0.5;
    clampToLimits(nao_, q);  // RElbowRoll's range excludes 0
    const Eigen::VectorXd right_before = q.tail<5>();
    const IkResult r = solver.solve(target, q);
    EXPECT_TRUE(r.success) << t << " err " << r.position_error << " after " << r.iterations;
    EXPECT_EQ(r.orientation_error, 0.0);
    EXPECT_TRUE(((q - lo).array() >= 0).all() && ((hi - q).array() >= 0).all());
    EXPECT_EQ(q[dof("LWristYaw")], 0.0);
    EXPECT_EQ(q.tail<5>(), right_before);  // the right arm cannot move the left hand
  }
}

TEST_F(SawyerKinematics, UnreachableTargetEndsClampedAndClosest) {
  const int hand = sawyer_.linkIndex("right_hand");
  IkSolver solver(sawyer_);
  IkTarget target;
  target.link = hand;
  target.position = V(3.0, 0.0, 1.0);  // 3 m away: beyond reach
  target.position_only = true;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  const IkResult r = solver.solve(target, q);
  EXPECT_FALSE(r.success);
  // the arm stretches toward it: the remaining error is about distance - reach
  EXPECT_LT(r.position_error, 3.0 - 0.9);
  const Eigen::VectorXd lo = lowerLimits(sawyer_), hi = upperLimits(sawyer_);
  EXPECT_TRUE(((q - lo).array() >= 0).all() && ((hi - q).array() >= 0).all());
}

TEST_F(SawyerKinematics, RestBiasPullsRedundancyTowardRestPose) {
  const int hand = sawyer_.linkIndex("right_hand");
  std::vector<Eigen::Isometry3d> poses;
  Eigen::VectorXd q0(7);
  q0 << 0.3, -0.6, 0.4, 1.2, -0.3, 0.9, 0.2;
  forwardKinematics(sawyer_, q0, poses);
  IkTarget target;
  target.link = hand;
  target.position = poses[hand].translation();
  target.position_only = true;  // 4 redundant dofs
  IkOptions opt;
  Eigen::VectorXd q_rest = q0;
  q_rest[2] += 0.5;  // a rest pose that differs in a redundant direction
  opt.q_rest = q_rest;
  opt.rest_gain = 0.5;
  IkSolver solver(sawyer_, opt);
  Eigen::VectorXd q = q0;
  const double before = (q - q_rest).norm();
  // called every control step with the same target, as DMP execution does
  for (int step = 0; step < 200; ++step) {
    const IkResult r = solver.solve(target, q);
    ASSERT_TRUE(r.success) << step;
  }
  forwardKinematics(sawyer_, q, poses);
  EXPECT_LT((poses[hand].translation() - target.position).norm(), 1e-3);
  const Eigen::VectorXd r = q_rest - q;
  EXPECT_LT(r.norm(), 0.8 * before);
  // At the closest on-target q, what is left of q_rest - q cannot be removed
  // by self-motion: it lies in the row space of J (J^T x = r solvable).
  Eigen::MatrixXd jac(6, 7);
  pointJacobian(sawyer_, poses, hand, Eigen::Vector3d::Zero(), jac);
  const Eigen::MatrixXd jt = jac.topRows(3).transpose();
  const Eigen::VectorXd x = jt.colPivHouseholderQr().solve(r);
  EXPECT_LT((jt * x - r).norm(), 0.05 * r.norm());
}

TEST_F(SawyerKinematics, FkJacobianAndIkDoNotAllocate) {
  const int hand = sawyer_.linkIndex("tool_cloth");
  std::vector<Eigen::Isometry3d> poses(sawyer_.links.size());
  Eigen::MatrixXd jac(6, 7);
  Eigen::VectorXd q(7);
  q << 0.1, -0.5, 0.2, 1.0, 0.1, 0.6, 0.0;
  IkOptions opt;
  opt.q_rest = Eigen::VectorXd::Zero(7);
  opt.rest_gain = 0.1;
  opt.random_restarts = 2;
  IkSolver solver(sawyer_, opt);
  forwardKinematics(sawyer_, q, poses);
  IkTarget full;
  full.link = hand;
  full.position = poses[hand].translation() + V(0.05, -0.03, 0.02);
  full.orientation = poses[hand].linear() * Rz(0.2);
  IkTarget pos_only = full;
  pos_only.position_only = true;
  IkTarget unreachable = pos_only;  // fails, so the restarts run too
  unreachable.position = V(2.5, 0, 1);
  solver.solve(full, q);  // warm-up (first calls may initialise library state)

  testing_util::AllocationCounter count;
  for (int i = 0; i < 10; ++i) {
    forwardKinematics(sawyer_, q, poses);
    pointJacobian(sawyer_, poses, hand, V(0, 0, 0.01), jac);
    full.position.x() += 0.001;
    solver.solve(full, q);
    pos_only.position.y() += 0.001;
    solver.solve(pos_only, q);
  }
  solver.solve(unreachable, q);
  EXPECT_EQ(count.count(), 0);
}

}  // namespace
}  // namespace tb
