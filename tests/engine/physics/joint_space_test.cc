// JointSpaceDynamics against closed forms (the planar two-link arm, a bead on
// a turning rod), against Lagrange's equations by finite differences of its
// own mass matrix on a 3-D chain (the Coriolis and gyroscopic terms), and its
// LCP against hand-solved contact and friction problems.
#include "engine/physics/joint_space.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace tb {
namespace {

constexpr double kG = 9.81;

// A test chain described in local frames, placed by its own forward pass.
struct TestLink {
  int parent = -1;
  bool revolute = true;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // joint frame in the parent body's frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           // in the joint frame
  Eigen::Vector3d com = Eigen::Vector3d::Zero();             // in the body frame
  double mass = 1.0;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Identity();
};

JointSpaceDynamics Make(const std::vector<TestLink>& links) {
  std::vector<JointSpaceDynamics::Body> bodies;
  for (const TestLink& l : links) bodies.push_back({l.parent, l.revolute, l.mass, l.inertia});
  return JointSpaceDynamics(bodies);
}

void Place(const std::vector<TestLink>& links, const Eigen::VectorXd& q, JointSpaceDynamics* js) {
  std::vector<Eigen::Isometry3d> x(links.size());
  for (size_t i = 0; i < links.size(); ++i) {
    const TestLink& l = links[i];
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (l.revolute)
      motion.linear() = Eigen::AngleAxisd(q[Eigen::Index(i)], l.axis).toRotationMatrix();
    else
      motion.translation() = l.axis * q[Eigen::Index(i)];
    x[i] = (l.parent >= 0 ? x[size_t(l.parent)] : Eigen::Isometry3d::Identity()) * l.origin * motion;
    js->rot[i] = x[i].linear();
    js->com[i] = x[i] * l.com;
    js->axis[i] = x[i].linear() * l.axis;
    js->anchor[i] = x[i].translation();
  }
}

std::vector<Eigen::Vector3d> Zeros(int n) { return std::vector<Eigen::Vector3d>(size_t(n), Eigen::Vector3d::Zero()); }

Eigen::Isometry3d Along(const Eigen::Vector3d& t) {
  Eigen::Isometry3d x = Eigen::Isometry3d::Identity();
  x.translation() = t;
  return x;
}

// Spong, Hutchinson & Vidyasagar, Robot Modeling and Control, sec. 7.4: the
// planar elbow arm's D(q), Christoffel terms and gravity vector.
TEST(JointSpaceDynamics, PlanarTwoLinkArmMatchesTheTextbook) {
  const double m1 = 1.3, m2 = 0.7, l1 = 0.5, lc1 = 0.2, lc2 = 0.3, i1 = 0.04, i2 = 0.02;
  std::vector<TestLink> links(2);
  links[0].com = Eigen::Vector3d(lc1, 0, 0);
  links[0].mass = m1;
  links[0].inertia = Eigen::Vector3d(0.01, 0.03, i1).asDiagonal();
  links[1].parent = 0;
  links[1].origin = Along(Eigen::Vector3d(l1, 0, 0));
  links[1].com = Eigen::Vector3d(lc2, 0, 0);
  links[1].mass = m2;
  links[1].inertia = Eigen::Vector3d(0.005, 0.02, i2).asDiagonal();
  JointSpaceDynamics js = Make(links);
  const Eigen::Vector3d gravity(0, -kG, 0);
  for (const auto& [q1, q2, qd1, qd2] : std::vector<std::array<double, 4>>{{0.3, -1.1, 0.7, -2.0}, {2.0, 0.4, -1.5, 0.3}, {0, 0, 0, 0}}) {
    Place(links, Eigen::Vector2d(q1, q2), &js);
    js.velocities(Eigen::Vector2d(qd1, qd2));
    js.dynamics(gravity, Zeros(2), Zeros(2));
    const double c2 = std::cos(q2), h = -m2 * l1 * lc2 * std::sin(q2);
    Eigen::Matrix2d d;
    d(0, 0) = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2) + i1 + i2;
    d(0, 1) = d(1, 0) = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
    d(1, 1) = m2 * lc2 * lc2 + i2;
    const Eigen::Vector2d coriolis(h * (2 * qd1 * qd2 + qd2 * qd2), -h * qd1 * qd1);
    const Eigen::Vector2d grav((m1 * lc1 + m2 * l1) * kG * std::cos(q1) + m2 * lc2 * kG * std::cos(q1 + q2),
                               m2 * lc2 * kG * std::cos(q1 + q2));
    EXPECT_LT((js.M - d).norm(), 1e-12) << js.M;
    EXPECT_LT((js.f - (-coriolis - grav)).norm(), 1e-12) << js.f.transpose();
  }
}

