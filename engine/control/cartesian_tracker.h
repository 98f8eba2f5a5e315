// Follows a moving Cartesian target (a link's pose in the world) with damped
// least-squares IK, seeded every control step with the last solution so the
// joints move continuously, and gives the PD servo the joint velocity
// (q - q_prev) / period as feed-forward. Shared by every workflow that moves a
// tool along a path (the bed-bathing wipe, scripted poses).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/model/kinematics.h"
#include "engine/model/robot_model.h"

namespace tb {

class CartesianTracker {
 public:
  // `model` (outlives the tracker), the tracked link, the robot's base pose in
  // the world, the IK options, and the start configuration.
  CartesianTracker(const RobotModel& model, int link, const Eigen::Isometry3d& base_pose, const IkOptions& options,
                   const Eigen::VectorXd& q_start);

  // Solves for the link at `position` (m, world) with `orientation` (world),
  // seeded with the last solution; `period_s` (> 0) is the control period for
  // the velocity feed-forward. Returns the IK result; q() and qd() hold the
  // command. No allocation.
  IkResult track(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation, double period_s);
  // Sets the command directly (a joint-space move) so the next track() is
  // seeded from it; qd is its velocity.
  void setCommand(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qd);

  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& qd() const { return qd_; }
  const Eigen::VectorXd& qPrevious() const { return q_prev_; }
  double lastPositionError() const { return last_error_; }  // m
  void setOptions(const IkOptions& options) { ik_.setOptions(options); }
  const IkOptions& options() const { return ik_.options(); }

 private:
  IkSolver ik_;
  IkTarget target_;
  Eigen::Isometry3d base_inv_;
  Eigen::VectorXd q_, q_prev_, qd_;
  double last_error_ = 0;
};

}  // namespace tb
