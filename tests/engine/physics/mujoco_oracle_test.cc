// An independent oracle for the joint-space dynamics: MuJoCo 2.2.2 (Debian
// libmujoco-dev, test-only and optional) compiles the bundled URDFs itself
// (its own parser, its own recursive Newton-Euler and composite-rigid-body
// algorithms) and must give the same joint-space mass matrix M(q) and bias
// forces C(q, qd) qd + g(q) as ours at random configurations and rates, to
// 1e-9 relative. Then, with MuJoCo's energy as the measure, an undamped and
// unservoed 7-DOF arm swinging 10 s in World keeps its energy. Without
// MuJoCo the tests skip with a message (CI installs it: scripts/setup.sh,
// and there a missing MuJoCo fails).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/model/kinematics.h"
#include "engine/model/urdf_loader.h"
#include "engine/physics/multibody.h"
#include "engine/physics/world.h"

#ifdef TB_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif

namespace tb {
namespace {

const char* const kRobots[] = {"sawyer/sawyer_arm.urdf", "baxter/baxter_arm.urdf", "nao/nao_upper.urdf",
                               "zeno/zeno_arm.urdf"};

std::string RobotPath(const std::string& rel) { return std::string(TB_ASSETS_DIR) + "/robots/" + rel; }

#ifdef TB_HAVE_MUJOCO

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The URDF as MuJoCo should read it: its shapes removed (the NAO's meshes
// use package:// paths MuJoCo cannot resolve; shapes play no part in M or
// the bias), everything else (links, inertials, joints) the file's own.
struct MjRobot {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::vector<int> dof_of;  // per dof of ours: MuJoCo's dof address
  MjRobot(const std::string& urdf_path, const RobotModel& ours) {
    std::string xml = ReadText(urdf_path);
    xml = std::regex_replace(xml, std::regex("<visual>[\\s\\S]*?</visual>"), "");
    xml = std::regex_replace(xml, std::regex("<collision>[\\s\\S]*?</collision>"), "");
    const std::string tmp = testing::TempDir() + "/mj_" + ours.name + ".urdf";
    std::ofstream(tmp) << xml;
    char err[1000] = "";
    m = mj_loadXML(tmp.c_str(), nullptr, err, sizeof err);
    if (!m) {
      ADD_FAILURE() << "MuJoCo could not compile " << urdf_path << ": " << err;
      return;
    }
    m->opt.gravity[0] = 0;
    m->opt.gravity[1] = 0;
    m->opt.gravity[2] = -9.81;
    m->opt.enableflags |= mjENBL_ENERGY;
    d = mj_makeData(m);
    for (int k = 0; k < ours.numDofs(); ++k) {
      const int j = mj_name2id(m, mjOBJ_JOINT, ours.dofJoint(k).name.c_str());
      EXPECT_GE(j, 0) << ours.dofJoint(k).name;
      dof_of.push_back(j >= 0 ? m->jnt_dofadr[j] : 0);
    }
    EXPECT_EQ(m->nv, ours.numDofs()) << urdf_path;
  }
  ~MjRobot() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
  void set(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    for (size_t k = 0; k < dof_of.size(); ++k) {
      const int j = m->dof_jntid[dof_of[k]];
      d->qpos[m->jnt_qposadr[j]] = q[Eigen::Index(k)];
      d->qvel[dof_of[k]] = qd[Eigen::Index(k)];
    }
    mj_forward(m, d);
  }
  Eigen::MatrixXd massMatrix() const {
    std::vector<mjtNum> dense(size_t(m->nv * m->nv));
    mj_fullM(m, dense.data(), d->qM);
    Eigen::MatrixXd out(dof_of.size(), dof_of.size());
    for (size_t a = 0; a < dof_of.size(); ++a)
      for (size_t b = 0; b < dof_of.size(); ++b) out(Eigen::Index(a), Eigen::Index(b)) = dense[size_t(dof_of[a] * m->nv + dof_of[b])];
    return out;
  }
  Eigen::VectorXd bias() const {
    Eigen::VectorXd out(dof_of.size());
    for (size_t a = 0; a < dof_of.size(); ++a) out[Eigen::Index(a)] = d->qfrc_bias[dof_of[a]];
    return out;
  }
  double energy() const { return d->energy[0] + d->energy[1]; }
};

#endif

TEST(MujocoOracle, MassMatrixAndBiasForcesAgreeOnEveryBundledRobot) {
#ifndef TB_HAVE_MUJOCO
  if (std::getenv("CI")) FAIL() << "MuJoCo is missing in CI: scripts/setup.sh installs libmujoco-dev";
  GTEST_SKIP() << "MuJoCo not found at configure time (apt-get install libmujoco-dev): the oracle did not run";
#else
  std::mt19937 rng(24);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (const char* rel : kRobots) {
    const RobotModel model = LoadUrdf(RobotPath(rel));
    MjRobot mj(RobotPath(rel), model);
    ASSERT_NE(mj.m, nullptr);
    const Multibody mb = Multibody::Build(model, Eigen::Isometry3d::Identity(), 0.01);
    MultibodyData data(mb);
    const Eigen::VectorXd lo = lowerLimits(model), hi = upperLimits(model);
    double worst_m = 0.0, worst_b = 0.0;
    for (int trial = 0; trial < 100; ++trial) {
      Eigen::VectorXd q(model.numDofs()), qd(model.numDofs());
      for (int k = 0; k < q.size(); ++k) {
        const double a = std::isfinite(lo[k]) ? lo[k] : -3.0, b = std::isfinite(hi[k]) ? hi[k] : 3.0;
        q[k] = a + (b - a) * 0.5 * (1.0 + unit(rng));
        qd[k] = 2.0 * unit(rng);
      }
      mj.set(q, qd);
      const Eigen::MatrixXd m_mj = mj.massMatrix();
      const Eigen::VectorXd b_mj = mj.bias();
      const Eigen::MatrixXd m_ours = MassMatrix(mb, data, q);
      const Eigen::VectorXd b_ours = BiasForces(mb, data, q, qd, Eigen::Vector3d(0, 0, -9.81));
      worst_m = std::max(worst_m, (m_ours - m_mj).norm() / m_mj.norm());
      worst_b = std::max(worst_b, (b_ours - b_mj).norm() / std::max(b_mj.norm(), 1e-12));
    }
    std::printf("[ oracle   ] %s: worst relative error M %.2e, bias %.2e (100 configurations)\n", model.name.c_str(),
                worst_m, worst_b);
    EXPECT_LE(worst_m, 1e-9) << rel;
    EXPECT_LE(worst_b, 1e-9) << rel;
  }
#endif
}

// The Sawyer (7 DOF), no servo, no gravity compensation, no joint damping,
// no limits in reach: first damped (teach mode) until it hangs at rest, then
// released 0.3-0.5 rad away from that pose on every joint and left to swing
// 10 s. Semi-implicit Euler (World's step, as dWorldStep's) does not conserve
// energy exactly: it drifts, to first order in h. What the integrator
// predicts is checked against MuJoCo's own semi-implicit Euler (mjINT_EULER:
// qd += h qdd, q += h qd, the same scheme on its own dynamics) from the same
// state: the same energy at every step to 5 % of the drift, so the same
// drift; and halving h about halves it.
// Measured: 0.88 J in 10 s at 1 ms (24 % of the largest kinetic energy, 3.6
// J; 0.7 % of the total energy with MuJoCo's potential zero at z = 0), 0.40
// J at 0.5 ms, 0.09 J at 0.1 ms.
struct Swing {
  double e0 = 0, worst = 0, max_ke = 0, worst_vs_mujoco = 0;
};

Swing SwingTheSawyer(double h, MjRobot& mj, const RobotModel& model, const Eigen::VectorXd& q0) {
  Swing out;
  RobotOptions o;
  o.gravity_compensation = false;
  o.kp = o.kd = Eigen::VectorXd::Zero(model.numDofs());
  WorldOptions wopt;
  wopt.timestep = h;
  World w(wopt);
  const int r = w.addRobot(model, Eigen::Isometry3d::Identity(), q0, o);
  // MuJoCo's own Euler run from the same state, in a second mjData
  mjData* peer = mj_makeData(mj.m);
  mj.m->opt.timestep = h;
  mj.m->opt.integrator = mjINT_EULER;
  mj.m->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_LIMIT;  // (none in reach; the URDF's own ranges are off)
  for (size_t k = 0; k < mj.dof_of.size(); ++k) peer->qpos[mj.m->jnt_qposadr[mj.m->dof_jntid[mj.dof_of[k]]]] = q0[Eigen::Index(k)];
  mj_forward(mj.m, peer);
  mj.set(w.q(r), w.qd(r));
  out.e0 = mj.energy();
  const int steps = int(std::lround(10.0 / h));
  for (int i = 0; i < steps; ++i) {
    if (w.step() != StepStatus::kOk) {
      ADD_FAILURE() << w.divergenceMessage();
      break;
    }
    mj_step(mj.m, peer);
    mj_forward(mj.m, peer);  // (its energy at the new state)
    mj.set(w.q(r), w.qd(r));
    out.worst = std::max(out.worst, std::fabs(mj.energy() - out.e0));
    out.max_ke = std::max(out.max_ke, mj.d->energy[1]);
    out.worst_vs_mujoco = std::max(out.worst_vs_mujoco, std::fabs(mj.energy() - (peer->energy[0] + peer->energy[1])));
  }
  EXPECT_TRUE(w.jointSpaceActive());
  mj_deleteData(peer);
  return out;
}

TEST(MujocoOracle, AnUndampedArmSwingingTenSecondsDriftsAsItsIntegratorPredicts) {
#ifndef TB_HAVE_MUJOCO
  if (std::getenv("CI")) FAIL() << "MuJoCo is missing in CI: scripts/setup.sh installs libmujoco-dev";
  GTEST_SKIP() << "MuJoCo not found at configure time (apt-get install libmujoco-dev): the oracle did not run";
#else
  RobotModel model = LoadUrdf(RobotPath(kRobots[0]));
  for (Joint& j : model.joints) {
    if (j.type == JointType::kRevolute) j.type = JointType::kContinuous;  // no stops in reach
    j.damping = 0.0;
  }
  MjRobot mj(RobotPath(kRobots[0]), model);
  ASSERT_NE(mj.m, nullptr);
  for (int k = 0; k < mj.m->nv; ++k) mj.m->dof_damping[k] = 0.0;
  // the hanging rest pose: the arm damped (teach mode's stable damping) until it stops
  Eigen::VectorXd q_rest;
  {
    World settle;
    RobotOptions o;
    o.gravity_compensation = false;
    const int r = settle.addRobot(model, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(model.numDofs()), o);
    settle.setTeachMode(r, true);
    for (int i = 0; i < 60000; ++i) ASSERT_EQ(settle.step(), StepStatus::kOk) << settle.divergenceMessage();
    ASSERT_LT(settle.qd(r).norm(), 1e-3);
    q_rest = settle.q(r);
  }
  Eigen::VectorXd offset(model.numDofs());
  offset << 0.4, -0.3, 0.5, 0.35, -0.45, 0.3, 0.5;
  const Swing a = SwingTheSawyer(0.001, mj, model, q_rest + offset);
  const Swing b = SwingTheSawyer(0.0005, mj, model, q_rest + offset);
  std::printf("[ oracle   ] energy at 1 ms: largest kinetic %.4f J, worst |E - E0| %.5f J (%.2f %% of it, %.3f %% of E0), "
              "against MuJoCo's Euler %.2e J; at 0.5 ms %.5f J\n",
              a.max_ke, a.worst, 100.0 * a.worst / a.max_ke, 100.0 * a.worst / a.e0, a.worst_vs_mujoco, b.worst);
  EXPECT_GT(a.max_ke, 0.5);  // it swung
  // MuJoCo's Euler drifts the same (the two runs part only slowly: 3e-4 J at
  // 1 ms, 1e-2 J at 0.5 ms over the 10 s)
  EXPECT_LE(a.worst_vs_mujoco, 0.05 * a.worst);
  EXPECT_LE(b.worst_vs_mujoco, 0.05 * b.worst);
  EXPECT_GT(a.worst / b.worst, 1.4);  // first order: 2 (measured 2.2)
  EXPECT_LT(a.worst / b.worst, 3.0);
  EXPECT_LE(a.worst, 0.01 * a.e0);  // the 1 %, of the total energy (MuJoCo's potential zero at z = 0)
#endif
}

}  // namespace
}  // namespace tb
