// Orientation DMP on unit quaternions (Ude, Nemec, Petric, Morimoto 2014), so a
// tool's orientation stays a rotation while the DMP runs:
//
//   tau * d(eta) = K * 2 log(g * conj(q)) - D * eta + K f(s) + c_ang
//   q <- exp(dt/2 * eta / tau) * q        (eta / tau = angular velocity, world frame)
//
// It shares the phase, gains and ForcingTerm machinery of Dmp (f is 3-D). As in
// Ude et al. there is no -K(g - x0)s term, so f_target(s) = (tau*d(eta) + D*eta)/K
// - 2 log(g * conj(q)); with Gaussian forcing f(1) must learn -2 log(g * conj(q0)).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/motion/dmp.h"

namespace tb {

// log of a unit quaternion: (theta / 2) * axis, |result| in [0, pi/2] after
// taking the shorter of q and -q (the same rotation).
Eigen::Vector3d quaternionLog(const Eigen::Quaterniond& q);
// exp of a pure quaternion r: (cos|r|, sin|r| r / |r|); a unit quaternion.
Eigen::Quaterniond quaternionExp(const Eigen::Vector3d& r);
// Rotation vector (axis * angle, rad) taking `from` to `to` in the world frame:
// 2 log(to * conj(from)), the shorter way round.
Eigen::Vector3d rotationError(const Eigen::Quaterniond& to, const Eigen::Quaterniond& from);

// Coupling for orientation and pose DMPs (fixed size, no allocation).
struct PoseCoupling {
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();          // position, like Coupling
  Eigen::Vector3d position_offset = Eigen::Vector3d::Zero();       // m, added to output position
  Eigen::Vector3d angular_acceleration = Eigen::Vector3d::Zero();  // added to tau*d(eta), rad
  Eigen::Vector3d rotation_offset = Eigen::Vector3d::Zero();  // rotation vector (rad), output only
  double tracking_error = 0.0;
  double slowdown_gain = 0.0;
};

struct QuaternionDmpState {
  CanonicalState canonical;
  Eigen::Quaterniond start = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond goal = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // DMP orientation
  Eigen::Vector3d eta = Eigen::Vector3d::Zero();          // tau * angular velocity (rad)
  Eigen::Quaterniond y = Eigen::Quaterniond::Identity();  // output: exp(offset/2) * q
  Eigen::Vector3d f = Eigen::Vector3d::Zero();            // forcing at the last step
};

class QuaternionDmp {
 public:
  QuaternionDmp() = default;
  QuaternionDmp(const DmpGains& gains, const Eigen::Quaterniond& start,
                const Eigen::Quaterniond& goal, double tau, ForcingTerm forcing);

  const DmpGains& gains() const { return gains_; }
  const Eigen::Quaterniond& start() const { return start_; }
  const Eigen::Quaterniond& goal() const { return goal_; }
  double tau() const { return tau_; }
  const ForcingTerm& forcing() const { return forcing_; }

  QuaternionDmpState makeState() const;
  void reset(QuaternionDmpState& state) const;
  // start and goal are normalised.
  void reset(QuaternionDmpState& state, const Eigen::Quaterniond& start,
             const Eigen::Quaterniond& goal, double tau) const;

  void step(QuaternionDmpState& state, double dt) const;
  void step(QuaternionDmpState& state, double dt, const PoseCoupling& coupling) const;
  // Orientation part only, at the given phase (for PoseDmp).
  void integrateTransform(QuaternionDmpState& state, const CanonicalState& canonical, double dt,
                          const PoseCoupling* coupling) const;

  // positions.rows() samples of (qw, qx, qy, qz), first the current output. No allocation.
  void rollout(QuaternionDmpState& state, double dt, Eigen::Ref<Eigen::MatrixXd> wxyz) const;

 private:
  DmpGains gains_;
  Eigen::Quaterniond start_ = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond goal_ = Eigen::Quaterniond::Identity();
  double tau_ = 1.0;
  ForcingTerm forcing_;
};

// Normalises each row (qw, qx, qy, qz) of a quaternion demonstration and flips
// signs so consecutive quaternions lie in the same hemisphere (q and -q are
// the same rotation). Throws UserError "SOURCE: sample N: quaternion has zero
// norm" for a (near) zero row.
Eigen::MatrixXd MakeQuaternionsContinuous(const Eigen::MatrixXd& wxyz, const std::string& source);

// Angular velocity (world frame, rad/s) of a quaternion demonstration: the
// interval rotation rates 2 log(q_{k+1} conj(q_k)) / h_k, combined per sample
// as centralDifference (Gaussian) or backwardDifference (ROS) would combine
// position slopes. Returns samples x 3.
Eigen::MatrixXd AngularVelocity(const Eigen::VectorXd& times, const Eigen::MatrixXd& wxyz,
                                ForcingMode mode);

// Learns from a demonstration whose 4 columns are qw, qx, qy, qz (normalised and
// made continuous first). Angular velocity as AngularVelocity(), its derivative
// by the same difference scheme; f_target as in the header comment (ROS mode
// stores f_target / s). Throws UserError naming options.source.
QuaternionDmp LearnQuaternionDmp(const Trajectory& demo, const DmpLearnOptions& options);

}  // namespace tb
