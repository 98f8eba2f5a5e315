#include "engine/physics/world.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <thread>

#include <gtest/gtest.h>

#include "tests/common/alloc_counter.h"

namespace tb {
namespace {

constexpr double kG = 9.81;

Eigen::Isometry3d At(double x, double y, double z) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(x, y, z);
  return t;
}

Geometry Box(const Eigen::Vector3d& size, const Eigen::Isometry3d& origin = Eigen::Isometry3d::Identity()) {
  Geometry g;
  g.type = GeometryType::kBox;
  g.size = size;
  g.origin = origin;
  return g;
}

Geometry Sphere(double r, const Eigen::Isometry3d& origin = Eigen::Isometry3d::Identity()) {
  Geometry g;
  g.type = GeometryType::kSphere;
  g.size = Eigen::Vector3d(r, 0, 0);
  g.origin = origin;
  return g;
}

// A chain hanging from a fixed base: each link a 'bob' of mass m at (0,0,-L)
// of its joint (a small solid sphere), joints about `axis` at the previous
// bob. Links are listed parent first, like the URDF loader does.
RobotModel MakeChain(int n, double length, double mass, double effort,
                     JointType type = JointType::kRevolute,
                     const Eigen::Vector3d& axis = Eigen::Vector3d::UnitY()) {
  RobotModel m;
  m.name = "chain";
  Link base;
  base.name = "base";
  m.links.push_back(base);
  for (int i = 1; i <= n; ++i) {
    Link l;
    l.name = "link" + std::to_string(i);
    l.parent_joint = i - 1;
    l.inertial.mass = mass;
    l.inertial.com = Eigen::Vector3d(0, 0, -length);
    l.inertial.inertia = Eigen::Matrix3d::Identity() * 0.4 * mass * 0.02 * 0.02;
    l.collisions.push_back(Sphere(0.02, At(0, 0, -length)));
    m.links.push_back(l);
    Joint j;
    j.name = "j" + std::to_string(i);
    j.type = type;
    j.parent_link = i - 1;
    j.child_link = i;
    j.origin = i == 1 ? Eigen::Isometry3d::Identity() : At(0, 0, -length);
    j.axis = axis;
    j.lower = -2.5;
    j.upper = 2.5;
    j.effort = effort;
    j.dof = i - 1;
    m.joints.push_back(j);
    m.dof_joints.push_back(i - 1);
  }
  return m;
}

// Appends a link with a box collision, fixed to `parent` at `origin`.
void AddFixedBoxLink(RobotModel& m, const std::string& name, int parent, const Eigen::Isometry3d& origin, double mass,
                     const Eigen::Matrix3d& inertia, const Eigen::Vector3d& box) {
  Link link;
  link.name = name;
  link.parent_joint = int(m.joints.size());
  link.inertial.mass = mass;
  link.inertial.inertia = inertia;
  link.collisions.push_back(Box(box));
  m.links.push_back(link);
  Joint fixed;
  fixed.name = name + "_mount";
  fixed.type = JointType::kFixed;
  fixed.parent_link = parent;
  fixed.child_link = int(m.links.size()) - 1;
  fixed.origin = origin;
  m.joints.push_back(fixed);
}

// rotation angle about y of a rotation that is one
double AngleAboutY(const Eigen::Matrix3d& r) { return std::atan2(r(0, 2), r(0, 0)); }

void StepFor(World& w, double seconds) {
  const int n = static_cast<int>(std::lround(seconds / w.options().timestep));
  for (int i = 0; i < n; ++i) ASSERT_EQ(w.step(), StepStatus::kOk) << w.divergenceMessage();
}

TEST(WorldTest, RestingBoxContactForceEqualsWeight) {
  World w;
  w.addGroundPlane();
  BodySpec box;
  box.name = "crate";
  box.group = "box";
  box.mass = 2.5;
  box.pose = At(0.1, -0.2, 0.06);
  box.shapes.push_back({Box(Eigen::Vector3d(0.2, 0.3, 0.1)), nullptr});
  const BodyId id = w.addBody(box);
  StepFor(w, 1.5);
  const ContactTotal t = w.contactTotal("box", "ground");
  EXPECT_EQ(t.count, 4);
  EXPECT_NEAR(t.force, 2.5 * kG, 0.01 * 2.5 * kG);
  EXPECT_NEAR(t.force_on_a.z(), 2.5 * kG, 0.01 * 2.5 * kG);
  // reversed order: same magnitude, force on the ground points down
  EXPECT_DOUBLE_EQ(w.contactTotal("ground", "box").force, t.force);
  EXPECT_NEAR(w.contactTotal("ground", "box").force_on_a.z(), -2.5 * kG, 0.01 * 2.5 * kG);
  for (const Contact& c : w.contacts()) {
    EXPECT_EQ(c.body_a, id);
    EXPECT_EQ(w.groupName(c.group_a), "box");
    EXPECT_EQ(w.groupName(c.group_b), "ground");
    EXPECT_NEAR(c.normal.z(), 1.0, 1e-9);  // from the ground (b) up into the box (a)
    EXPECT_NEAR(c.position.z(), 0.0, 1e-3);
  }
  EXPECT_NEAR(w.bodyPose(id).translation().z(), 0.05, 1e-3);
  EXPECT_EQ(w.contactTotal("box", "nobody").count, 0);
}

// A compliant group is a spring k along the normal: at rest a body of weight
// m g sinks m g / k (plus ODE's surface layer) whatever the number of contact
// points, and two compliant groups add in series (1/k = 1/k1 + 1/k2).
TEST(WorldTest, CompliantGroupSinksByWeightOverStiffness) {
  WorldOptions o;
  o.contact_surface_layer = 1e-4;
  struct Case {
    const char* name;
    Geometry shape;
    double half_height;  // body origin above its lowest point
    double k_ground, k_body, k_expected;
  };
  const Case cases[] = {
      {"box on soft ground (4 contacts)", Box(Eigen::Vector3d(0.2, 0.3, 0.1)), 0.05, 2000.0, 0.0, 2000.0},
      {"sphere on soft ground (1 contact)", Sphere(0.05), 0.05, 2000.0, 0.0, 2000.0},
      {"soft box on soft ground (series)", Box(Eigen::Vector3d(0.2, 0.3, 0.1)), 0.05, 3000.0, 6000.0, 2000.0},
  };
  // a 1.5 kg body of group "body" released 1 mm above the ground
  auto drop = [](World& w, const Geometry& shape, double half_height) {
    BodySpec b;
    b.name = "body";
    b.group = "body";
    b.mass = 1.5;
    b.pose = At(0, 0, half_height + 0.001);
    b.shapes.push_back({shape, nullptr});
    return w.addBody(b);
  };
  for (const Case& c : cases) {
    World w(o);
    w.addGroundPlane();
    w.setGroupCompliance("ground", c.k_ground, 0.1 * c.k_ground);  // c/k = 0.1 s: damped within 1 s
    const BodyId id = drop(w, c.shape, c.half_height);
    if (c.k_body > 0) w.setGroupCompliance("body", c.k_body, 0.1 * c.k_body);
    StepFor(w, 3.0);
    const double sink = c.half_height - w.bodyPose(id).translation().z();
    const double expected = 1.5 * kG / c.k_expected + o.contact_surface_layer;
    EXPECT_NEAR(sink, expected, 0.02 * expected) << c.name;
    EXPECT_NEAR(w.contactTotal("body", "ground").force, 1.5 * kG, 0.01 * 1.5 * kG) << c.name;
  }
  // rigid (the default) sinks less than a millimetre; bad values throw
  World rigid(o);
  rigid.addGroundPlane();
  const BodyId id = drop(rigid, Sphere(0.05), 0.05);
  StepFor(rigid, 1.0);
  EXPECT_LT(0.05 - rigid.bodyPose(id).translation().z(), 1e-3);
  EXPECT_THROW(rigid.setGroupCompliance("ground", -1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(rigid.setGroupCompliance("ground", 0.0, 5.0), std::invalid_argument);
}

TEST(WorldTest, SphereOnStaticTrimeshCarriesItsWeight) {
  World w;
  const MeshData slab = MakeBox(Eigen::Vector3d(1.0, 1.0, 0.2));
  BodySpec bed;
  bed.name = "bed";
  bed.group = "bed";
  bed.type = BodyType::kStatic;
  bed.pose = At(0, 0, -0.1);
  Geometry g;
  g.type = GeometryType::kMesh;
  bed.shapes.push_back({g, &slab});
  w.addBody(bed);
  BodySpec ball;
  ball.name = "ball";
  ball.group = "ball";
  ball.mass = 0.7;
  ball.pose = At(0.05, 0.02, 0.06);
  ball.shapes.push_back({Sphere(0.05), nullptr});
  const BodyId id = w.addBody(ball);
  StepFor(w, 1.0);
  const ContactTotal t = w.contactTotal("ball", "bed");
  EXPECT_GE(t.count, 1);
  EXPECT_NEAR(t.force, 0.7 * kG, 0.02 * 0.7 * kG);
  EXPECT_NEAR(w.bodyPose(id).translation().z(), 0.05, 2e-3);
}

TEST(WorldTest, InertiaFromShapesMatchesSolidBox) {
  // a box's inertia about a horizontal axis decides how fast a torque spins it
  WorldOptions o;
  o.gravity.setZero();
  World w(o);
  BodySpec b;
  b.name = "b";
  b.mass = 3.0;
  b.shapes.push_back({Box(Eigen::Vector3d(0.2, 0.4, 0.6)), nullptr});
  const BodyId id = w.addBody(b);
  // torque 1 N m about x for one step: w = tau dt / Ixx, Ixx = m (y^2+z^2)/12
  const double ixx = 3.0 * (0.16 + 0.36) / 12.0;
  w.addForce(id, Eigen::Vector3d(0, 0, 5.0), Eigen::Vector3d(0, 0.1, 0));
  w.addForce(id, Eigen::Vector3d(0, 0, -5.0), Eigen::Vector3d(0, -0.1, 0));
  ASSERT_EQ(w.step(), StepStatus::kOk);
  const Eigen::Vector3d v = w.pointVelocity(id, Eigen::Vector3d(0, 0.1, 0));
  EXPECT_NEAR(v.z(), 0.1 * 1.0 * 1e-3 / ixx, 1e-9);
}

TEST(WorldTest, PdServoSettlesOnePendulum) {
  World w;
  const RobotModel m = MakeChain(1, 0.5, 1.0, 10.0);
  const int r = w.addRobot(m, At(0, 0, 1.0), Eigen::VectorXd::Zero(1));
  Eigen::VectorXd target(1);
  target << 0.8;
  w.setJointTargets(r, target);
  StepFor(w, 2.0);
  EXPECT_NEAR(w.q(r)[0], 0.8, 1e-3);
  EXPECT_NEAR(w.qd(r)[0], 0.0, 1e-3);
  // independent of the joint reading: the bob hangs at R_y(q) (0,0,-L)
  const Eigen::Isometry3d link = w.linkPose(r, 1);
  EXPECT_NEAR(AngleAboutY(link.linear()), w.q(r)[0], 1e-6);
  const Eigen::Vector3d bob = link * Eigen::Vector3d(0, 0, -0.5);
  EXPECT_NEAR(bob.x(), -0.5 * std::sin(0.8), 1e-3);
  EXPECT_NEAR(bob.z(), 1.0 - 0.5 * std::cos(0.8), 1e-3);
}

TEST(WorldTest, PdServoSettlesTwoLinkPendulum) {
  World w;
  const RobotModel m = MakeChain(2, 0.4, 1.0, 20.0);
  const int r = w.addRobot(m, At(0, 0, 1.0), Eigen::VectorXd::Zero(2));
  Eigen::VectorXd target(2);
  target << 0.5, -0.7;
  w.setJointTargets(r, target);
  StepFor(w, 3.0);
  EXPECT_NEAR(w.q(r)[0], 0.5, 2e-3);
  EXPECT_NEAR(w.q(r)[1], -0.7, 2e-3);
  EXPECT_NEAR(AngleAboutY(w.linkPose(r, 2).linear()), -0.2, 2e-3);
}

TEST(WorldTest, EffortLimitCapsServoTorque) {
  // no gravity compensation, target horizontal, effort half of m g L: the
  // saturated servo balances gravity where m g L sin(q) = effort, q = 30 deg
  World w;
  const double mass = 1.0, len = 0.5, effort = 0.5 * mass * kG * len;
  RobotModel m = MakeChain(1, len, mass, effort);
  m.joints[0].damping = 1.5;  // N m s/rad: a saturated servo has no damping of its own
  RobotOptions opt;
  opt.gravity_compensation = false;
  const int r = w.addRobot(m, At(0, 0, 1.0), Eigen::VectorXd::Zero(1), opt);
  Eigen::VectorXd target(1);
  target << 1.5;
  w.setJointTargets(r, target);
  double max_effort = 0.0;
  for (int i = 0; i < 4000; ++i) {
    ASSERT_EQ(w.step(), StepStatus::kOk);
    max_effort = std::max(max_effort, std::abs(w.jointEfforts(r)[0]));
  }
  EXPECT_LE(max_effort, effort + 1e-12);
  EXPECT_NEAR(w.jointEfforts(r)[0], effort, 1e-9);
  // the bob's inertia is tiny (solid 2 cm sphere), so the equilibrium is that of a point mass
  EXPECT_NEAR(w.q(r)[0], std::asin(0.5), 2e-3);
}

TEST(WorldTest, JointStopsAndSoftLimits) {
  WorldOptions o;
  o.gravity.setZero();
  World w(o);
  RobotModel m = MakeChain(2, 0.3, 1.0, 20.0);
  m.joints[0].lower = -0.5;  // fits ODE's +-pi window: hard stop
  m.joints[0].upper = 0.5;
  m.joints[1].lower = -3.8;  // Sawyer j1-like range: wider than +-pi, soft limit
  m.joints[1].upper = 2.27;
  const int r = w.addRobot(m, At(0, 0, 0), Eigen::VectorXd::Zero(2));
  Eigen::VectorXd target(2);
  target << 1.0, -4.5;
  w.setJointTargets(r, target);
  StepFor(w, 2.0);
  EXPECT_NEAR(w.q(r)[0], 0.5, 0.01);
  EXPECT_NEAR(w.q(r)[1], -3.8, 0.05);
}

TEST(WorldTest, ContinuousJointUnwraps) {
  WorldOptions o;
  o.gravity.setZero();
  World w(o);
  const RobotModel m = MakeChain(1, 0.3, 1.0, 20.0, JointType::kContinuous, Eigen::Vector3d::UnitZ());
  const int r = w.addRobot(m, At(0, 0, 0), Eigen::VectorXd::Zero(1));
  Eigen::VectorXd target(1);
  target << 4.0;
  w.setJointTargets(r, target);
  StepFor(w, 2.0);
  EXPECT_NEAR(w.q(r)[0], 4.0, 2e-3);
  const Eigen::Matrix3d rot = w.linkPose(r, 1).linear();
  EXPECT_NEAR(std::atan2(rot(1, 0), rot(0, 0)), 4.0 - 2 * M_PI, 2e-3);
}

TEST(WorldTest, TeachModeArmIsPushedAndStaysPut) {
  World w;
  const RobotModel m = MakeChain(2, 0.4, 1.0, 20.0);
  Eigen::VectorXd q0(2);
  q0 << 0.6, -0.4;
  const int r = w.addRobot(m, At(0, 0, 1.0), q0);
  w.setTeachMode(r, true);
  // left alone: gravity compensated, so no drift
  StepFor(w, 1.0);
  EXPECT_NEAR(w.q(r)[0], 0.6, 1e-4);
  EXPECT_NEAR(w.q(r)[1], -0.4, 1e-4);
  // push the tip sideways for 0.3 s
  const BodyId tip = w.linkBody(r, 2);
  for (int i = 0; i < 300; ++i) {
    const Eigen::Vector3d p = w.linkPose(r, 2) * Eigen::Vector3d(0, 0, -0.4);
    w.addForce(tip, Eigen::Vector3d(3.0, 0, 0), p);
    ASSERT_EQ(w.step(), StepStatus::kOk);
  }
  StepFor(w, 2.0);  // released: the joint damping stops it
  const Eigen::VectorXd after = w.q(r);
  EXPECT_GT((after - q0).norm(), 0.1);
  StepFor(w, 2.0);
  EXPECT_LT((w.q(r) - after).norm(), 1e-4);
  EXPECT_LT(w.qd(r).norm(), 1e-4);
  // leaving teach mode holds the pose where it was left
  w.setTeachMode(r, false);
  EXPECT_LT((w.jointTargets(r) - w.q(r)).norm(), 1e-12);
  StepFor(w, 1.0);
  EXPECT_LT((w.q(r) - after).norm(), 1e-3);
}

TEST(WorldTest, PerturbationSpringPullsFreeBodyToTarget) {
  WorldOptions o;
  o.gravity.setZero();
  World w(o);
  BodySpec b;
  b.name = "free";
  b.mass = 1.5;
  b.shapes.push_back({Box(Eigen::Vector3d(0.1, 0.1, 0.1)), nullptr});
  const BodyId id = w.addBody(b);
  // grabbed at the centre of mass: a critically damped spring, x(t) = x0 (1 + wt) e^-wt
  const Eigen::Vector3d target(0.6, -0.3, 0.2);
  w.setPerturbation(id, Eigen::Vector3d::Zero(), target, 100.0);
  const double start = (w.perturbationPoint() - target).norm();
  double previous = start;
  for (int i = 1; i <= 1000; ++i) {
    ASSERT_EQ(w.step(), StepStatus::kOk);
    const double d = (w.perturbationPoint() - target).norm();
    EXPECT_LE(d, previous + 1e-12);  // no overshoot
    previous = d;
  }
  const double wt = 10.0 * 1.0;
  EXPECT_NEAR(previous, start * (1 + wt) * std::exp(-wt), 2e-3 * start);
  // grabbed off centre the body also swings about the grab point, but the point still arrives
  const Eigen::Vector3d target2(-0.2, 0.4, 0.0);
  w.setPerturbation(id, Eigen::Vector3d(0.05, 0, 0.05), target2, 100.0);
  StepFor(w, 3.0);
  EXPECT_LT((w.perturbationPoint() - target2).norm(), 0.01);
  w.clearPerturbation();
  EXPECT_FALSE(w.hasPerturbation());
}

TEST(WorldTest, PerturbationDragsRobotLinkInTeachMode) {
  World w;
  const RobotModel m = MakeChain(2, 0.4, 1.0, 20.0);
  const int r = w.addRobot(m, At(0, 0, 1.0), Eigen::VectorXd::Zero(2));
  w.setTeachMode(r, true);
  const Eigen::Vector3d target(-0.3, 0, 0.4);  // reachable: |target - base| < 0.8
  w.setPerturbation(w.linkBody(r, 2), Eigen::Vector3d(0, 0, -0.4), target, 100.0);
  StepFor(w, 3.0);
  EXPECT_LT((w.perturbationPoint() - target).norm(), 0.02);
}

TEST(WorldTest, FixedJointsMergeIntoOneBodyWithGroupOverrides) {
  World w;
  RobotModel m = MakeChain(1, 0.5, 1.0, 10.0);
  Eigen::Isometry3d mount = At(0, 0, -0.55);
  mount.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  AddFixedBoxLink(m, "tool_pad", 1, mount, 0.2, Eigen::Matrix3d::Zero(), Eigen::Vector3d(0.1, 0.05, 0.01));
  RobotOptions opt;
  opt.link_groups = {{"tool_pad", "tool"}};
  Eigen::VectorXd q0(1);
  q0 << 0.4;
  const int r = w.addRobot(m, At(0, 0, 1.0), q0, opt);
  EXPECT_EQ(w.numBodies(), 2);  // base + (link1 with the tool)
  EXPECT_EQ(w.linkBody(r, 1), w.linkBody(r, 2));
  const Eigen::Isometry3d expect = w.linkPose(r, 1) * mount;
  EXPECT_LT((w.linkPose(r, 2).matrix() - expect.matrix()).norm(), 1e-12);
  EXPECT_GE(w.groupId("tool"), 0);
  EXPECT_EQ(w.groupName(w.bodyGroup(w.linkBody(r, 1))), "robot");
  // the tool presses on a static 'bed' under it: contacts are tool vs bed
  BodySpec bed;
  bed.name = "bed";
  bed.group = "bed";
  bed.type = BodyType::kStatic;
  const Eigen::Vector3d pad = w.linkPose(r, 2).translation();
  bed.pose = At(pad.x(), pad.y(), pad.z() - 0.2);
  bed.shapes.push_back({Box(Eigen::Vector3d(0.5, 0.5, 0.38)), nullptr});
  w.addBody(bed);
  StepFor(w, 0.5);
  EXPECT_GT(w.contactTotal("tool", "bed").count, 0);
  EXPECT_EQ(w.contactTotal("robot", "bed").count, 0);
}

// A 3-dof arm (yaw, pitch, pitch) servoed along a sinusoid next to a falling
// stack of boxes: the determinism scene.
struct DeterminismScene {
  World world;
  int robot = -1;
  explicit DeterminismScene() {
    world.addGroundPlane();
    for (int i = 0; i < 3; ++i) {
      BodySpec b;
      b.name = "box" + std::to_string(i);
      b.group = "stack";
      b.mass = 0.5 + 0.2 * i;
      b.pose = At(0.8 + 0.01 * i, 0.005 * i, 0.1 + 0.12 * i);
      b.pose.linear() = Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      b.shapes.push_back({Box(Eigen::Vector3d(0.1, 0.1, 0.1)), nullptr});
      world.addBody(b);
    }
    RobotModel m = MakeChain(3, 0.25, 0.8, 30.0);
    m.joints[0].axis = Eigen::Vector3d::UnitZ();
    robot = world.addRobot(m, At(0, 0, 1.0), Eigen::VectorXd::Zero(3));
  }
  void run(int steps) {
    Eigen::VectorXd target(3);
    for (int i = 0; i < steps; ++i) {
      const double t = world.time();
      target << std::sin(t), 0.5 * std::sin(2 * t), -0.8 * std::cos(1.5 * t) + 0.8;
      world.setJointTargets(robot, target);
      ASSERT_EQ(world.step(), StepStatus::kOk) << world.divergenceMessage();
    }
  }
};

TEST(WorldTest, SameSceneGivesBitwiseSameState) {
  DeterminismScene a, b;
  const uint64_t initial = a.world.stateHash();
  EXPECT_EQ(initial, b.world.stateHash());
  // interleaved, so no hidden global state can leak between worlds
  for (int chunk = 0; chunk < 50; ++chunk) {
    a.run(100);
    b.run(100);
  }
  EXPECT_EQ(a.world.stepCount(), 5000u);
  EXPECT_NEAR(a.world.time(), 5.0, 1e-12);
  EXPECT_NE(a.world.stateHash(), initial);
  EXPECT_EQ(a.world.stateHash(), b.world.stateHash());
  DeterminismScene c;
  c.run(5000);
  EXPECT_EQ(c.world.stateHash(), a.world.stateHash());
  EXPECT_GT(c.world.contactTotal("stack", "ground").count, 0);
}

TEST(WorldTest, SteadyStateStepDoesNotAllocate) {
  DeterminismScene scene;
  scene.world.setPerturbation(scene.world.findBody("box0"), Eigen::Vector3d::Zero(), Eigen::Vector3d(0.8, 0, 0.3), 50.0);
  scene.run(200);
  Eigen::VectorXd target = Eigen::VectorXd::Constant(3, 0.3);
  scene.world.setJointTargets(scene.robot, target);
  // every allocation counts, ODE's included: its step arena is sized once and reused
  testing_util::AllocationCounter count;
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(scene.world.step(), StepStatus::kOk);
  EXPECT_EQ(count.count(), 0);
  EXPECT_GT(scene.world.contacts().size(), 0u);
}

TEST(WorldTest, HugeVelocityDiverges) {
  World w;
  BodySpec b;
  b.name = "rocket";
  b.mass = 1.0;
  b.shapes.push_back({Sphere(0.1), nullptr});
  const BodyId id = w.addBody(b);
  w.setBodyVelocity(id, Eigen::Vector3d(1e4, 0, 0), Eigen::Vector3d::Zero());
  EXPECT_EQ(w.step(), StepStatus::kDiverged);
  EXPECT_TRUE(w.diverged());
  EXPECT_NE(w.divergenceMessage().find("rocket"), std::string::npos);
  EXPECT_NE(w.divergenceMessage().find("speed"), std::string::npos);
  EXPECT_EQ(w.step(), StepStatus::kDiverged);
  EXPECT_EQ(w.stepCount(), 0u);
}

// step() checks the state before the solver only when something set it since
// the last step's check: a velocity or a pose set between steps is still
// caught before ODE sees it (the step count stays put).
TEST(WorldTest, StateSetBetweenStepsIsCheckedBeforeTheSolver) {
  auto ball = [](World& w) {
    BodySpec b;
    b.name = "ball";
    b.mass = 1.0;
    b.pose = At(0, 0, 1);
    b.shapes.push_back({Sphere(0.1), nullptr});
    return w.addBody(b);
  };
  World a;
  const BodyId fast = ball(a);
  StepFor(a, 0.01);
  a.setBodyVelocity(fast, Eigen::Vector3d(1e4, 0, 0), Eigen::Vector3d::Zero());
  EXPECT_EQ(a.step(), StepStatus::kDiverged);
  EXPECT_NE(a.divergenceMessage().find("speed"), std::string::npos) << a.divergenceMessage();
  EXPECT_EQ(a.stepCount(), 10u);
  World b;
  const BodyId lost = ball(b);
  StepFor(b, 0.01);
  Eigen::Isometry3d nan = At(0, 0, 1);
  nan.translation().x() = std::numeric_limits<double>::quiet_NaN();
  b.setBodyPose(lost, nan);
  EXPECT_EQ(b.step(), StepStatus::kDiverged);
  EXPECT_NE(b.divergenceMessage().find("non-finite"), std::string::npos) << b.divergenceMessage();
  EXPECT_EQ(b.stepCount(), 10u);
}

TEST(WorldTest, NanTargetDiverges) {
  World w;
  const int r = w.addRobot(MakeChain(2, 0.4, 1.0, 20.0), At(0, 0, 1), Eigen::VectorXd::Zero(2));
  StepFor(w, 0.01);
  Eigen::VectorXd target(2);
  target << 0.1, std::numeric_limits<double>::quiet_NaN();
  w.setJointTargets(r, target);
  EXPECT_EQ(w.step(), StepStatus::kDiverged);
  EXPECT_NE(w.divergenceMessage().find("j2"), std::string::npos);
  EXPECT_EQ(w.stepCount(), 10u);
}

TEST(WorldTest, BadInputsThrow) {
  World w;
  EXPECT_THROW(w.addRobot(MakeChain(2, 0.4, 1.0, 20.0), At(0, 0, 1), Eigen::VectorXd::Zero(3)),
               std::invalid_argument);
  BodySpec b;
  b.name = "massless";
  b.mass = 0.0;
  EXPECT_THROW(w.addBody(b), std::invalid_argument);
  const int r = w.addRobot(MakeChain(1, 0.4, 1.0, 20.0), At(0, 0, 1), Eigen::VectorXd::Zero(1));
  EXPECT_THROW(w.setJointTargets(r, Eigen::VectorXd::Zero(2)), std::invalid_argument);
  EXPECT_THROW(w.setBodyPose(w.linkBody(r, 1), At(0, 0, 0)), std::invalid_argument);
}

TEST(WorldTest, SetRobotConfigurationTeleports) {
  World w;
  const int r = w.addRobot(MakeChain(2, 0.4, 1.0, 20.0), At(0, 0, 1), Eigen::VectorXd::Zero(2));
  Eigen::VectorXd q(2);
  q << 1.0, -0.5;
  w.setRobotConfiguration(r, q);
  EXPECT_NEAR(w.q(r)[0], 1.0, 1e-12);
  EXPECT_NEAR(AngleAboutY(w.linkPose(r, 2).linear()), 0.5, 1e-9);
  StepFor(w, 0.5);  // targets follow, so the servo holds it
  EXPECT_NEAR(w.q(r)[0], 1.0, 1e-3);
  EXPECT_NEAR(w.q(r)[1], -0.5, 1e-3);
}

// ---- kinematic drive (the preview physics) ------------------------------------

// The chain with a tool pad fixed under its last link, its own group.
RobotModel ChainWithPad(int n, double pad_mass) {
  RobotModel m = MakeChain(n, 0.3, 1.0, 20.0);
  AddFixedBoxLink(m, "pad", n, At(0, 0, -0.33), pad_mass, Eigen::Matrix3d::Identity() * 1e-4,
                  Eigen::Vector3d(0.1, 0.05, 0.01));
  return m;
}

// The world pose of every link at q: the chain's joint transforms composed
// by hand (an independent forward kinematics).
std::vector<Eigen::Isometry3d> ChainPoses(const RobotModel& m, const Eigen::Isometry3d& base, const Eigen::VectorXd& q) {
  std::vector<Eigen::Isometry3d> out(m.links.size(), base);
  for (const Joint& j : m.joints) {
    Eigen::Isometry3d t = out[size_t(j.parent_link)] * j.origin;
    if (j.type != JointType::kFixed) t.rotate(Eigen::AngleAxisd(q[j.dof], j.axis.normalized()));
    out[size_t(j.child_link)] = t;
  }
  return out;
}

TEST(WorldKinematicTest, LinksSitAtTheTargetsExactly) {
  World w;
  const RobotModel m = ChainWithPad(3, 0.2);
  RobotOptions opt;
  opt.kinematic = true;
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(3);
  const int r = w.addRobot(m, At(0, 0, 1.5), q0, opt);
  Eigen::VectorXd q(3), qd(3);
  q << 0.4, -0.7, 1.1;
  qd << 0.5, 0.2, -0.3;
  w.setJointTargets(r, q, qd);
  EXPECT_EQ(w.q(r), q);  // at once
  ASSERT_EQ(w.step(), StepStatus::kOk);
  // after one step the bodies moved on at FK's rate: q + h qd (the integration
  // of a kinematic body is linear, so compare with a tolerance of h^2)
  const double h = w.options().timestep;
  const Eigen::VectorXd q1 = q + h * qd;
  EXPECT_LT((w.q(r) - q1).norm(), 1e-15);
  std::vector<Eigen::Isometry3d> fk = ChainPoses(m, At(0, 0, 1.5), q1);
  for (int l = 0; l < int(m.links.size()); ++l)
    EXPECT_LT((w.linkPose(r, l).matrix() - fk[size_t(l)].matrix()).norm(), 1e-5) << "link " << l;
  // a new target with zero rate: exactly there, and staying there
  Eigen::VectorXd q2(3);
  q2 << -0.2, 0.3, 0.9;
  w.setJointTargets(r, q2);
  StepFor(w, 0.05);
  EXPECT_EQ(w.q(r), q2);
  fk = ChainPoses(m, At(0, 0, 1.5), q2);
  for (int l = 0; l < int(m.links.size()); ++l)
    EXPECT_LT((w.linkPose(r, l).matrix() - fk[size_t(l)].matrix()).norm(), 1e-12) << "link " << l;
  // pushing a kinematic link does nothing
  w.addForce(w.linkBody(r, 2), Eigen::Vector3d(100, 0, 0), w.linkPose(r, 2).translation());
  ASSERT_EQ(w.step(), StepStatus::kOk);
  EXPECT_LT((w.linkPose(r, 2).matrix() - fk[2].matrix()).norm(), 1e-12);
}

TEST(WorldKinematicTest, WristSpringGivesForceOverStiffness) {
  // the pad hangs on its spring; a steady push F moves it F / k (gravity is
  // compensated as on a servoed arm), and it comes back when released
  World w;
  const RobotModel m = ChainWithPad(2, 0.2);
  RobotOptions opt;
  opt.kinematic = true;
  opt.compliant_link = "pad";
  opt.wrist_stiffness = 2000.0;
  opt.wrist_damping = 20.0;
  const int r = w.addRobot(m, At(0, 0, 1.5), Eigen::VectorXd::Zero(2), opt);
  const BodyId pad = w.linkBody(r, 3);
  ASSERT_NE(pad, w.linkBody(r, 2));  // cut off its parent
  EXPECT_EQ(w.bodyType(pad), BodyType::kDynamic);
  EXPECT_EQ(w.bodyType(w.linkBody(r, 2)), BodyType::kKinematic);
  const Eigen::Vector3d rest = w.linkPose(r, 3).translation();
  StepFor(w, 0.2);
  EXPECT_LT((w.linkPose(r, 3).translation() - rest).norm(), 1e-9);  // no sag
  const Eigen::Vector3d f(3.0, 0.0, 5.0);
  for (int i = 0; i < 2000; ++i) {
    w.addForce(pad, f, w.linkPose(r, 3).translation());
    ASSERT_EQ(w.step(), StepStatus::kOk);
  }
  const Eigen::Vector3d d = w.linkPose(r, 3).translation() - rest;
  EXPECT_NEAR(d.x(), f.x() / 2000.0, 2e-5);  // 1.5 mm
  EXPECT_NEAR(d.z(), f.z() / 2000.0, 2e-5);  // 2.5 mm
  EXPECT_NEAR(d.y(), 0.0, 1e-9);
  StepFor(w, 1.0);
  EXPECT_LT((w.linkPose(r, 3).translation() - rest).norm(), 1e-6);
  // the wrist follows the arm: move the joints, the pad comes along
  Eigen::VectorXd q(2);
  q << 0.5, -0.4;
  w.setJointTargets(r, q);
  StepFor(w, 1.0);
  const Eigen::Isometry3d expect = ChainPoses(m, At(0, 0, 1.5), q)[3];
  EXPECT_LT((w.linkPose(r, 3).translation() - expect.translation()).norm(), 1e-6);
}

// The wrist from the arm (RobotOptions::wrist_from_arm): a steady push on the
// kinematic arm's pad moves it as the servoed arm would give, J Kp^-1 J^T F
// worked by hand for the hanging two-link chain, and as the dynamic arm in
// its own world gives under the same push.
TEST(WorldKinematicTest, ArmWristGivesWhatTheServoedArmGives) {
  const RobotModel m = ChainWithPad(2, 0.2);
  const Eigen::Vector3d f(3.0, 0.0, 0.0);
  // hanging straight down: the pad 0.63 m below joint 1 and 0.33 m below
  // joint 2, both about y; kp = effort x 20 = 400 N m/rad
  const double kp = 400.0, r1 = 0.63, r2 = 0.33;
  const double dx = (r1 * r1 + r2 * r2) / kp * f.x();  // 3.79 mm
  const double turn = -(r1 + r2) / kp * f.x();        // about y
  Eigen::Vector3d d[2];
  double angle[2];
  for (int kinematic = 0; kinematic < 2; ++kinematic) {
    World w;
    RobotOptions opt;
    if (kinematic) {
      opt.kinematic = true;
      opt.compliant_link = "pad";
      opt.wrist_from_arm = true;
      opt.wrist_gain_timestep = w.options().timestep;
    }
    const int r = w.addRobot(m, At(0, 0, 1.5), Eigen::VectorXd::Zero(2), opt);
    const BodyId pad = w.linkBody(r, 3);
    const Eigen::Isometry3d rest = w.linkPose(r, 3);
    StepFor(w, 0.2);
    EXPECT_LT((w.linkPose(r, 3).translation() - rest.translation()).norm(), 1e-9);  // no sag
    for (int i = 0; i < 3000; ++i) {
      w.addForce(pad, f, w.linkPose(r, 3).translation());
      ASSERT_EQ(w.step(), StepStatus::kOk) << w.divergenceMessage();
    }
    d[kinematic] = w.linkPose(r, 3).translation() - rest.translation();
    angle[kinematic] = AngleAboutY(w.linkPose(r, 3).linear() * rest.linear().transpose());
  }
  // (the arm's arc: to first order in the deflection)
  EXPECT_NEAR(d[1].x(), dx, 0.02 * dx);
  EXPECT_NEAR(angle[1], turn, 0.02 * std::abs(turn));
  EXPECT_NEAR(d[1].x(), d[0].x(), 0.01 * dx);
  EXPECT_NEAR(angle[1], angle[0], 0.01 * std::abs(turn));
  EXPECT_NEAR(d[1].y(), 0.0, 1e-9);
}

// Released from a push, the pad on the arm wrist swings back at the arm's own
// frequency: a one-link arm, lightly damped, period 2 pi sqrt(I / kp) with I
// the link and pad about the joint.
TEST(WorldKinematicTest, ArmWristSwingsAtTheArmsFrequency) {
  const RobotModel m = ChainWithPad(1, 0.2);
  const double kp = 50.0;
  // link: 1 kg at 0.3 m plus its small sphere inertia; pad: 0.2 kg at 0.33 m, 1e-4
  const double inertia = 1.0 * 0.09 + 0.4 * 1.0 * 0.02 * 0.02 + 0.2 * 0.33 * 0.33 + 1e-4;
  const double period = 2.0 * 3.14159265358979323846 * std::sqrt(inertia / kp);
  double measured[2];
  for (int kinematic = 0; kinematic < 2; ++kinematic) {
    World w;
    RobotOptions opt;
    opt.kp = Eigen::VectorXd::Constant(1, kp);
    opt.kd = Eigen::VectorXd::Constant(1, 1e-3);
    if (kinematic) {
      opt.kinematic = true;
      opt.compliant_link = "pad";
      opt.wrist_from_arm = true;
    }
    const int r = w.addRobot(m, At(0, 0, 1.5), Eigen::VectorXd::Zero(1), opt);
    const BodyId pad = w.linkBody(r, 2);
    const double x0 = w.linkPose(r, 2).translation().x();
    for (int i = 0; i < 500; ++i) {
      w.addForce(pad, Eigen::Vector3d(1.0, 0, 0), w.linkPose(r, 2).translation());
      ASSERT_EQ(w.step(), StepStatus::kOk) << w.divergenceMessage();
    }
    // release: time the upward zero crossings of x - x0 over a few periods
    std::vector<double> crossings;
    double prev = w.linkPose(r, 2).translation().x() - x0;
    for (int i = 0; i < 4000 && crossings.size() < 4; ++i) {
      ASSERT_EQ(w.step(), StepStatus::kOk) << w.divergenceMessage();
      const double x = w.linkPose(r, 2).translation().x() - x0;
      if (prev < 0 && x >= 0) crossings.push_back(w.time());
      prev = x;
    }
    ASSERT_EQ(crossings.size(), 4u) << "kinematic " << kinematic << " x " << prev;
    measured[kinematic] = (crossings[3] - crossings[0]) / 3.0;
  }
  EXPECT_NEAR(measured[1], period, 0.01 * period);
  EXPECT_NEAR(measured[1], measured[0], 0.01 * period);
}

TEST(WorldKinematicTest, BadWristOrLinkIsRefused) {
  World w;
  RobotOptions opt;
  opt.kinematic = true;
  opt.compliant_link = "no_such_link";
  EXPECT_THROW(w.addRobot(ChainWithPad(2, 0.2), At(0, 0, 1), Eigen::VectorXd::Zero(2), opt), std::invalid_argument);
  opt.compliant_link = "pad";
  opt.wrist_stiffness = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(w.addRobot(ChainWithPad(2, 0.2), At(0, 0, 1), Eigen::VectorXd::Zero(2), opt), std::invalid_argument);
  EXPECT_EQ(w.numRobots(), 0);
  // a non-finite target is a divergence with a message, not a NaN pose
  opt.wrist_stiffness = 1000.0;
  const int r = w.addRobot(ChainWithPad(2, 0.2), At(0, 0, 1), Eigen::VectorXd::Zero(2), opt);
  Eigen::VectorXd q(2);
  q << 0.1, std::numeric_limits<double>::quiet_NaN();
  w.setJointTargets(r, q);
  EXPECT_EQ(w.step(), StepStatus::kDiverged);
  EXPECT_NE(w.divergenceMessage().find("non-finite joint target"), std::string::npos) << w.divergenceMessage();
}


// Two worlds stepped at once on two threads (the DMP panel's preview beside
// the scene's run): each has its own stepping state, so both end where they
// end when stepped one after the other.
TEST(WorldTest, TwoWorldsStepOnTwoThreadsAsTheyDoAlone) {
  auto run = [](uint64_t* hash) {
    World w;
    const int r = w.addRobot(MakeChain(3, 0.3, 1.0, 20.0), At(0, 0, 1.5), Eigen::VectorXd::Zero(3));
    BodySpec ball;
    ball.name = "ball";
    ball.pose = At(0.05, 0, 0.3);
    ball.shapes.push_back({Sphere(0.05), nullptr});
    w.addBody(ball);
    w.addGroundPlane();
    Eigen::VectorXd q(3);
    q << 0.5, -0.3, 0.8;
    w.setJointTargets(r, q);
    for (int i = 0; i < 3000; ++i) w.step();
    *hash = w.stateHash();
  };
  uint64_t alone = 0, a = 0, b = 0;
  run(&alone);
  std::thread ta(run, &a), tb(run, &b);
  ta.join();
  tb.join();
  EXPECT_EQ(a, alone);
  EXPECT_EQ(b, alone);
}

}  // namespace
}  // namespace tb

// ---- joint-space stepping (WorldOptions::joint_space) -----------------------

namespace tb {
namespace {

// A static 20 x 20 x 6 cm block with its top at z = 0.48, under the bob of a
// 0.5 m arm held out along +x from a joint at (0, 0, 0.5).
void AddBlock(World& w, const std::string& group = "default") {
  BodySpec block;
  block.name = "block";
  block.group = group;
  block.type = BodyType::kStatic;
  block.pose = At(0.5, 0, 0.45);
  block.shapes.push_back({Box(Eigen::Vector3d(0.2, 0.2, 0.06)), nullptr});
  w.addBody(block);
}

// A three-joint chain with skew axes, servoed along sines: stepped in joint
// coordinates and by ODE's maximal coordinates (an independent solver), the
// joint trajectories agree to within the two integrators' O(h) difference.
TEST(WorldJointSpaceTest, ServoedSkewChainFollowsOdesTrajectory) {
  RobotModel m = MakeChain(3, 0.3, 0.8, 20.0);
  m.joints[1].axis = Eigen::Vector3d(1, 0, 0.3).normalized();
  m.joints[2].axis = Eigen::Vector3d(0, 0.5, 1).normalized();
  m.links[2].inertial.inertia = Eigen::Vector3d(0.004, 0.002, 0.003).asDiagonal();
  std::vector<std::vector<Eigen::VectorXd>> runs;
  for (const bool joint_space : {true, false}) {
    WorldOptions o;
    o.stepper = (joint_space) ? Stepper::kAuto : Stepper::kOde;
    World w(o);
    RobotOptions ro;
    ro.gravity_compensation = false;
    const int r = w.addRobot(m, At(0, 0, 1.0), Eigen::VectorXd::Zero(3), ro);
    runs.emplace_back();
    for (int i = 0; i < 2000; ++i) {
      const double t = i * 1e-3;
      Eigen::VectorXd q(3), qd(3);
      q << 0.6 * std::sin(3 * t), -0.8 * std::sin(2 * t), 1.2 * std::sin(5 * t);
      qd << 1.8 * std::cos(3 * t), -1.6 * std::cos(2 * t), 6.0 * std::cos(5 * t);
      w.setJointTargets(r, q, qd);
      ASSERT_EQ(w.step(), StepStatus::kOk) << w.divergenceMessage();
      runs.back().push_back(w.q(r));
    }
    EXPECT_EQ(w.jointSpaceActive(), joint_space);
  }
  double worst = 0.0, swing = 0.0;
  for (size_t i = 0; i < runs[0].size(); ++i) {
    worst = std::max(worst, (runs[0][i] - runs[1][i]).cwiseAbs().maxCoeff());
    swing = std::max(swing, runs[1][i].cwiseAbs().maxCoeff());
  }
  EXPECT_GT(swing, 0.5);  // the chain really moved
  EXPECT_LT(worst, 2e-3) << "rad";
}

// Unservoed, uncompensated, released at 0.05 rad: the small-swing period of a
// physical pendulum, 2 pi sqrt(I_pivot / (m g L)).
TEST(WorldJointSpaceTest, FreeSwingHasThePendulumsPeriod) {
  World w;
  const double mass = 1.0, len = 0.5;
  const RobotModel m = MakeChain(1, len, mass, 0.0);
  RobotOptions ro;
  ro.gravity_compensation = false;
  ro.kp = Eigen::VectorXd::Zero(1);
  ro.kd = Eigen::VectorXd::Zero(1);
  const int r = w.addRobot(m, At(0, 0, 1.0), Eigen::VectorXd::Constant(1, 0.05), ro);
  std::vector<double> crossings;
  double prev = w.q(r)[0];
  for (int i = 0; i < 5000; ++i) {
    ASSERT_EQ(w.step(), StepStatus::kOk);
    const double q = w.q(r)[0];
    if (prev > 0 && q <= 0) crossings.push_back(w.time() - 1e-3 * q / (q - prev));
    prev = q;
  }
  EXPECT_TRUE(w.jointSpaceActive());
  ASSERT_GE(crossings.size(), 3u);
  const double period = (crossings.back() - crossings.front()) / double(crossings.size() - 1);
  const double i_pivot = mass * len * len + 0.4 * mass * 0.02 * 0.02;
  EXPECT_NEAR(period, 2 * M_PI * std::sqrt(i_pivot / (mass * kG * len)), 2e-3 * period);
}

// A horizontal arm whose saturated servo presses its bob down on a static
// block: at rest the block carries effort / L (the torque balance about the
// joint, gravity compensated), in joint space as under ODE.
TEST(WorldJointSpaceTest, ArmPressingOnABlockCarriesEffortOverLever) {
  const double len = 0.5, effort = 4.0;
  for (const bool joint_space : {true, false}) {
    WorldOptions o;
    o.stepper = (joint_space) ? Stepper::kAuto : Stepper::kOde;
    World w(o);
    AddBlock(w);
    RobotModel m = MakeChain(1, len, 1.0, effort);
    m.joints[0].damping = 2.0;
    // the chain hangs along -z: turn it so the link points along +x
    const int r = w.addRobot(m, At(0, 0, 0.5), Eigen::VectorXd::Constant(1, -M_PI / 2 - 0.1));
    w.setJointTargets(r, Eigen::VectorXd::Constant(1, 0.0));  // down through the block
    StepFor(w, 2.0);
    EXPECT_EQ(w.jointSpaceActive(), joint_space);
    const ContactTotal t = w.contactTotal("robot", "default");
    ASSERT_GT(t.count, 0);
    EXPECT_NEAR(w.jointEfforts(r)[0], effort, 1e-9);
    // the vertical contact force's lever about the joint: the bob's x, measured
    const double lever = (w.linkPose(r, 1) * Eigen::Vector3d(0, 0, -len)).x();
    EXPECT_NEAR(t.force, effort / lever, 0.01 * effort / lever) << (joint_space ? "joint space" : "ode");
    EXPECT_NEAR(w.qd(r)[0], 0.0, 1e-4);
  }
}

// The same arm on a soft block (skin): the bob sinks by force / stiffness
// plus the contact surface layer (the spring law setGroupCompliance states),
// and at rest the contact forces' moment about the joint cancels the servo's
// torque (sinking along its arc, the bob is also held by friction, so the
// normal force alone is not effort / lever here).
TEST(WorldJointSpaceTest, ArmPressingOnSoftSkinSinksByForceOverStiffness) {
  const double len = 0.5, effort = 4.0, k = 2000.0, top = 0.48, radius = 0.02;
  World w;
  AddBlock(w, "person");
  w.setGroupCompliance("person", k, 0.1 * k);
  RobotModel m = MakeChain(1, len, 1.0, effort);
  m.joints[0].damping = 2.0;
  const int r = w.addRobot(m, At(0, 0, 0.5), Eigen::VectorXd::Constant(1, -M_PI / 2 - 0.1));
  w.setJointTargets(r, Eigen::VectorXd::Constant(1, 0.0));
  StepFor(w, 3.0);
  ASSERT_TRUE(w.jointSpaceActive());
  const Eigen::Vector3d bob = w.linkPose(r, 1) * Eigen::Vector3d(0, 0, -len);
  const double sink = top - (bob.z() - radius);
  const double force = w.contactTotal("robot", "person").force;
  EXPECT_GT(force, 0.5 * effort / len);
  EXPECT_NEAR(sink, force / k + w.options().contact_surface_layer, 0.02 * sink) << "m";
  double moment = 0.0;  // about the joint's y axis, at (0, 0, 0.5)
  for (const Contact& c : w.contacts()) moment += (c.position - Eigen::Vector3d(0, 0, 0.5)).cross(c.force).y();
  EXPECT_NEAR(w.jointEfforts(r)[0], effort, 1e-9);
  EXPECT_NEAR(effort + moment, 0.0, 0.01 * effort);
}

// The joint-space step allocates nothing in a steady state with contact
// (the LCP rows' storage is kept from step to step).
TEST(WorldJointSpaceTest, SteadyStepWithContactDoesNotAllocate) {
  World w;
  AddBlock(w);
  const int r = w.addRobot(MakeChain(2, 0.25, 1.0, 4.0), At(0, 0, 0.5), Eigen::Vector2d(-M_PI / 2 - 0.1, 0.0));
  w.setJointTargets(r, Eigen::Vector2d(0.0, 0.0));
  StepFor(w, 0.5);
  testing_util::AllocationCounter count;
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(w.step(), StepStatus::kOk);
  EXPECT_EQ(count.count(), 0);
  EXPECT_TRUE(w.jointSpaceActive());
  EXPECT_GT(w.contacts().size(), 0u);
}

// Hostile settings and forces end in a result or a divergence message, never
// in ODE's abort on a non-finite pose: constraint rows without any CFM (a
// row no joint can move has a zero diagonal), and a NaN or a 1e308 force on a
// link.
TEST(WorldJointSpaceTest, NoCfmAndNonFiniteForcesNeverAbort) {
  WorldOptions o;
  o.cfm = 0.0;
  o.contact.soft_cfm = 0.0;
  World w(o);
  AddBlock(w);
  const int r = w.addRobot(MakeChain(1, 0.5, 1.0, 4.0), At(0, 0, 0.5), Eigen::VectorXd::Constant(1, -M_PI / 2 - 0.1));
  w.setJointTargets(r, Eigen::VectorXd::Constant(1, 0.0));
  StepFor(w, 1.0);  // the 1-dof arm cannot move along the hinge axis: that friction row is all zeros
  EXPECT_TRUE(w.jointSpaceActive());
  EXPECT_GT(w.contactTotal("robot", "default").force, 0.0);
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), 1e308}) {
    World v;
    const int rv = v.addRobot(MakeChain(2, 0.3, 1.0, 20.0), At(0, 0, 1), Eigen::VectorXd::Zero(2));
    ASSERT_EQ(v.step(), StepStatus::kOk);
    v.addForce(v.linkBody(rv, 2), Eigen::Vector3d(bad, 0, 0), Eigen::Vector3d(0, 0, 0.4));
    EXPECT_EQ(v.step(), StepStatus::kDiverged) << bad;
    EXPECT_FALSE(v.divergenceMessage().empty());
    EXPECT_EQ(v.step(), StepStatus::kDiverged);
  }
}

