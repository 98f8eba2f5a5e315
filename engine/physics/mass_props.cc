#include "engine/physics/mass_props.h"

#include <algorithm>

#include <Eigen/Eigenvalues>

namespace tb {

std::vector<int> FixedJointGroups(const RobotModel& model, int own_group) {
  const int n_links = int(model.links.size());
  std::vector<int> group_root(static_cast<size_t>(n_links));
  for (int i = 0; i < n_links; ++i) {
    const int pj = model.links[size_t(i)].parent_joint;
    group_root[size_t(i)] = (pj >= 0 && model.joints[size_t(pj)].type == JointType::kFixed && i != own_group)
                                ? group_root[size_t(model.joints[size_t(pj)].parent_link)]
                                : i;
  }
  return group_root;
}

MassProps GroupMass(const RobotModel& model, const std::vector<int>& group_root, int root,
                    const std::vector<Eigen::Isometry3d>& offsets, double min_mass) {
  MassProps mass;
  for (size_t l = 0; l < model.links.size(); ++l) {
    if (group_root[l] != root) continue;
    const Inertial& in = model.links[l].inertial;
    if (in.mass > 0.0) mass = combine(mass, transformed(MassProps{in.mass, in.com, in.inertia}, offsets[l]));
  }
  if (mass.mass <= 0.0) {
    mass.mass = min_mass;
    mass.com.setZero();
  }
  const double floor = 1e-6 * std::max(1.0, mass.mass);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(mass.inertia);
  if (eig.info() != Eigen::Success || eig.eigenvalues().minCoeff() < floor)
    mass.inertia += Eigen::Matrix3d::Identity() * floor;
  return mass;
}

}  // namespace tb