// A bead of mass m sliding on a rod that turns about z: M = diag(I + m r^2,
// m), the Coriolis torque 2 m r rdot thetadot and the centrifugal force
// m r thetadot^2 (Goldstein's bead on a rotating wire).
TEST(JointSpaceDynamics, BeadOnATurningRodFeelsCoriolisAndCentrifugalForces) {
  const double m = 0.4, rod_i = 0.03;
  std::vector<TestLink> links(2);
  links[0].mass = 1e-9;
  links[0].inertia = Eigen::Vector3d(0.01, 0.01, rod_i).asDiagonal();
  links[1].parent = 0;
  links[1].revolute = false;
  links[1].axis = Eigen::Vector3d::UnitX();
  links[1].mass = m;
  links[1].inertia = Eigen::Matrix3d::Identity() * 1e-6;
  JointSpaceDynamics js = Make(links);
  const double r = 0.6, rdot = -0.8, thetadot = 2.5;
  Place(links, Eigen::Vector2d(0.9, r), &js);
  js.velocities(Eigen::Vector2d(thetadot, rdot));
  js.dynamics(Eigen::Vector3d(0, 0, -kG), Zeros(2), Zeros(2));
  EXPECT_NEAR(js.M(0, 0), rod_i + 1e-6 + m * r * r, 1e-12);
  EXPECT_NEAR(js.M(0, 1), 0.0, 1e-12);
  EXPECT_NEAR(js.M(1, 1), m, 1e-12);
  EXPECT_NEAR(js.f[0], -2 * m * r * rdot * thetadot, 1e-12);
  EXPECT_NEAR(js.f[1], m * r * thetadot * thetadot, 1e-12);
}

// A 3-D chain with skew axes, offsets, a slider and full inertias: f must be
// Lagrange's -(Mdot qd - dT/dq) - dV/dq, with the derivatives of M(q) taken
// by central differences (an independent route to the velocity-product and
// gyroscopic terms the code computes by recursion).
TEST(JointSpaceDynamics, ThreeDimensionalChainObeysLagrangesEquations) {
  std::vector<TestLink> links(4);
  auto inertia = [](double a, double b, double c, double xy) {
    Eigen::Matrix3d i = Eigen::Vector3d(a, b, c).asDiagonal();
    i(0, 1) = i(1, 0) = xy;
    return i;
  };
  links[0].axis = Eigen::Vector3d(0.2, 0.1, 1).normalized();
  links[0].com = Eigen::Vector3d(0.05, 0.1, 0.3);
  links[0].mass = 2.0;
  links[0].inertia = inertia(0.05, 0.04, 0.02, 0.004);
  links[1].parent = 0;
  links[1].origin = Along(Eigen::Vector3d(0.0, 0.1, 0.4));
  links[1].origin.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 0.3, 0).normalized()).toRotationMatrix();
  links[1].axis = Eigen::Vector3d::UnitY();
  links[1].com = Eigen::Vector3d(0.25, 0.02, -0.03);
  links[1].mass = 1.2;
  links[1].inertia = inertia(0.01, 0.03, 0.035, -0.002);
  links[2].parent = 1;
  links[2].revolute = false;
  links[2].origin = Along(Eigen::Vector3d(0.5, 0, 0));
  links[2].axis = Eigen::Vector3d(1, 0.2, -0.1).normalized();
  links[2].com = Eigen::Vector3d(0.02, 0.0, 0.05);
  links[2].mass = 0.5;
  links[2].inertia = inertia(0.002, 0.003, 0.001, 0.0005);
  links[3].parent = 2;
  links[3].origin = Along(Eigen::Vector3d(0.1, 0, 0));
  links[3].axis = Eigen::Vector3d(0, 0.6, 0.8);
  links[3].com = Eigen::Vector3d(0.0, 0.07, 0.02);
  links[3].mass = 0.3;
  links[3].inertia = inertia(0.001, 0.0015, 0.0008, 0.0001);
  JointSpaceDynamics js = Make(links);
  const Eigen::Vector3d gravity(0.3, -0.2, -kG);
  Eigen::Vector4d q(0.4, -0.9, 0.12, 1.3), qd(1.1, -2.3, 0.7, 3.1);
  auto massAt = [&](const Eigen::Vector4d& x) {
    Place(links, x, &js);
    js.velocities(Eigen::Vector4d::Zero());
    js.dynamics(Eigen::Vector3d::Zero(), Zeros(4), Zeros(4));
    return Eigen::Matrix4d(js.M);
  };
  auto potential = [&](const Eigen::Vector4d& x) {
    Place(links, x, &js);
    double v = 0;
    for (int i = 0; i < 4; ++i) v -= links[size_t(i)].mass * gravity.dot(js.com[size_t(i)]);
    return v;
  };
  const double eps = 1e-6;
  Eigen::Matrix4d mdot = Eigen::Matrix4d::Zero();
  Eigen::Vector4d dt_dq, dv_dq;
  for (int k = 0; k < 4; ++k) {
    Eigen::Vector4d e = Eigen::Vector4d::Zero();
    e[k] = eps;
    const Eigen::Matrix4d dm = (massAt(q + e) - massAt(q - e)) / (2 * eps);
    mdot += dm * qd[k];
    dt_dq[k] = 0.5 * qd.dot(dm * qd);
    dv_dq[k] = (potential(q + e) - potential(q - e)) / (2 * eps);
  }
  const Eigen::Vector4d expected = -(mdot * qd - dt_dq) - dv_dq;
  Place(links, q, &js);
  js.velocities(qd);
  js.dynamics(gravity, Zeros(4), Zeros(4));
  EXPECT_LT((js.f - expected).norm(), 1e-6 * expected.norm()) << js.f.transpose() << "\n" << expected.transpose();
  // and twice the kinetic energy from the body velocities is qd' M qd
  double two_t = 0;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Matrix3d iw = js.rot[size_t(i)] * links[size_t(i)].inertia * js.rot[size_t(i)].transpose();
    two_t += links[size_t(i)].mass * js.v[size_t(i)].squaredNorm() + js.w[size_t(i)].dot(iw * js.w[size_t(i)]);
  }
  EXPECT_NEAR(qd.dot(js.M * qd), two_t, 1e-12 * two_t);
}

