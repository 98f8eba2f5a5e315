// Rigid-body mass properties and how they combine (World's link groups and
// ArmImpedance's mass matrix share them). Pure Eigen.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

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

}  // namespace tb