// Self-collision: a folding chain's third bob is stopped on its first (two
// bodies of one robot in one contact, both moved by its rows), where ODE
// stops it too. Free, it would reach 3.2 rad; the bobs touch at about 2.9.
TEST(WorldJointSpaceTest, SelfCollisionStopsAFoldingChainWhereOdeDoes) {
  double q_end[2] = {0, 0};
  for (const bool joint_space : {true, false}) {
    WorldOptions o;
    o.stepper = (joint_space) ? Stepper::kAuto : Stepper::kOde;
    o.gravity.setZero();
    World w(o);
    RobotOptions ro;
    ro.self_collision = true;
    const int r = w.addRobot(MakeChain(3, 0.3, 1.0, 5.0, JointType::kContinuous), At(0, 0, 1),
                             Eigen::Vector3d(0, 2.18, 2.4), ro);
    w.setJointTargets(r, Eigen::Vector3d(0, 2.18, 3.2));
    int self_contacts = 0;
    for (int i = 0; i < 1500; ++i) {
      ASSERT_EQ(w.step(), StepStatus::kOk) << w.divergenceMessage();
      for (const Contact& c : w.contacts())
        if (w.bodyRobot(c.body_a) == r && w.bodyRobot(c.body_b) == r) ++self_contacts;
    }
    EXPECT_EQ(w.jointSpaceActive(), joint_space);
    EXPECT_GT(self_contacts, 500) << joint_space;
    q_end[joint_space ? 0 : 1] = w.q(r)[2];
    EXPECT_LT(w.q(r)[2], 3.05) << joint_space;
    EXPECT_GT(w.q(r)[2], 2.7) << joint_space;  // it did fold
  }
  EXPECT_NEAR(q_end[0], q_end[1], 0.01);
}

