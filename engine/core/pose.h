// Small helpers over Eigen rigid transforms used across the engine.
#pragma once

#include <Eigen/Geometry>

namespace tb {

// Rotation from URDF roll-pitch-yaw (fixed axes x, then y, then z).
inline Eigen::Matrix3d RotationFromRpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

inline Eigen::Isometry3d MakePose(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = RotationFromRpy(rpy.x(), rpy.y(), rpy.z());
  t.translation() = xyz;
  return t;
}

}  // namespace tb
