#include "engine/physics/servoed_arm.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "engine/model/kinematics.h"
#include "engine/physics/mass_props.h"

namespace tb {

ServoedArm::ServoedArm(const RobotModel& model, const Eigen::Isometry3d& base, const Eigen::VectorXd& q0,
                       const Gains& gains) {
  const int n_links = int(model.links.size()), n = model.numDofs();
  if (q0.size() != n || !q0.allFinite())
    throw std::invalid_argument("ServoedArm: robot '" + model.name + "': q0 must hold " + std::to_string(n) +
                                " finite values");
  if (!(gains.gain_timestep > 0) || !std::isfinite(gains.gain_timestep) || !(gains.kp_per_effort >= 0) ||
      !(gains.default_kp >= 0) || !(gains.min_body_mass > 0))
    throw std::invalid_argument("ServoedArm: robot '" + model.name +
                                "': the gain timestep and minimum body mass must be positive");

  // link groups and their masses as World makes them for a dynamic arm
  const std::vector<int> group_root = FixedJointGroups(model);
  std::vector<Eigen::Isometry3d> poses;
  forwardKinematics(model, q0, poses);
  for (Eigen::Isometry3d& p : poses) p = base * p;
  std::vector<int> body_of_group(static_cast<size_t>(n_links), -1);
  std::vector<JointSpaceDynamics::Body> bodies;
  std::vector<MassProps> mass_of;  // per body, its root link's frame
  std::vector<Eigen::Isometry3d> offsets(static_cast<size_t>(n_links), Eigen::Isometry3d::Identity());
  for (int root = 0; root < n_links; ++root) {
    if (group_root[size_t(root)] != root) continue;
    const int pj = model.links[size_t(root)].parent_joint;
    if (pj < 0) continue;  // the fixed base
    const Eigen::Isometry3d root_inv = poses[size_t(root)].inverse();
    for (int l = 0; l < n_links; ++l)
      if (group_root[size_t(l)] == root) offsets[size_t(l)] = root_inv * poses[size_t(l)];
    const MassProps mass = GroupMass(model, group_root, root, offsets, gains.min_body_mass);
    const Joint& j = model.joints[size_t(pj)];
    JointSpaceDynamics::Body b;
    b.parent = body_of_group[size_t(group_root[size_t(j.parent_link)])];
    b.revolute = j.type != JointType::kPrismatic;
    b.mass = mass.mass;
    b.inertia = mass.inertia;
    body_of_group[size_t(root)] = int(bodies.size());
    bodies.push_back(b);
    mass_of.push_back(mass);
    body_link_.push_back(root);
    body_com_.push_back(mass.com);
    body_dof_.push_back(j.dof);
  }
  forest_ = JointSpaceDynamics(std::move(bodies));
  body_of_link_.assign(size_t(n_links), -1);
  for (int l = 0; l < n_links; ++l) body_of_link_[size_t(l)] = body_of_group[size_t(group_root[size_t(l)])];

  // World::addRobot's default gains at q0
  const int m = forest_.size();
  auto axisInertia = [&](int k, const Eigen::Vector3d& axis, const Eigen::Vector3d& anchor, bool hinge) {
    const MassProps& p = mass_of[size_t(k)];
    if (!hinge) return p.mass;
    const Eigen::Isometry3d& t = poses[size_t(body_link_[size_t(k)])];
    const Eigen::Vector3d rel = t * p.com - anchor;
    const Eigen::Vector3d perp = rel - rel.dot(axis) * axis;
    return axis.dot(t.linear() * p.inertia * t.linear().transpose() * axis) + p.mass * perp.squaredNorm();
  };
  kp_ = kd_ = damping_ = Eigen::VectorXd::Zero(n);
  const double dt = gains.gain_timestep;
  for (int k = 0; k < m; ++k) {
    const int child = body_link_[size_t(k)];
    const Joint& j = model.joints[size_t(model.links[size_t(child)].parent_joint)];
    const bool hinge = j.type != JointType::kPrismatic;
    const Eigen::Isometry3d& t = poses[size_t(child)];
    const Eigen::Vector3d axis = t.linear() * j.axis.normalized(), anchor = t.translation();
    const double i_child = std::max(axisInertia(k, axis, anchor, hinge), 1e-9);
    double i_sub = 0.0;
    for (int s = k; s < m; ++s) {
      const std::vector<int>& chain = forest_.chain(s);
      if (std::find(chain.begin(), chain.end(), k) != chain.end()) i_sub += axisInertia(s, axis, anchor, hinge);
    }
    i_sub = std::max(i_sub, i_child);
    const double kp_cap = 0.2 * i_child / (dt * dt), kd_cap = 0.5 * i_child / dt;
    const double kp = std::min(j.effort > 0.0 ? j.effort * gains.kp_per_effort : gains.default_kp, kp_cap);
    const double kd = std::min(2.0 * std::sqrt(kp * i_sub), kd_cap);
    kp_[j.dof] = gains.kp.size() == n ? gains.kp[j.dof] : kp;
    kd_[j.dof] = gains.kd.size() == n ? gains.kd[j.dof] : kd;
    damping_[j.dof] = std::max(0.0, j.damping);
  }
  if (!kp_.allFinite() || !kd_.allFinite() || (kp_.array() < 0.0).any() || (kd_.array() < 0.0).any())
    throw std::invalid_argument("ServoedArm: robot '" + model.name + "': the servo gains must be finite and >= 0");
}

}  // namespace tb
