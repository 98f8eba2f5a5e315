// Rigid multibody dynamics in joint coordinates, for World's fixed-base
// robots (WorldOptions::joint_space): a forest of bodies, each moving on one
// revolute or prismatic joint relative to its parent body or to the fixed
// world. The joints have no constraint rows: the mass matrix M(q) (7 x 7 for
// the bed-bathing arm) replaces the 5 rows per hinge of maximal coordinates,
// and only contacts, joint stops and friction motors go to the LCP.
//
// One step mirrors ODE's dWorldStep (semi-implicit Euler, LCP on forces):
//   (J M^-1 J^T + CFM/h) lambda = c/h - J (qd/h + M^-1 f),  lo <= lambda <= hi,
//   qd+ = qd + h M^-1 (f + J^T lambda),  q+ = q + h qd+,
// with f = Q - C(q, qd) the applied generalised force minus the Coriolis,
// centrifugal and gyroscopic terms. Pure Eigen: World (world.cc) feeds it the
// configuration and reads the result; no ODE type appears here.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/physics/lcp.h"

namespace tb {

class JointSpaceDynamics {
 public:
  struct Body {
    int parent = -1;        // index of the parent body (before this one), -1: the fixed world
    bool revolute = true;   // else prismatic
    double mass = 0.0;      // kg
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // kg m^2 about the com, body axes
  };

  // (Eigen's LLT leaves its info unset until a compute(); moving an unset one is UB)
  JointSpaceDynamics() { llt_.compute(Eigen::MatrixXd::Identity(1, 1)); }
  // Body i moves on dof i. Throws std::invalid_argument if a parent does not
  // come before its child.
  explicit JointSpaceDynamics(std::vector<Body> bodies);

  int size() const { return int(bodies_.size()); }
  const Body& body(int i) const { return bodies_[size_t(i)]; }
  // dofs from the root down to body i's own (its last entry is i)
  const std::vector<int>& chain(int i) const { return chain_[size_t(i)]; }

  // ---- configuration (world frame), filled by the caller -------------------
  std::vector<Eigen::Vector3d> com;     // body centre of mass
  std::vector<Eigen::Matrix3d> rot;     // body axes
  std::vector<Eigen::Vector3d> axis;    // unit joint axis of body i's dof
  std::vector<Eigen::Vector3d> anchor;  // a point on a revolute axis (unused for prismatic)

  // ---- computed ------------------------------------------------------------
  std::vector<Eigen::Vector3d> w, v;    // angular and com velocity (velocities())
  Eigen::MatrixXd M;                    // joint-space mass matrix (dynamics())
  Eigen::VectorXd f;                    // Q - C(q, qd) (dynamics())

  // Body velocities from the joint rates, at the configuration above.
  void velocities(const Eigen::VectorXd& qd);
  // M and f at the configuration and the velocities above. force/torque:
  // the applied force (at the com) and torque per body, world frame; gravity
  // acts on every body on top of them.
  void dynamics(const Eigen::Vector3d& gravity, const std::vector<Eigen::Vector3d>& force,
                const std::vector<Eigen::Vector3d>& torque);
  // Adds sign * (u . velocity of world point p as fixed on body b) per unit
  // joint rate into row[0..size()) (the contact Jacobian row of direction u).
  void addPointRow(int b, const Eigen::Vector3d& p, const Eigen::Vector3d& u, double sign, double* row) const;
  // Velocity of a world point p as fixed on body b (after velocities()).
  Eigen::Vector3d pointVelocity(int b, const Eigen::Vector3d& p) const { return v[size_t(b)] + w[size_t(b)].cross(p - com[size_t(b)]); }

  // ---- one step ------------------------------------------------------------
  // The constraint rows of the step: row r is J.row(r) qd+ = c[r] (velocity,
  // the stop or contact correction included) with lo[r] <= lambda[r] <=
  // hi[r]; findex[r] >= 0 makes the bounds +-hi[r] * lambda[findex[r]]
  // (friction, ODE's dContactApprox1). cfm per row as in ODE (scaled by 1/h
  // in the solve). addRow() appends a zeroed row and returns its index, or -1
  // past the capacity reserveRows() set (nothing is allocated while stepping).
  // `key` names the row across steps (the same contact point or stop keeps its
  // key): the solve starts from the multiplier the row had in the last solve
  // (a warm start); 0 starts it at 0.
  void reserveRows(int capacity);
  int rowCapacity() const { return capacity_; }
  void clearRows() { rows_ = 0; }
  int addRow(double c, double lo, double hi, double cfm, int findex = -1, uint64_t key = 0);
  int rows() const { return rows_; }
  double* rowData(int r) { return &J_(r, 0); }  // size() entries, row-major pitch J_.cols()
  const Eigen::VectorXd& lambda() const { return lambda_; }  // after solve()

  void setLcpOptions(const LcpOptions& o) { lcp_options_ = o; }
  const LcpOptions& lcpOptions() const { return lcp_options_; }

  // Factors M, solves the LCP of the rows (LcpSolver, lcp.h) and advances qd
  // in place: qd+ = qd + h M^-1 (f + J^T lambda). False when M is not
  // positive definite.
  bool solve(double h, Eigen::VectorXd* qd);
  // The last solve's LCP outcome (converged, sweeps, its projected residual).
  const LcpResult& lastLcp() const { return lcp_result_; }
  double lastResidual() const { return lcp_result_.residual; }
  int lastSweeps() const { return lcp_result_.sweeps; }

 private:
  std::vector<Body> bodies_;
  std::vector<std::vector<int>> chain_;
  std::vector<Eigen::Vector3d> alpha_, acc_;  // bias accelerations (qdd = 0)
  std::vector<Eigen::Matrix3d> inertia_w_;    // world-axes inertia per body
  std::vector<Eigen::Vector3d> jv_, jw_, ijw_;  // one body's Jacobian columns (dynamics())
  Eigen::LLT<Eigen::MatrixXd> llt_;
  // rows (reserveRows; never resized while stepping)
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> J_;  // capacity x size()
  Eigen::MatrixXd MinvJt_;  // size() x capacity: M^-1 J^T
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> A_;  // capacity x capacity
  Eigen::VectorXd c_, lo_, hi_, cfm_, rhs_, lambda_, minv_f_;
  std::vector<int> findex_;
  std::vector<uint64_t> key_;
  std::vector<std::pair<uint64_t, double>> warm_;  // the last solve's (key, lambda), sorted by key
  int capacity_ = 0;
  int rows_ = 0;
  LcpSolver lcp_;
  LcpOptions lcp_options_;
  LcpResult lcp_result_;
  void solveM(double* x) const;
};

}  // namespace tb
