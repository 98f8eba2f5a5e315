// A minimum-jerk move in joint space from one configuration to another over a
// fixed duration, with its velocity for the servo's feed-forward. Used for
// approach moves and scripted poses by every workflow.
#pragma once

#include <Eigen/Core>

namespace tb {

class JointMove {
 public:
  JointMove() = default;
  // duration_s > 0; from and to of the same size.
  JointMove(Eigen::VectorXd from, Eigen::VectorXd to, double duration_s);

  // Position and velocity at t seconds since the start (held at the ends).
  // q and qd must have the move's size; no allocation.
  void evaluate(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd) const;
  bool done(double t) const { return t / duration_ >= 1.0; }  // as evaluate() clamps
  double duration() const { return duration_; }
  const Eigen::VectorXd& to() const { return to_; }

 private:
  Eigen::VectorXd from_, to_;
  double duration_ = 1.0;
};

}  // namespace tb