// A free body anywhere in the world hands the whole world back to ODE.
TEST(WorldJointSpaceTest, AFreeBodyOrAFloatingBaseKeepsOde) {
  World w;
  const int r = w.addRobot(MakeChain(2, 0.3, 1.0, 20.0), At(0, 0, 1), Eigen::VectorXd::Zero(2));
  ASSERT_EQ(w.step(), StepStatus::kOk);
  EXPECT_TRUE(w.jointSpaceActive());
  w.setJointTargets(r, Eigen::Vector2d(0.4, -0.3));
  StepFor(w, 0.5);
  BodySpec box;
  box.name = "box";
  box.pose = At(2, 0, 0.5);
  box.mass = 1.0;
  box.shapes.push_back({Box(Eigen::Vector3d(0.1, 0.1, 0.1)), nullptr});
  w.addBody(box);
  const Eigen::VectorXd q_before = w.q(r);
  ASSERT_EQ(w.step(), StepStatus::kOk);
  EXPECT_FALSE(w.jointSpaceActive());
  EXPECT_LT((w.q(r) - q_before).cwiseAbs().maxCoeff(), 0.01);  // ODE goes on from where joint space left
  StepFor(w, 1.5);
  EXPECT_NEAR(w.q(r)[0], 0.4, 2e-3);
  EXPECT_NEAR(w.q(r)[1], -0.3, 2e-3);

  World f;
  RobotOptions floating;
  floating.fixed_base = false;
  f.addRobot(MakeChain(1, 0.3, 1.0, 20.0), At(0, 0, 1), Eigen::VectorXd::Zero(1), floating);
  ASSERT_EQ(f.step(), StepStatus::kOk);
  EXPECT_FALSE(f.jointSpaceActive());
  // a robot's state is its joints': its bodies take no pose or velocity of their own
  EXPECT_THROW(w.setBodyVelocity(w.linkBody(r, 1), Eigen::Vector3d::UnitX(), Eigen::Vector3d::Zero()),
               std::invalid_argument);
  EXPECT_THROW(w.setBodyPose(w.linkBody(r, 1), At(0, 0, 0)), std::invalid_argument);
}

