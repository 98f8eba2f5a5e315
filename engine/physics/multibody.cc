#include "engine/physics/multibody.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/model/kinematics.h"

namespace tb {

Multibody Multibody::Build(const RobotModel& model, const Eigen::Isometry3d& base, double min_body_mass,
                           int own_group) {
  const int n_links = int(model.links.size());
  if (n_links == 0) throw std::invalid_argument("Multibody: robot '" + model.name + "' has no links");
  if (!(min_body_mass > 0.0) || !std::isfinite(min_body_mass))
    throw std::invalid_argument("Multibody: robot '" + model.name + "': the minimum body mass must be positive");
  Multibody mb;
  mb.model = model;
  mb.base = base;
  mb.group_root = FixedJointGroups(model, own_group);
  // the link offsets within a group do not depend on q (fixed joints only)
  std::vector<Eigen::Isometry3d> poses;
  forwardKinematics(model, Eigen::VectorXd::Zero(model.numDofs()), poses);
  mb.link_offset.assign(size_t(n_links), Eigen::Isometry3d::Identity());
  mb.group_mass.assign(size_t(n_links), MassProps());
  mb.body_of_link.assign(size_t(n_links), -1);
  mb.body_of_dof.assign(size_t(model.numDofs()), -1);
  std::vector<int> body_of_group(size_t(n_links), -1);
  for (int root = 0; root < n_links; ++root) {
    if (mb.group_root[size_t(root)] != root) continue;
    const Eigen::Isometry3d root_inv = poses[size_t(root)].inverse();
    for (int l = 0; l < n_links; ++l)
      if (mb.group_root[size_t(l)] == root) mb.link_offset[size_t(l)] = root_inv * poses[size_t(l)];
    mb.group_mass[size_t(root)] = GroupMass(model, mb.group_root, root, mb.link_offset, min_body_mass);
    const int pj = model.links[size_t(root)].parent_joint;
    if (pj < 0) continue;  // the base
    const Joint& j = model.joints[size_t(pj)];
    if (j.dof < 0) continue;  // (own_group below a fixed joint: a group, not a body on a dof)
    Body b;
    b.link = root;
    b.dof = j.dof;
    b.parent = body_of_group[size_t(mb.group_root[size_t(j.parent_link)])];
    b.revolute = j.type != JointType::kPrismatic;
    b.mass = mb.group_mass[size_t(root)];
    body_of_group[size_t(root)] = int(mb.bodies.size());
    mb.body_of_dof[size_t(j.dof)] = int(mb.bodies.size());
    mb.bodies.push_back(b);
  }
  for (int l = 0; l < n_links; ++l) {
    int g = mb.group_root[size_t(l)];
    // a group of its own below a fixed joint rides on its parent's body
    while (body_of_group[size_t(g)] < 0 && model.links[size_t(g)].parent_joint >= 0 &&
           model.joints[size_t(model.links[size_t(g)].parent_joint)].dof < 0)
      g = mb.group_root[size_t(model.joints[size_t(model.links[size_t(g)].parent_joint)].parent_link)];
    mb.body_of_link[size_t(l)] = body_of_group[size_t(g)];
  }
  return mb;
}

JointSpaceDynamics Multibody::forest() const {
  std::vector<JointSpaceDynamics::Body> out;
  out.reserve(bodies.size());
  for (const Body& b : bodies) out.push_back({b.parent, b.revolute, b.mass.mass, b.mass.inertia});
  return JointSpaceDynamics(std::move(out));
}

MultibodyData::MultibodyData(const Multibody& mb)
    : link_pose(mb.model.links.size(), Eigen::Isometry3d::Identity()),
      js(mb.forest()),
      q(Eigen::VectorXd::Zero(mb.numDofs())),
      qd(Eigen::VectorXd::Zero(mb.numDofs())) {}

void PlaceBodies(const Multibody& mb, MultibodyData& data) {
  for (int k = 0; k < mb.numBodies(); ++k) {
    const Multibody::Body& b = mb.bodies[size_t(k)];
    const Eigen::Isometry3d& t = data.link_pose[size_t(b.link)];
    const Joint& j = mb.model.joints[size_t(mb.model.links[size_t(b.link)].parent_joint)];
    data.js.rot[size_t(k)] = t.linear();  // the body's frame is its root link's, the joint's child
    data.js.com[size_t(k)] = t * b.mass.com;
    data.js.axis[size_t(k)] = t.linear() * j.axis;
    data.js.anchor[size_t(k)] = t.translation();
  }
}

void ForwardKinematics(const Multibody& mb, MultibodyData& data, const Eigen::VectorXd& q) {
  forwardKinematics(mb.model, q, data.link_pose);
  for (Eigen::Isometry3d& p : data.link_pose) p = mb.base * p;
  data.q = q;
  PlaceBodies(mb, data);
}

namespace {
// forest index k carries dof mb.bodies[k].dof: joint rates in forest order
void ToForest(const Multibody& mb, const Eigen::VectorXd& x, Eigen::VectorXd* out) {
  out->resize(mb.numBodies());
  for (int k = 0; k < mb.numBodies(); ++k) (*out)[k] = x[mb.bodies[size_t(k)].dof];
}
}  // namespace

const Eigen::MatrixXd& MassMatrix(const Multibody& mb, MultibodyData& data, const Eigen::VectorXd& q) {
  ForwardKinematics(mb, data, q);
  data.js.velocities(Eigen::VectorXd::Zero(mb.numBodies()));
  const std::vector<Eigen::Vector3d> zero(size_t(mb.numBodies()), Eigen::Vector3d::Zero());
  data.js.dynamics(Eigen::Vector3d::Zero(), zero, zero);
  // (the bodies are the dofs in dof order when every dof has its body, as a URDF tree gives)
  Eigen::MatrixXd& m = data.mass_matrix;
  m.setZero(mb.numDofs(), mb.numDofs());
  for (int a = 0; a < mb.numBodies(); ++a)
    for (int b = 0; b < mb.numBodies(); ++b) m(mb.bodies[size_t(a)].dof, mb.bodies[size_t(b)].dof) = data.js.M(a, b);
  return m;
}

const Eigen::VectorXd& BiasForces(const Multibody& mb, MultibodyData& data, const Eigen::VectorXd& q,
                           const Eigen::VectorXd& qd, const Eigen::Vector3d& gravity) {
  ForwardKinematics(mb, data, q);
  data.qd = qd;
  Eigen::VectorXd qd_forest;
  ToForest(mb, qd, &qd_forest);
  data.js.velocities(qd_forest);
  const std::vector<Eigen::Vector3d> zero(size_t(mb.numBodies()), Eigen::Vector3d::Zero());
  data.js.dynamics(gravity, zero, zero);
  Eigen::VectorXd& out = data.bias;
  out.setZero(mb.numDofs());
  for (int k = 0; k < mb.numBodies(); ++k) out[mb.bodies[size_t(k)].dof] = -data.js.f[k];  // f = Q - C qd - g, Q = 0
  return out;
}

ServoGains DefaultServoGains(const Multibody& mb, const Eigen::VectorXd& q, const GainRule& rule) {
  const int n = mb.numDofs(), m = mb.numBodies();
  if (q.size() != n || !q.allFinite())
    throw std::invalid_argument("DefaultServoGains: robot '" + mb.model.name + "': q must hold " + std::to_string(n) +
                                " finite values");
  if (!(rule.timestep > 0.0) || !std::isfinite(rule.timestep) || !(rule.kp_per_effort >= 0.0) ||
      !(rule.default_kp >= 0.0))
    throw std::invalid_argument("DefaultServoGains: robot '" + mb.model.name +
                                "': the timestep must be positive and the gain factors >= 0");
  MultibodyData data(mb);
  ForwardKinematics(mb, data, q);
  // a body's inertia about a world axis through `anchor` (a slider: its mass)
  auto axisInertia = [&](int k, const Eigen::Vector3d& axis, const Eigen::Vector3d& anchor, bool hinge) {
    const MassProps& p = mb.bodies[size_t(k)].mass;
    if (!hinge) return p.mass;
    const Eigen::Matrix3d& r = data.js.rot[size_t(k)];
    const Eigen::Vector3d rel = data.js.com[size_t(k)] - anchor;
    const Eigen::Vector3d perp = rel - rel.dot(axis) * axis;
    return axis.dot(r * p.inertia * r.transpose() * axis) + p.mass * perp.squaredNorm();
  };
  ServoGains g;
  g.kp = g.kd = g.teach_damping = g.limit_kp = g.limit_kd = Eigen::VectorXd::Zero(n);
  const double dt = rule.timestep;
  const JointSpaceDynamics& f = data.js;
  for (int k = 0; k < m; ++k) {
    const Multibody::Body& b = mb.bodies[size_t(k)];
    const Joint& j = mb.model.joints[size_t(mb.model.links[size_t(b.link)].parent_joint)];
    const Eigen::Vector3d& axis = f.axis[size_t(k)];
    const Eigen::Vector3d& anchor = f.anchor[size_t(k)];
    const double i_child = std::max(axisInertia(k, axis, anchor, b.revolute), 1e-9);
    double i_sub = 0.0;
    for (int s = k; s < m; ++s) {
      const std::vector<int>& chain = f.chain(s);
      if (std::find(chain.begin(), chain.end(), k) != chain.end()) i_sub += axisInertia(s, axis, anchor, b.revolute);
    }
    i_sub = std::max(i_sub, i_child);
    const double kp_cap = 0.2 * i_child / (dt * dt), kd_cap = 0.5 * i_child / dt;
    const double kp = std::min(j.effort > 0.0 ? j.effort * rule.kp_per_effort : rule.default_kp, kp_cap);
    const double kd = std::min(2.0 * std::sqrt(kp * i_sub), kd_cap);
    const double damping = std::max(0.0, j.damping);
    g.kp[b.dof] = rule.kp.size() == n ? rule.kp[b.dof] : kp;
    g.kd[b.dof] = rule.kd.size() == n ? rule.kd[b.dof] : kd;
    g.teach_damping[b.dof] = std::max(damping, std::min(2.0 * i_sub / std::max(rule.teach_settle_time, dt), kd_cap));
    g.limit_kp[b.dof] = kp_cap;
    g.limit_kd[b.dof] = kd_cap;
  }
  if (!g.kp.allFinite() || !g.kd.allFinite() || (g.kp.array() < 0.0).any() || (g.kd.array() < 0.0).any())
    throw std::invalid_argument("DefaultServoGains: robot '" + mb.model.name +
                                "': the servo gains must be finite and >= 0");
  return g;
}

}  // namespace tb
