// Synthetic demonstrations shared by the DMP tests.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/motion/trajectory.h"

namespace tb::testing_util {

// Minimum-jerk blend 10u^3 - 15u^4 + 6u^5, u in [0, 1].
inline double minJerk(double u) { return u * u * u * (10.0 + u * (-15.0 + 6.0 * u)); }
// Smooth bump sin(pi u)^4: zero value, velocity and acceleration at both ends.
inline double bump(double u) { return std::pow(std::sin(M_PI * u), 4); }

// 2-D demo over `duration` s sampled every `dt` s: dim 0 goes 0.1 -> 0.6 with
// a bump of 0.15, dim 1 goes 0.5 -> 0.2 with a dip of 0.1.
inline Trajectory MinJerkBumpDemo(double duration = 1.0, double dt = 0.001) {
  const int n = static_cast<int>(std::lround(duration / dt)) + 1;
  Trajectory d;
  d.times.resize(n);
  d.positions.resize(n, 2);
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    const double u = t / duration;
    d.times[k] = t;
    d.positions(k, 0) = 0.1 + 0.5 * minJerk(u) + 0.15 * bump(u);
    d.positions(k, 1) = 0.5 - 0.3 * minJerk(u) - 0.1 * bump(2.0 * u > 1.0 ? 1.0 : 2.0 * u);
  }
  return d;
}

// Demo rotation: about a tilted axis by 1.2 rad (min-jerk) plus a 0.3 rad bump
// about x, starting at q0. Rows are (qw, qx, qy, qz).
inline Eigen::Quaterniond DemoRotation(double u) {
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(0.4, Eigen::Vector3d(0, 0, 1)));
  const Eigen::Vector3d axis = Eigen::Vector3d(0.2, 1.0, 0.3).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * bump(u), Eigen::Vector3d::UnitX())) *
         Eigen::Quaterniond(Eigen::AngleAxisd(1.2 * minJerk(u), axis)) * q0;
}

inline Trajectory QuaternionDemo(double duration = 1.0, double dt = 0.001) {
  const int n = static_cast<int>(std::lround(duration / dt)) + 1;
  Trajectory d;
  d.times.resize(n);
  d.positions.resize(n, 4);
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    const Eigen::Quaterniond q = DemoRotation(t / duration);
    d.times[k] = t;
    d.positions.row(k) << q.w(), q.x(), q.y(), q.z();
  }
  return d;
}

// Angle (rad) between two rotations.
inline double angleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

}  // namespace tb::testing_util