// ---- the arm wrist (RobotOptions::wrist_from_arm) -------------------------

RobotOptions ArmWristOptions(double gain_timestep, bool implicit) {
  RobotOptions o;
  o.kinematic = true;
  o.compliant_link = "pad";
  o.wrist_from_arm = true;
  o.wrist_gain_timestep = gain_timestep;
  o.wrist_implicit_servo = implicit;
  return o;
}

// With the servo explicit and the world's step the gain timestep, the
// shadow arm is the dynamic arm: under moving targets and a push the pad
// goes where the dynamic arm's pad goes, to rounding, while the kinematic
// links stay at the targets.
TEST(WorldArmWristTest, WithAnExplicitServoThePadMovesAsTheDynamicArmsPad) {
  const RobotModel m = ChainWithPad(2, 0.2);
  World full, preview;
  const int rf = full.addRobot(m, At(0, 0, 1.5), Eigen::VectorXd::Zero(2));
  const int rp = preview.addRobot(m, At(0, 0, 1.5), Eigen::VectorXd::Zero(2), ArmWristOptions(0.001, false));
  double worst = 0.0;
  for (int i = 0; i < 1500; ++i) {
    const double t = 0.001 * i;
    if (i % 10 == 0) {
      const Eigen::Vector2d q(0.4 * std::sin(2 * t), -0.3 * std::sin(3 * t));
      const Eigen::Vector2d qd(0.8 * std::cos(2 * t), -0.9 * std::cos(3 * t));
      full.setJointTargets(rf, q, qd);
      preview.setJointTargets(rp, q, qd);
    }
    if (i > 300 && i < 700) {
      const Eigen::Vector3d f(2.0, 1.0, -3.0);
      full.addForce(full.linkBody(rf, 3), f, full.linkPose(rf, 3).translation());
      preview.addForce(preview.linkBody(rp, 3), f, preview.linkPose(rp, 3).translation());
    }
    ASSERT_EQ(full.step(), StepStatus::kOk) << full.divergenceMessage();
    ASSERT_EQ(preview.step(), StepStatus::kOk) << preview.divergenceMessage();
    worst = std::max(worst, (full.linkPose(rf, 3).matrix() - preview.linkPose(rp, 3).matrix()).norm());
    // the links: at the targets, not where the shadow is
    const std::vector<Eigen::Isometry3d> fk = ChainPoses(m, At(0, 0, 1.5), preview.q(rp));
    // (between placements a kinematic body moves on a line, not FK's arc)
    ASSERT_LT((preview.linkPose(rp, 2).matrix() - fk[2].matrix()).norm(), 5e-5);
  }
  EXPECT_TRUE(preview.jointSpaceActive());
  EXPECT_LT(worst, 1e-9);
  // (and the push moved the pad off the kinematic link's pose: the wrist gives)
}