// A 2 kg block on two sliders (x, then z) resting on a rigid floor row, 10 N
// pushing it along x, mu 0.3: the floor carries m g, friction saturates at
// mu m g and the block accelerates at (10 - mu m g) / m (by hand); with 2 N
// it sticks (friction 2 N, no motion).
TEST(JointSpaceDynamics, ContactAndFrictionRowsSolveTheHandWorkedLcp) {
  const double m = 2.0, mu = 0.3, h = 0.001;
  for (const double push : {10.0, 2.0}) {
    std::vector<TestLink> links(2);
    links[0].revolute = false;
    links[0].axis = Eigen::Vector3d::UnitX();
    links[0].mass = 1e-9;
    links[0].inertia = Eigen::Matrix3d::Identity() * 1e-9;
    links[1].parent = 0;
    links[1].revolute = false;
    links[1].mass = m;
    links[1].inertia = Eigen::Matrix3d::Identity() * 0.01;
    JointSpaceDynamics js = Make(links);
    Place(links, Eigen::Vector2d::Zero(), &js);
    Eigen::VectorXd qd = Eigen::VectorXd::Zero(2);
    js.velocities(qd);
    std::vector<Eigen::Vector3d> force = Zeros(2);
    force[1] = Eigen::Vector3d(push, 0, 0);
    js.dynamics(Eigen::Vector3d(0, 0, -kG), force, Zeros(2));
    js.reserveRows(2);
    js.clearRows();
    const Eigen::Vector3d p(0, 0, 0);
    const int rn = js.addRow(0.0, 0.0, INFINITY, 0.0);
    js.addPointRow(1, p, Eigen::Vector3d::UnitZ(), 1.0, js.rowData(rn));
    const int rt = js.addRow(0.0, -mu, mu, 0.0, rn);
    js.addPointRow(1, p, Eigen::Vector3d::UnitX(), 1.0, js.rowData(rt));
    ASSERT_TRUE(js.solve(h, &qd));
    EXPECT_NEAR(js.lambda()[rn], m * kG, 1e-6);
    const double friction = std::min(push, mu * m * kG);
    EXPECT_NEAR(js.lambda()[rt], -friction, 1e-6) << push;
    EXPECT_NEAR(qd[1], 0.0, 1e-9);
    EXPECT_NEAR(qd[0], h * (push - friction) / (m + 1e-9), 1e-9) << push;
  }
}

TEST(JointSpaceDynamics, RefusesAChildBeforeItsParent) {
  EXPECT_THROW(JointSpaceDynamics({{1, true, 1.0, Eigen::Matrix3d::Identity()}, {-1, true, 1.0, Eigen::Matrix3d::Identity()}}),
               std::invalid_argument);
}

TEST(JointSpaceDynamics, SingularMassMatrixIsReported) {
  JointSpaceDynamics js({{-1, true, 0.0, Eigen::Matrix3d::Zero()}});
  js.velocities(Eigen::VectorXd::Zero(1));
  js.dynamics(Eigen::Vector3d::Zero(), Zeros(1), Zeros(1));
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(1);
  EXPECT_FALSE(js.solve(0.001, &qd));
}

}  // namespace
}  // namespace tb
