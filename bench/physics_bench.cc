// Steps per second of a 7-dof arm pressing its tool pad into a capsule (the
// person's forearm, contacts active every step) against the same arm in free
// space, each in joint coordinates (arg 1) and in ODE's maximal coordinates
// (arg 0, the baseline: WorldOptions::joint_space off); and the per-query cost
// of FCL distance between the pad and arm capsules.
#include <cmath>
#include <string>

#include <benchmark/benchmark.h>

#include "engine/collision/distance.h"
#include "engine/core/pose.h"
#include "engine/physics/world.h"

namespace tb {
namespace {

// Sawyer-type arm with the joint origins from the issue, rough link masses
// and capsule links, plus a fixed tool pad (0.10 x 0.05 x 0.01 m).
RobotModel MakeArm() {
  RobotModel m;
  m.name = "arm";
  const double pi = 3.14159265358979;
  const Eigen::Vector3d xyz[7] = {{0, 0, 0.08},         {0.081, 0.05, 0.237}, {0, -0.14, 0.1425},
                                  {0, -0.042, 0.26},    {0, -0.125, -0.1265}, {0, 0.031, 0.275},
                                  {0, -0.11, 0.1053}};
  const Eigen::Vector3d rpy[7] = {{0, 0, 0},          {-pi / 2, pi / 2, 0}, {pi / 2, 0, 0}, {-pi / 2, 0, 0},
                                  {pi / 2, 0, 0},     {-pi / 2, 0, 0},      {-pi / 2, -0.17453, pi}};
  const double mass[7] = {5.3, 4.5, 1.8, 2.2, 1.6, 1.5, 0.3};
  const double effort[7] = {80, 80, 40, 40, 9, 9, 9};
  Link base;
  base.name = "base";
  base.inertial.mass = 2.0;
  base.inertial.inertia = Eigen::Matrix3d::Identity() * 0.02;
  m.links.push_back(base);
  for (int i = 0; i < 7; ++i) {
    Link l;
    l.name = "l" + std::to_string(i);
    l.parent_joint = i;
    l.inertial.mass = mass[i];
    l.inertial.com = Eigen::Vector3d(0, 0, 0.03);
    l.inertial.inertia = Eigen::Matrix3d::Identity() * 0.01 * mass[i];
    Geometry g;
    g.type = GeometryType::kCapsule;
    g.size = Eigen::Vector3d(0.04, 0.08, 0);
    l.collisions.push_back(g);
    m.links.push_back(l);
    Joint j;
    j.name = "right_j" + std::to_string(i);
    j.type = JointType::kRevolute;
    j.parent_link = i;
    j.child_link = i + 1;
    j.origin = MakePose(xyz[i], rpy[i]);
    j.lower = -3.0;
    j.upper = 3.0;
    j.effort = effort[i];
    j.dof = i;
    m.joints.push_back(j);
    m.dof_joints.push_back(i);
  }
  Link pad;
  pad.name = "tool_pad";
  pad.parent_joint = 7;
  pad.inertial.mass = 0.2;
  pad.inertial.inertia = Eigen::Matrix3d::Identity() * 1e-4;
  Geometry g;
  g.type = GeometryType::kBox;
  g.size = Eigen::Vector3d(0.10, 0.05, 0.01);
  pad.collisions.push_back(g);
  m.links.push_back(pad);
  Joint mount;
  mount.name = "tool_mount";
  mount.type = JointType::kFixed;
  mount.parent_link = 7;
  mount.child_link = 8;
  mount.origin = MakePose(Eigen::Vector3d(0, 0, 0.12), Eigen::Vector3d::Zero());
  m.joints.push_back(mount);
  return m;
}

struct ArmScene {
  World world;
  int robot = -1;
  static WorldOptions Options(bool joint_space) {
    WorldOptions o;
    o.stepper = (joint_space) ? Stepper::kAuto : Stepper::kOde;
    return o;
  }
  ArmScene(bool with_capsule, bool joint_space) : world(Options(joint_space)) {
    RobotOptions opt;
    opt.link_groups = {{"tool_pad", "tool"}};
    Eigen::VectorXd q0(7);
    q0 << 0.0, 0.6, 0.0, 1.2, 0.0, 0.9, 0.0;
    Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
    base.translation().z() = 1.0;  // on a pedestal, clear of everything but the capsule
    robot = world.addRobot(MakeArm(), base, q0, opt);
    if (!with_capsule) return;
    // a static forearm capsule under the pad, overlapping it by 4 mm so the
    // servo keeps pressing (contacts every step)
    const Eigen::Isometry3d pad = world.linkPose(robot, 8);
    const double r = 0.033;
    BodySpec arm;
    arm.name = "forearm";
    arm.group = "person";
    arm.type = BodyType::kStatic;
    arm.pose = pad;
    arm.pose.translation() += pad.linear() * Eigen::Vector3d(0, 0, 0.005 + r - 0.004);
    arm.pose.linear() = pad.linear() * Eigen::AngleAxisd(3.14159265358979 / 2, Eigen::Vector3d::UnitY());
    Geometry g;
    g.type = GeometryType::kCapsule;
    g.size = Eigen::Vector3d(r, 0.257, 0);
    arm.shapes.push_back({g, nullptr});
    world.addBody(arm);
  }
};

void BM_ArmPressingCapsule(benchmark::State& state) {
  ArmScene scene(true, state.range(0) != 0);
  for (int i = 0; i < 200; ++i) scene.world.step();  // settle into contact
  for (auto _ : state) {
    if (scene.world.step() != StepStatus::kOk) state.SkipWithError(scene.world.divergenceMessage().c_str());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["contacts"] = static_cast<double>(scene.world.contacts().size());
  state.counters["tool_N"] = scene.world.contactTotal("tool", "person").force;
  state.counters["rtf"] = benchmark::Counter(static_cast<double>(state.iterations()) * 0.001,
                                             benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ArmPressingCapsule)->Arg(0)->Arg(1);

void BM_ArmNoContacts(benchmark::State& state) {
  ArmScene scene(false, state.range(0) != 0);
  for (int i = 0; i < 200; ++i) scene.world.step();
  for (auto _ : state) {
    if (scene.world.step() != StepStatus::kOk) state.SkipWithError(scene.world.divergenceMessage().c_str());
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["contacts"] = static_cast<double>(scene.world.contacts().size());
  state.counters["rtf"] = benchmark::Counter(static_cast<double>(state.iterations()) * 0.001,
                                             benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ArmNoContacts)->Arg(0)->Arg(1);

void BM_CapsuleCapsuleDistance(benchmark::State& state) {
  DistanceQuery q;
  const int a = q.add("a", CapsuleShape(0.043, 0.279));
  const int b = q.add("b", CapsuleShape(0.033, 0.257));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  double t = 0;
  for (auto _ : state) {
    t += 1e-3;
    pose.translation() = Eigen::Vector3d(0.2 * std::sin(t), 0.1, 0.15);
    q.setPose(b, pose);
    benchmark::DoNotOptimize(q.distance(a, b));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_CapsuleCapsuleDistance);

void BM_PadClosestOfThreeArmCapsules(benchmark::State& state) {
  DistanceQuery q;
  const int pad = q.add("pad", BoxShape(Eigen::Vector3d(0.10, 0.05, 0.01)));
  Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
  std::vector<int> arm;
  for (int i = 0; i < 3; ++i) {
    p.translation() = Eigen::Vector3d(0.3 * i, 0, -0.1);
    p.linear() = Eigen::AngleAxisd(1.5708, Eigen::Vector3d::UnitY()).toRotationMatrix();
    arm.push_back(q.add("capsule" + std::to_string(i), CapsuleShape(0.04, 0.25), p));
  }
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  double t = 0;
  for (auto _ : state) {
    t += 1e-3;
    pose.translation() = Eigen::Vector3d(0.3 + 0.3 * std::sin(t), 0.02, 0.0);
    q.setPose(pad, pose);
    benchmark::DoNotOptimize(q.closest(pad, arm));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PadClosestOfThreeArmCapsules);

}  // namespace
}  // namespace tb

namespace tb {
namespace {

// A box face resting on a box: a two-link planar arm (joints about y, 0.3 m
// links of 1 kg) whose box pad (0.10 x 0.05 x 0.01 m) its servos press down
// on a static table box, four contact points (12 LCP rows on 2 dofs).
// range(0): 0 ODE (stepper ode, the baseline), 1 joint space with the
// landed solver (warm Gauss-Seidel with subspace minimisation), 2 Dantzig
// alone, 3 warm Gauss-Seidel alone (cap 100), 4 cold Gauss-Seidel with a
// 2000-sweep cap (the solver before), 5 warm Gauss-Seidel, Dantzig after
// the cap; range(1): 0 rigid table, 1 soft (skin, 2000 N/m).
RobotModel MakeTwoLinkWithPad() {
  RobotModel m;
  m.name = "two_link";
  Link base;
  base.name = "base";
  m.links.push_back(base);
  for (int i = 0; i < 2; ++i) {
    Link l;
    l.name = "l" + std::to_string(i);
    l.parent_joint = i;
    l.inertial.mass = 1.0;
    l.inertial.com = Eigen::Vector3d(0.15, 0, 0);
    l.inertial.inertia = Eigen::Vector3d(1e-3, 7.5e-3, 7.5e-3).asDiagonal();
    m.links.push_back(l);
    Joint j;
    j.name = "j" + std::to_string(i);
    j.type = JointType::kRevolute;
    j.parent_link = i;
    j.child_link = i + 1;
    j.origin = MakePose(Eigen::Vector3d(i == 0 ? 0.0 : 0.3, 0, 0), Eigen::Vector3d::Zero());
    j.axis = Eigen::Vector3d::UnitY();
    j.lower = -2.0;
    j.upper = 2.0;
    j.effort = 5.0;
    j.dof = i;
    m.joints.push_back(j);
    m.dof_joints.push_back(i);
  }
  Link pad;
  pad.name = "pad";
  pad.parent_joint = 2;
  pad.inertial.mass = 0.2;
  pad.inertial.inertia = Eigen::Matrix3d::Identity() * 1e-4;
  Geometry g;
  g.type = GeometryType::kBox;
  g.size = Eigen::Vector3d(0.10, 0.05, 0.01);
  pad.collisions.push_back(g);
  m.links.push_back(pad);
  Joint mount;
  mount.name = "mount";
  mount.type = JointType::kFixed;
  mount.parent_link = 2;
  mount.child_link = 3;
  mount.origin = MakePose(Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d::Zero());
  m.joints.push_back(mount);
  return m;
}

WorldOptions BoxOnBoxOptions(int solver) {
  WorldOptions o;
  o.stepper = solver != 0 ? Stepper::kAuto : Stepper::kOde;
  o.contact_solver = LcpOptions();  // 1: the landed solver (warm Gauss-Seidel, subspace minimisation)
  if (solver == 2) o.contact_solver.method = LcpMethod::kDantzig;
  if (solver == 3) o.contact_solver.subspace = false;
  if (solver == 4) {
    o.contact_solver.subspace = false;
    o.contact_solver.warm_start = false;
    o.contact_solver.max_sweeps = 2000;
  }
  if (solver == 5) {
    o.contact_solver.subspace = false;
    o.contact_solver.dantzig_fallback = true;
  }
  return o;
}

// A box pad on a two-slider carriage (z then x; no servo, no gravity
// compensation) resting by its weight on a static table box: four contact
// points face on face, exactly level (12 rows on 2 dofs).
RobotModel MakeCarriageWithPad() {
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
    l.inertial.mass = i == 0 ? 1.0 : 0.5;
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
  Link pad;
  pad.name = "pad";
  pad.parent_joint = 2;
  pad.inertial.mass = 0.2;
  pad.inertial.inertia = Eigen::Matrix3d::Identity() * 1e-4;
  Geometry g;
  g.type = GeometryType::kBox;
  g.size = Eigen::Vector3d(0.10, 0.05, 0.01);
  pad.collisions.push_back(g);
  m.links.push_back(pad);
  Joint mount;
  mount.name = "mount";
  mount.type = JointType::kFixed;
  mount.parent_link = 2;
  mount.child_link = 3;
  m.joints.push_back(mount);
  return m;
}

void BM_BoxOnBox(benchmark::State& state) {
  const int solver = int(state.range(0));
  const bool arm = state.range(1) != 0;
  if (solver == 2 && !LcpDantzigAvailable()) {
    state.SkipWithError("no Dantzig solver in this build");
    return;
  }
  World world(BoxOnBoxOptions(solver));
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  base.translation().z() = 0.5;
  int r;
  if (arm) {
    world.setGroupCompliance("table", 2000.0, 200.0);
    r = world.addRobot(MakeTwoLinkWithPad(), base, Eigen::Vector2d::Zero(), RobotOptions());
    world.setJointTargets(r, Eigen::Vector2d(0.05, 0.0));  // down through the table
  } else {
    RobotOptions o;
    o.gravity_compensation = false;
    o.kp = o.kd = Eigen::Vector2d::Zero();
    r = world.addRobot(MakeCarriageWithPad(), base, Eigen::Vector2d::Zero(), o);
  }
  BodySpec table;
  table.name = "table";
  table.group = "table";
  table.type = BodyType::kStatic;
  table.pose = Eigen::Isometry3d::Identity();
  table.pose.translation() = Eigen::Vector3d(arm ? 0.6 : 0.0, 0, 0.5 - 0.005 - 0.1 + (arm ? 0.001 : -0.001));
  Geometry g;
  g.type = GeometryType::kBox;
  g.size = Eigen::Vector3d(0.4, 0.4, 0.2);
  table.shapes.push_back({g, nullptr});
  world.addBody(table);
  for (int i = 0; i < 500; ++i) world.step();  // settle into contact
  world.resetSolverStats();
  for (auto _ : state) {
    if (world.step() != StepStatus::kOk) state.SkipWithError(world.divergenceMessage().c_str());
  }
  const SolverStats& s = world.solverStats();
  state.SetItemsProcessed(state.iterations());
  state.counters["contacts"] = double(world.contacts().size());
  state.counters["table_N"] = world.contactTotal(arm ? "robot" : "robot", "table").force;
  state.counters["sweeps"] = s.solves ? double(s.sweeps) / double(s.solves) : 0.0;
  state.counters["unconverged"] = double(s.unconverged);
  state.counters["fallbacks"] = double(s.fallbacks);
  state.counters["max_sweeps"] = double(s.max_sweeps);
  state.counters["worst_res"] = s.worst_residual;
}
BENCHMARK(BM_BoxOnBox)->ArgsProduct({{0, 1, 2, 3, 4, 5}, {0, 1}})->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace tb