// Implicit (the default), the servo is stable at a step five times the gain
// timestep, where the explicit servo with the same gains is not, and gives
// the same static deflection J Kp^-1 J^T F as the dynamic arm.
TEST(WorldArmWristTest, TheImplicitServoIsStableAtLongSteps) {
  const RobotModel m = ChainWithPad(2, 0.2);
  const Eigen::Vector3d f(3.0, 0.0, 0.0);
  const double dx = (0.63 * 0.63 + 0.33 * 0.33) / 400.0 * f.x();  // as ArmWristGivesWhatTheServoedArmGives
  double swing[2] = {0, 0};
  for (const bool implicit : {true, false}) {
    WorldOptions o;
    o.timestep = 0.005;
    World w(o);
    // kd at its cap for 1 ms: 0.5 i_child / dt
    const int r = w.addRobot(m, At(0, 0, 1.5), Eigen::VectorXd::Zero(2), ArmWristOptions(0.001, implicit));
    const Eigen::Vector3d rest = w.linkPose(r, 3).translation();
    bool ok = true;
    for (int i = 0; i < 600 && ok; ++i) {
      w.addForce(w.linkBody(r, 3), f, w.linkPose(r, 3).translation());
      ok = w.step() == StepStatus::kOk;
      if (ok) swing[implicit ? 0 : 1] = std::max(swing[implicit ? 0 : 1], (w.linkPose(r, 3).translation() - rest).norm());
    }
    if (implicit) {
      ASSERT_TRUE(ok) << w.divergenceMessage();
      EXPECT_NEAR((w.linkPose(r, 3).translation() - rest).x(), dx, 0.02 * dx);
    } else {
      swing[1] = ok ? swing[1] : INFINITY;
    }
  }
  EXPECT_LT(swing[0], 2.0 * dx);
  EXPECT_GT(swing[1], 10.0 * dx);  // the explicit one rings up
}

