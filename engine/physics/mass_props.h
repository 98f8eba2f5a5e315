// Rigid-body mass properties, how they combine, and a robot's links merged
// into rigid groups by its fixed joints (World's bodies and ServoedArm's
// forest are made alike from them). Pure Eigen.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/model/robot_model.h"

namespace tb {

// Mass, centre of mass and inertia about it (same frame).
struct MassProps {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

// Inertia of `p` about `point` (parallel axis), same axes.
inline Eigen::Matrix3d inertiaAbout(const MassProps& p, const Eigen::Vector3d& point) {
  const Eigen::Vector3d d = p.com - point;
  return p.inertia + p.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
}

inline MassProps combine(const MassProps& a, const MassProps& b) {
  MassProps r;
  r.mass = a.mass + b.mass;
  if (r.mass <= 0.0) return r;
  r.com = (a.mass * a.com + b.mass * b.com) / r.mass;
  r.inertia = inertiaAbout(a, r.com) + inertiaAbout(b, r.com);
  return r;
}

// Mass properties of `p` seen from a frame where p's frame sits at `t`.
inline MassProps transformed(const MassProps& p, const Eigen::Isometry3d& t) {
  MassProps r;
  r.mass = p.mass;
  r.com = t * p.com;
  r.inertia = t.linear() * p.inertia * t.linear().transpose();
  return r;
}

// Per link, the first link (the root) of its rigid group: fixed joints merge a
// link into its parent's group, except `own_group` (-1: none), which starts
// one of its own.
std::vector<int> FixedJointGroups(const RobotModel& model, int own_group = -1);

// The merged mass of the links of `root`'s group in root's frame (offsets[l]:
// link l's frame in it, for every link of the group): `min_mass` at the root's
// origin when the links are massless, and the inertia given a floor of 1e-6
// max(1, mass) when degenerate (ODE rejects point masses and flat inertias).
MassProps GroupMass(const RobotModel& model, const std::vector<int>& group_root, int root,
                    const std::vector<Eigen::Isometry3d>& offsets, double min_mass);

}  // namespace tb
