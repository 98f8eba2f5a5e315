// FK, Jacobian and IK solve times for the 7-DOF Sawyer-type arm. Baseline:
// FK of a 1-DOF chain, so results can be read as ratios across machines.
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "engine/model/kinematics.h"
#include "engine/model/urdf_loader.h"

namespace {

const tb::RobotModel& Sawyer() {
  static const tb::RobotModel m =
      tb::LoadUrdf(std::string(TB_ASSETS_DIR) + "/robots/sawyer/sawyer_arm.urdf");
  return m;
}

const tb::RobotModel& OneDof() {
  static const tb::RobotModel m = tb::LoadUrdfFromString(R"(<robot name="one">
    <link name="a"/><link name="b"/>
    <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
      <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
      <limit lower="-3" upper="3" effort="1" velocity="1"/></joint></robot>)",
                                                         "one.urdf");
  return m;
}

Eigen::VectorXd Home() {
  Eigen::VectorXd q(7);
  q << 0, -0.8, 0, 1.6, 0, 0.8, 0;
  return q;
}

void BM_FkOneDofBaseline(benchmark::State& state) {
  const tb::RobotModel& m = OneDof();
  std::vector<Eigen::Isometry3d> poses(m.links.size());
  Eigen::VectorXd q = Eigen::VectorXd::Constant(1, 0.3);
  for (auto _ : state) {
    q[0] += 1e-6;
    tb::forwardKinematics(m, q, poses);
    benchmark::DoNotOptimize(poses.data());
  }
}
BENCHMARK(BM_FkOneDofBaseline);

void BM_FkSawyer(benchmark::State& state) {
  const tb::RobotModel& m = Sawyer();
  std::vector<Eigen::Isometry3d> poses(m.links.size());
  Eigen::VectorXd q = Home();
  for (auto _ : state) {
    q[0] += 1e-6;
    tb::forwardKinematics(m, q, poses);
    benchmark::DoNotOptimize(poses.data());
  }
  state.counters["links"] = static_cast<double>(m.links.size());
}
BENCHMARK(BM_FkSawyer);

void BM_JacobianSawyer(benchmark::State& state) {
  const tb::RobotModel& m = Sawyer();
  std::vector<Eigen::Isometry3d> poses(m.links.size());
  Eigen::MatrixXd jac(6, 7);
  tb::forwardKinematics(m, Home(), poses);
  const int link = m.linkIndex("tool_cloth");
  for (auto _ : state) {
    tb::pointJacobian(m, poses, link, Eigen::Vector3d(0, 0, 0.0025), jac);
    benchmark::DoNotOptimize(jac.data());
  }
}
BENCHMARK(BM_JacobianSawyer);

// One control step of DMP execution: the full-pose target moved 1 mm and
// 0.1 deg since the last step, warm-started from the last solution.
void BM_IkSawyerTrackingStep(benchmark::State& state) {
  const tb::RobotModel& m = Sawyer();
  tb::IkSolver solver(m);
  const int link = m.linkIndex("tool_cloth");
  Eigen::VectorXd q = Home();
  std::vector<Eigen::Isometry3d> poses;
  tb::forwardKinematics(m, q, poses);
  tb::IkTarget target;
  target.link = link;
  target.position = poses[link].translation();
  target.orientation = poses[link].linear();
  const Eigen::Matrix3d turn =
      Eigen::AngleAxisd(0.1 * 3.14159265358979 / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
  double sign = 1.0;
  long step = 0, iterations = 0;
  for (auto _ : state) {
    if (++step % 200 == 0) sign = -sign;  // sweep back and forth over 0.2 m
    target.position.y() += sign * 1e-3;
    target.orientation = target.orientation * (sign > 0 ? turn : turn.transpose());
    const tb::IkResult r = solver.solve(target, q);
    iterations += r.iterations;
    benchmark::DoNotOptimize(q.data());
  }
  state.counters["iters/solve"] = benchmark::Counter(static_cast<double>(iterations) / step);
}
BENCHMARK(BM_IkSawyerTrackingStep);

// Mouse dragging: position-only target for a grabbed point, moved 2 mm per frame.
void BM_IkSawyerDragStep(benchmark::State& state) {
  const tb::RobotModel& m = Sawyer();
  tb::IkSolver solver(m);
  const int link = m.linkIndex("right_l4");
  Eigen::VectorXd q = Home();
  std::vector<Eigen::Isometry3d> poses;
  tb::forwardKinematics(m, q, poses);
  tb::IkTarget target;
  target.link = link;
  target.point_in_link = Eigen::Vector3d(0, 0, 0.05);
  target.position = poses[link] * target.point_in_link;
  target.position_only = true;
  double sign = 1.0;
  long step = 0;
  for (auto _ : state) {
    if (++step % 100 == 0) sign = -sign;
    target.position.z() += sign * 2e-3;
    benchmark::DoNotOptimize(solver.solve(target, q));
  }
}
BENCHMARK(BM_IkSawyerDragStep);

// A cold solve: from the home pose to a random reachable full-pose target.
void BM_IkSawyerColdSolve(benchmark::State& state) {
  const tb::RobotModel& m = Sawyer();
  tb::IkOptions opt;
  opt.max_iterations = 300;
  opt.random_restarts = 10;
  tb::IkSolver solver(m, opt);
  const int link = m.linkIndex("right_hand");
  std::mt19937 rng(1);
  std::vector<tb::IkTarget> targets(64);
  std::vector<Eigen::Isometry3d> poses;
  for (tb::IkTarget& t : targets) {
    Eigen::VectorXd q(7);
    for (int d = 0; d < 7; ++d) {
      std::uniform_real_distribution<double> u(m.dofJoint(d).lower * 0.95, m.dofJoint(d).upper * 0.95);
      q[d] = u(rng);
    }
    tb::forwardKinematics(m, q, poses);
    t.link = link;
    t.position = poses[link].translation();
    t.orientation = poses[link].linear();
  }
  Eigen::VectorXd q(7);
  size_t i = 0;
  long solved = 0, solves = 0;
  for (auto _ : state) {
    q = Home();
    solved += solver.solve(targets[i++ % targets.size()], q).success;
    ++solves;
  }
  state.counters["success"] = benchmark::Counter(static_cast<double>(solved) / solves);
}
BENCHMARK(BM_IkSawyerColdSolve);

}  // namespace