// Pressing down on soft skin, the preview's pad carries the force the dynamic
// arm's pad carries (a 2 mm press: the skin and the servo in series), and its
// steady step does not allocate.
TEST(WorldArmWristTest, PressingOnSkinCarriesTheDynamicArmsForceWithoutAllocating) {
  const RobotModel m = ChainWithPad(2, 0.2);
  double force[2] = {0, 0};
  for (const bool kinematic : {false, true}) {
    World w;
    BodySpec skin;
    skin.name = "skin";
    skin.group = "person";
    skin.type = BodyType::kStatic;
    // a limb along y, its top at 0.8675: the pad's bottom (0.865) 2.5 mm in
    skin.pose = At(0, 0, 0.8175) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX());
    Geometry limb;
    limb.type = GeometryType::kCapsule;
    limb.size = Eigen::Vector3d(0.05, 0.2, 0);
    skin.shapes.push_back({limb, nullptr});
    w.addBody(skin);
    w.setGroupCompliance("person", 2000.0, 20.0);
    const int r = kinematic ? w.addRobot(m, At(0, 0, 1.5), Eigen::VectorXd::Zero(2), ArmWristOptions(0.001, true))
                            : w.addRobot(m, At(0, 0, 1.5), Eigen::VectorXd::Zero(2));
    StepFor(w, 1.0);
    testing_util::AllocationCounter count;
    for (int i = 0; i < 500; ++i) ASSERT_EQ(w.step(), StepStatus::kOk);
    if (kinematic) {
      EXPECT_EQ(count.count(), 0);
    }
    EXPECT_TRUE(w.jointSpaceActive());
    force[kinematic ? 1 : 0] = w.contactTotal("robot", "person").force;
    (void)r;
  }
  EXPECT_GT(force[0], 1.0);
  EXPECT_NEAR(force[1], force[0], 0.01 * force[0]);
}

