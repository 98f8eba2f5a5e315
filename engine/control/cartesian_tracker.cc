#include "engine/control/cartesian_tracker.h"

namespace tb {

CartesianTracker::CartesianTracker(const RobotModel& model, int link, const Eigen::Isometry3d& base_pose,
                                   const IkOptions& options, const Eigen::VectorXd& q_start)
    : ik_(model, options), base_inv_(base_pose.inverse()), q_(q_start), q_prev_(q_start),
      qd_(Eigen::VectorXd::Zero(q_start.size())) {
  target_.link = link;
}

IkResult CartesianTracker::track(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation,
                                 double period_s) {
  target_.position = base_inv_ * position;
  target_.orientation = base_inv_.linear() * orientation.toRotationMatrix();
  q_prev_ = q_;
  const IkResult r = ik_.solve(target_, q_);  // seeded with the last solution: joint continuity
  last_error_ = r.position_error;
  qd_ = (q_ - q_prev_) / period_s;
  return r;
}

void CartesianTracker::setCommand(const Eigen::Ref<const Eigen::VectorXd>& q,
                                  const Eigen::Ref<const Eigen::VectorXd>& qd) {
  q_prev_ = q_;
  q_ = q;
  qd_ = qd;
}

}  // namespace tb
