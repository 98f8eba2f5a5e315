// Kinematics on a loaded RobotModel: forward kinematics of every link, the
// geometric Jacobian of a point on a link, and an allocation-free
// damped-least-squares IK solver (used every control step by DMP execution
// and by IK dragging while the simulation is paused).
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/model/robot_model.h"

namespace tb {

// Pose of every link (indexed like model.links) in the URDF root frame for
// joint values `q` (size numDofs; rad or m). Resizes `link_poses` only when
// its size differs, so a reused vector means no allocation.
void forwardKinematics(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                       std::vector<Eigen::Isometry3d>& link_poses);

// Geometric Jacobian (6 x numDofs) of the point `point_in_link` (m, link frame)
// fixed on link `link`, in the root frame: rows 0-2 map qdot to the point's
// linear velocity, rows 3-5 to the link's angular velocity. `link_poses` must
// come from forwardKinematics at the same q. Columns of joints that do not
// move the link are zero. Does not allocate.
void pointJacobian(const RobotModel& model, const std::vector<Eigen::Isometry3d>& link_poses,
                   int link, const Eigen::Vector3d& point_in_link, Eigen::Ref<Eigen::MatrixXd> jacobian);

// Joint limits as vectors over dofs (continuous joints: -inf / +inf).
Eigen::VectorXd lowerLimits(const RobotModel& model);
Eigen::VectorXd upperLimits(const RobotModel& model);

// Clamps q into the joint limits in place.
void clampToLimits(const RobotModel& model, Eigen::Ref<Eigen::VectorXd> q);

// What IK should reach: a point fixed on a link (e.g. the tool tip, or where
// the mouse grabbed) at `position`, and for full-pose targets the link's
// orientation `orientation` (both in the root frame).
struct IkTarget {
  int link = -1;
  Eigen::Vector3d point_in_link = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d position = Eigen::Vector3d::Zero();       // m
  Eigen::Matrix3d orientation = Eigen::Matrix3d::Identity();
  bool position_only = false;
};

struct IkOptions {
  // Damping lambda of the least-squares step (m, or rad for rotation): the
  // starting and smallest value; it grows while steps fail to reduce the error.
  double damping = 0.01;
  int max_iterations = 100;
  double position_tolerance = 1e-3;                    // m
  double orientation_tolerance = 0.5 * 3.14159265358979323846 / 180.0;  // rad (0.5 deg)
  // Largest change of any joint in one iteration (rad or m), for smooth steps.
  double max_step = 0.3;
  // Per-dof weights (empty = all 1): a larger weight lets that joint move
  // more; 0 freezes it (it keeps the seed value, restarts included).
  Eigen::VectorXd joint_weights;
  // Rest-pose bias: each iteration adds rest_gain * (q_rest - q) projected
  // into the task's null space, so redundancy drifts toward q_rest without
  // disturbing the target. Empty q_rest or rest_gain 0 = off. rest_gain in [0, 1].
  Eigen::VectorXd q_rest;
  double rest_gain = 0.0;
  // When the seed does not converge, retry from this many pseudo-random
  // in-limit poses (a fixed sequence, so runs are repeatable) and keep the
  // best. Off by default: a restart can jump to another arm configuration,
  // which suits one-off goals, not tracking or dragging.
  int random_restarts = 0;
};

struct IkResult {
  bool success = false;          // within both tolerances
  int iterations = 0;            // Jacobian evaluations used
  double position_error = 0.0;   // m, at the returned q
  double orientation_error = 0.0;  // rad, at the returned q (0 for position-only)
};

// Damped-least-squares IK with joint weights, limits (clamped every
// iteration; joints at a limit that push outward are frozen for that step)
// and a null-space rest-pose bias. All buffers are sized in the constructor:
// solve() does not allocate. The model must outlive the solver.
class IkSolver {
 public:
  explicit IkSolver(const RobotModel& model, IkOptions options = IkOptions());

  // Moves `q` (size numDofs: the seed in, the solution out) toward `target`.
  // The returned q is always within limits, and is the best q found.
  IkResult solve(const IkTarget& target, Eigen::Ref<Eigen::VectorXd> q);

  const IkOptions& options() const { return options_; }
  // Replaces the options (sizes of joint_weights / q_rest must be 0 or numDofs).
  void setOptions(const IkOptions& options);
  // Link poses at the q returned by the last solve().
  const std::vector<Eigen::Isometry3d>& linkPoses() const { return poses_; }

 private:
  using TaskMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

  // One damped-least-squares descent from q (in/out); *err2 = final squared error.
  IkResult descend(const IkTarget& target, Eigen::Ref<Eigen::VectorXd> q, double* err2);
  // Task error (3 or 6 rows: position m, then rotation vector rad) of the
  // target at `poses`; returns its squared norm.
  double taskError(const IkTarget& target, const std::vector<Eigen::Isometry3d>& poses,
                   TaskVector& error, double* pos_err, double* rot_err) const;

  const RobotModel* model_;
  IkOptions options_;
  Eigen::VectorXd lower_, upper_, weights_, active_weights_;
  Eigen::VectorXd q_try_, dq_, rest_dq_, q_best_, q_start_, q_conv_, on_chain_;
  uint64_t rng_state_ = 0x9E3779B97F4A7C15ull;
  Eigen::MatrixXd jacobian_;   // 6 x n
  Eigen::MatrixXd jw_;         // rows x n: J * W
  TaskMatrix a_;
  TaskVector error_, error_try_, y_, jr_;
  Eigen::LDLT<TaskMatrix> ldlt_;
  std::vector<Eigen::Isometry3d> poses_, poses_try_;
};

}  // namespace tb