// compliant_whole_group: a tool of two links in its own contact group rides
// the wrist whole (the handle and the cloth on one body, off the arm's link).
TEST(WorldArmWristTest, AToolOfSeveralLinksRidesWhole) {
  RobotModel m = ChainWithPad(2, 0.2);
  AddFixedBoxLink(m, "cloth", 3, At(0, 0, -0.0075), 0.01, Eigen::Matrix3d::Identity() * 1e-6,
                  Eigen::Vector3d(0.09, 0.04, 0.005));
  RobotOptions o = ArmWristOptions(0.001, true);
  o.compliant_link = "cloth";
  o.link_groups = {{"pad", "tool"}, {"cloth", "tool"}};
  for (const bool whole : {false, true}) {
    o.compliant_whole_group = whole;
    World w;
    const int r = w.addRobot(m, At(0, 0, 1.5), Eigen::VectorXd::Zero(2), o);
    EXPECT_EQ(w.bodyType(w.linkBody(r, 4)), BodyType::kDynamic);
    EXPECT_NE(w.linkBody(r, 4), w.linkBody(r, 2));
    EXPECT_EQ(w.linkBody(r, 3) == w.linkBody(r, 4), whole);  // the pad joins the cloth
    EXPECT_EQ(w.bodyType(w.linkBody(r, 3)), whole ? BodyType::kDynamic : BodyType::kKinematic);
  }
}

// A free body in the world makes ODE step it: the shadow cannot run there,
// and the pad hangs on the spring-damper fallback (a push moves it F / k).
TEST(WorldArmWristTest, WithAFreeBodyTheWristFallsBackToTheSpring) {
  World w;
  BodySpec ball;
  ball.name = "ball";
  ball.type = BodyType::kDynamic;
  ball.pose = At(1, 1, 0.1);
  ball.shapes.push_back({Sphere(0.05), nullptr});
  w.addBody(ball);
  RobotOptions o = ArmWristOptions(0.001, true);
  o.wrist_stiffness = 2000.0;
  o.wrist_damping = 20.0;
  const int r = w.addRobot(ChainWithPad(2, 0.2), At(0, 0, 1.5), Eigen::VectorXd::Zero(2), o);
  const Eigen::Vector3d rest = w.linkPose(r, 3).translation();
  const Eigen::Vector3d f(3.0, 0.0, 0.0);
  for (int i = 0; i < 2000; ++i) {
    w.addForce(w.linkBody(r, 3), f, w.linkPose(r, 3).translation());
    ASSERT_EQ(w.step(), StepStatus::kOk) << w.divergenceMessage();
  }
  EXPECT_FALSE(w.jointSpaceActive());
  EXPECT_NEAR((w.linkPose(r, 3).translation() - rest).x(), f.x() / 2000.0, 2e-5);
}

// A non-finite push on the wrist is a divergence with a message naming it,
// not ODE's abort on a NaN pose.
TEST(WorldArmWristTest, ANonFinitePushIsADivergenceNotAnAbort) {
  for (const double bad : {std::numeric_limits<double>::quiet_NaN(), 1e308}) {
    World w;
    const int r = w.addRobot(ChainWithPad(2, 0.2), At(0, 0, 1.5), Eigen::VectorXd::Zero(2), ArmWristOptions(0.001, true));
    ASSERT_EQ(w.step(), StepStatus::kOk);
    w.addForce(w.linkBody(r, 3), Eigen::Vector3d(bad, 0, 0), w.linkPose(r, 3).translation());
    EXPECT_EQ(w.step(), StepStatus::kDiverged) << bad;
    EXPECT_FALSE(w.divergenceMessage().empty());
    EXPECT_EQ(w.step(), StepStatus::kDiverged);
  }
}

}  // namespace
}  // namespace tb

