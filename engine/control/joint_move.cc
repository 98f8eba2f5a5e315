#include "engine/control/joint_move.h"

#include <stdexcept>

#include "engine/control/profiles.h"

namespace tb {

JointMove::JointMove(Eigen::VectorXd from, Eigen::VectorXd to, double duration_s)
    : from_(std::move(from)), to_(std::move(to)), duration_(duration_s) {
  if (from_.size() != to_.size()) throw std::invalid_argument("JointMove: from and to differ in size");
  if (!(duration_ > 0)) throw std::invalid_argument("JointMove: duration must be positive");
}

void JointMove::evaluate(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd) const {
  const double x = t / duration_;
  q = from_ + (to_ - from_) * MinimumJerk(x);
  qd = (to_ - from_) * MinimumJerkRate(x) / duration_;
}

}  // namespace tb