namespace tb {
namespace {

// ---- the contact solve, its counts and its rows (issue 24) -------------------

// A box pad (0.10 x 0.05 x 0.01 m) on a two-slider carriage (z, then x), no
// servo and no gravity compensation, so it rests by its weight on whatever
// is under it, exactly level: a box face on a box gives four contact points
// whose twelve rows act on two dofs.
RobotModel MakeCarriage(double m_z = 1.0, double m_x = 0.5, double m_pad = 0.2) {
  RobotModel m;
  m.name = "carriage";
  Link base;
  base.name = "base";
  m.links.push_back(base);
  const Eigen::Vector3d axes[2] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()};
  for (int i = 0; i < 2; ++i) {
    Link l;
    l.name = i == 0 ? "slide_z" : "slide_x";
    l.parent_joint = i;
    l.inertial.mass = i == 0 ? m_z : m_x;
    l.inertial.inertia = Eigen::Matrix3d::Identity() * 1e-3;
    m.links.push_back(l);
    Joint j;
    j.name = l.name;
    j.type = JointType::kPrismatic;
    j.parent_link = i;
    j.child_link = i + 1;
    j.axis = axes[i];
    j.lower = -1.0;
    j.upper = 1.0;
    j.dof = i;
    m.joints.push_back(j);
    m.dof_joints.push_back(i);
  }
  AddFixedBoxLink(m, "pad", 2, Eigen::Isometry3d::Identity(), m_pad, Eigen::Matrix3d::Identity() * 1e-4,
                  Eigen::Vector3d(0.10, 0.05, 0.01));
  return m;
}

// The carriage at height z (its pad's centre) over a static table whose top is at z = 0.4.
int AddCarriageOverTable(World& w, double pad_z, const RobotModel& m = MakeCarriage()) {
  BodySpec table;
  table.name = "table";
  table.group = "table";
  table.type = BodyType::kStatic;
  table.pose = At(0, 0, 0.3);
  table.shapes.push_back({Box(Eigen::Vector3d(0.4, 0.4, 0.2)), nullptr});
  w.addBody(table);
  RobotOptions o;
  o.gravity_compensation = false;
  o.kp = o.kd = Eigen::Vector2d::Zero();
  return w.addRobot(m, At(0, 0, pad_z), Eigen::Vector2d::Zero(), o);
}

// By hand: at rest the table carries the whole weight (1.7 kg g), and by
// symmetry each of the four points a quarter of it. The LCP has 12 rows on
// 2 dofs, so the split among the points is fixed only by the contacts' CFM:
// a solve that stops on a small change of the multipliers (the projected
// Gauss-Seidel before) leaves them uneven; every solve here converges.
TEST(WorldJointSpaceTest, ABoxFaceOnABoxCarriesItsWeightEvenlyWithEverySolveConverged) {
  World w;
  AddCarriageOverTable(w, 0.405);
  StepFor(w, 1.0);
  ASSERT_TRUE(w.jointSpaceActive());
  ASSERT_EQ(w.contacts().size(), 4u);
  const double weight = 1.7 * 9.81;
  EXPECT_NEAR(w.contactTotal("robot", "table").force, weight, 1e-6 * weight);
  for (const Contact& c : w.contacts()) EXPECT_NEAR(c.normal_force, weight / 4, 1e-4 * weight);
  const SolverStats& s = w.solverStats();
  EXPECT_EQ(s.joint_space_steps, w.stepCount());
  EXPECT_EQ(s.ode_steps, 0u);
  EXPECT_GT(s.solves, 900u);
  EXPECT_EQ(s.unconverged, 0u);
  EXPECT_EQ(s.max_rows, 12);
  EXPECT_LE(s.worst_residual, 1e-9 * 100.0);  // the tolerance, relative to |b| (a few g / h at impact)
}

// With the sweep cap at 1, no warm start and no subspace solve, the same solves
// end above the tolerance: each is counted, and the worst residual is kept.
TEST(WorldJointSpaceTest, AnUnconvergedSolveIsCounted) {
  WorldOptions o;
  o.contact_solver.max_sweeps = 1;
  o.contact_solver.warm_start = false;
  o.contact_solver.subspace = false;
  World w(o);
  AddCarriageOverTable(w, 0.405);
  StepFor(w, 0.2);
  const SolverStats& s = w.solverStats();
  EXPECT_GT(s.solves, 0u);
  EXPECT_GT(s.unconverged, 0u);
  EXPECT_LE(s.unconverged, s.solves);
  EXPECT_GT(s.worst_residual, 1e-9);
  EXPECT_EQ(s.max_sweeps, 1);
  w.resetSolverStats();
  EXPECT_EQ(w.solverStats().solves, 0u);
}

// The rows are reserved when the world's joint-space state is built (its
// first step): falling onto the table and resting there, four contacts
// appearing, never allocates.
TEST(WorldJointSpaceTest, SteppingIntoContactDoesNotAllocate) {
  World w;
  AddCarriageOverTable(w, 0.43);
  ASSERT_EQ(w.step(), StepStatus::kOk);
  ASSERT_TRUE(w.contacts().empty());
  testing_util::AllocationCounter count;
  for (int i = 0; i < 600; ++i) ASSERT_EQ(w.step(), StepStatus::kOk);
  EXPECT_EQ(count.count(), 0);
  EXPECT_EQ(w.contacts().size(), 4u);
  EXPECT_EQ(w.solverStats().unconverged, 0u);
}

TEST(WorldJointSpaceTest, PastTheRowCapTheStepSaysSo) {
  WorldOptions o;
  o.max_constraint_rows = 6;
  World w(o);
  AddCarriageOverTable(w, 0.405);
  StepStatus st = StepStatus::kOk;
  for (int i = 0; i < 100 && st == StepStatus::kOk; ++i) st = w.step();
  ASSERT_EQ(st, StepStatus::kDiverged);
  EXPECT_NE(w.divergenceMessage().find("more than 6 constraint rows"), std::string::npos) << w.divergenceMessage();
  EXPECT_NE(w.divergenceMessage().find("max_constraint_rows"), std::string::npos);
  WorldOptions bad;
  bad.max_constraint_rows = 0;
  EXPECT_THROW(World{bad}, std::invalid_argument);
  bad = WorldOptions();
  bad.contact_solver.tolerance = std::nan("");
  EXPECT_THROW(World{bad}, std::invalid_argument);
}

// A hinge whose range is wider than ODE's +-pi window (ODE itself could only
// hold it with the soft-limit spring): in joint space a servo driving past
// the upper limit stops at it exactly (the stop's ERP takes the error to
// zero at rest); the spring would leave effort / limit_kp (0.4 mrad here).
TEST(WorldJointSpaceTest, AJointRangeWiderThanPiIsAHardStop) {
  RobotModel m = MakeChain(1, 0.5, 1.0, 20.0);
  m.joints[0].lower = -0.5;
  m.joints[0].upper = 4.0;
  World w;
  const int r = w.addRobot(m, At(0, 0, 1), Eigen::VectorXd::Zero(1));
  w.setJointTargets(r, Eigen::VectorXd::Constant(1, 5.0));
  StepFor(w, 3.0);
  ASSERT_TRUE(w.jointSpaceActive());
  EXPECT_NEAR(w.jointEfforts(r)[0], 20.0, 1e-9);  // saturated against the stop
  EXPECT_NEAR(w.q(r)[0], 4.0, 1e-7);
  EXPECT_NEAR(w.qd(r)[0], 0.0, 1e-6);
  // the same past the lower limit
  w.setJointTargets(r, Eigen::VectorXd::Constant(1, -2.0));
  StepFor(w, 3.0);
  EXPECT_NEAR(w.q(r)[0], -0.5, 1e-7);
}

// Teach mode at a stop: the stop and the joint's Coulomb friction are one
// row (ODE's limit motor), the friction holds a pull off the stop below its
// fmax and lets a larger one go; a push into the stop is held.
TEST(WorldJointSpaceTest, AStopUnderTeachFrictionIsOneRow) {
  RobotModel m = MakeChain(1, 0.5, 1.0, 20.0);
  m.joints[0].lower = 0.0;
  m.joints[0].upper = 1.0;
  World w;
  RobotOptions ro;
  ro.teach_friction = 2.0;  // N m
  const int r = w.addRobot(m, At(0, 0, 1), Eigen::VectorXd::Zero(1), ro);  // hanging, at its lower stop
  w.setTeachMode(r, true);
  const BodyId bob = w.linkBody(r, 1);
  // torque about +y at the joint from a force along x at the bob (0.5 m below): F x r, tau_y = -0.5 F
  auto pushFor = [&](double fx, double seconds) {
    const int n = int(std::lround(seconds / w.options().timestep));
    for (int i = 0; i < n; ++i) {
      w.addForce(bob, Eigen::Vector3d(fx, 0, 0), w.bodyPose(bob) * Eigen::Vector3d(0, 0, -0.5));
      ASSERT_EQ(w.step(), StepStatus::kOk) << w.divergenceMessage();
    }
  };
  pushFor(3.0, 0.5);  // -1.5 N m: into the stop
  EXPECT_GT(w.q(r)[0], -1e-6);
  EXPECT_EQ(w.solverStats().max_rows, 1);
  pushFor(-3.0, 0.5);  // +1.5 N m off the stop: below the 2 N m friction, held
  EXPECT_NEAR(w.q(r)[0], 0.0, 1e-6);
  EXPECT_EQ(w.solverStats().max_rows, 1);
  pushFor(-6.0, 0.2);  // +3 N m: it moves off
  EXPECT_GT(w.q(r)[0], 0.01);
}

// Which stepper runs, and why, is said: a free body hands the world to ODE
// and is named.
TEST(WorldJointSpaceTest, TheStepperAndItsReasonAreKnown) {
  World w;
  w.addRobot(MakeChain(1, 0.5, 1.0, 20.0), At(0, 0, 1), Eigen::VectorXd::Zero(1));
  EXPECT_EQ(w.stepperReason(), "");
  ASSERT_EQ(w.step(), StepStatus::kOk);
  EXPECT_TRUE(w.jointSpaceActive());
  EXPECT_NE(w.stepperReason().find("joint space"), std::string::npos);
  EXPECT_EQ(w.stepperChanges(), 1);
  BodySpec sponge;
  sponge.name = "sponge";
  sponge.pose = At(2, 0, 1);
  sponge.shapes.push_back({Box(Eigen::Vector3d(0.1, 0.1, 0.1)), nullptr});
  w.addBody(sponge);
  ASSERT_EQ(w.step(), StepStatus::kOk);
  EXPECT_FALSE(w.jointSpaceActive());
  EXPECT_EQ(w.stepperReason(), "body 'sponge' is free: the whole world steps in ODE");
  EXPECT_EQ(w.stepperChanges(), 2);
  EXPECT_EQ(w.solverStats().ode_steps, 1u);
  EXPECT_EQ(w.solverStats().joint_space_steps, 1u);
}

// A block under a growing sideways push (the carriage's pad on the table,
// 1.7 kg pressing, friction mu 0.8 as ContactParams): it sticks while the
// push is below mu m g and starts to slide at mu m g (13.34 N), within 1 %,
// in joint space and under ODE (each point's friction pyramid bounded by mu
// times its normal force, so the four together by mu m g).
TEST(WorldJointSpaceTest, AGrowingPushSlidesTheBlockAtMuTimesItsWeight) {
  const double weight = 1.7 * 9.81, mu = WorldOptions().contact.mu, rate = 10.0;  // N/s
  for (const Stepper stepper : {Stepper::kJointSpace, Stepper::kOde}) {
    WorldOptions o;
    o.stepper = stepper;
    World w(o);
    const int r = AddCarriageOverTable(w, 0.405);
    StepFor(w, 0.5);  // at rest on the table
    const BodyId pad = w.linkBody(r, 3);
    double onset = -1.0;
    for (int i = 0; i < 3000 && onset < 0; ++i) {
      const double push = rate * i * w.options().timestep;
      w.addForce(pad, Eigen::Vector3d(push, 0, 0), w.bodyPose(pad).translation());
      ASSERT_EQ(w.step(), StepStatus::kOk) << w.divergenceMessage();
      if (push < 0.99 * mu * weight) {
        EXPECT_LT(std::fabs(w.qd(r)[1]), 1e-6) << "slid at " << push << " N";
      }
      if (w.qd(r)[1] > 1e-5) onset = push;
    }
    EXPECT_NEAR(onset, mu * weight, 0.01 * mu * weight) << StepperName(stepper);
  }
}

}  // namespace
}  // namespace tb
