#include "engine/physics/joint_space.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace tb {

JointSpaceDynamics::JointSpaceDynamics(std::vector<Body> bodies) : bodies_(std::move(bodies)) {
  const int n = size();
  chain_.resize(size_t(n));
  for (int i = 0; i < n; ++i) {
    const int p = bodies_[size_t(i)].parent;
    if (p >= i) throw std::invalid_argument("JointSpaceDynamics: body " + std::to_string(i) + " comes before its parent");
    if (p >= 0) chain_[size_t(i)] = chain_[size_t(p)];
    chain_[size_t(i)].push_back(i);
  }
  com.assign(size_t(n), Eigen::Vector3d::Zero());
  rot.assign(size_t(n), Eigen::Matrix3d::Identity());
  axis.assign(size_t(n), Eigen::Vector3d::UnitZ());
  anchor.assign(size_t(n), Eigen::Vector3d::Zero());
  w.assign(size_t(n), Eigen::Vector3d::Zero());
  v.assign(size_t(n), Eigen::Vector3d::Zero());
  alpha_.assign(size_t(n), Eigen::Vector3d::Zero());
  acc_.assign(size_t(n), Eigen::Vector3d::Zero());
  inertia_w_.assign(size_t(n), Eigen::Matrix3d::Zero());
  jv_.assign(size_t(n), Eigen::Vector3d::Zero());
  jw_.assign(size_t(n), Eigen::Vector3d::Zero());
  ijw_.assign(size_t(n), Eigen::Vector3d::Zero());
  M = Eigen::MatrixXd::Zero(n, n);
  f = Eigen::VectorXd::Zero(n);
  llt_.compute(Eigen::MatrixXd::Identity(n, n));  // sized, and its info set (a copy reads it)
  minv_f_ = Eigen::VectorXd::Zero(n);
}

void JointSpaceDynamics::reserveRows(int m) {
  const int n = size();
  if (m <= capacity_) return;
  capacity_ = m;
  J_.conservativeResize(m, n);
  MinvJt_.resize(n, m);
  A_.resize(m, m);
  for (Eigen::VectorXd* x : {&c_, &lo_, &hi_, &cfm_, &rhs_, &lambda_}) x->conservativeResize(m);
  findex_.resize(size_t(m));
  key_.resize(size_t(m));
  warm_.reserve(size_t(m));
  lcp_.reserve(m);
}

void JointSpaceDynamics::velocities(const Eigen::VectorXd& qd) {
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  for (int i = 0; i < size(); ++i) {
    const size_t s = size_t(i);
    const int p = bodies_[s].parent;
    const Eigen::Vector3d& wp = p >= 0 ? w[size_t(p)] : zero;
    const Eigen::Vector3d& vp = p >= 0 ? v[size_t(p)] : zero;
    const Eigen::Vector3d& ap = p >= 0 ? alpha_[size_t(p)] : zero;
    const Eigen::Vector3d& accp = p >= 0 ? acc_[size_t(p)] : zero;
    const Eigen::Vector3d u = axis[s] * qd[i];  // joint rate along the axis
    if (bodies_[s].revolute) {
      // the anchor is a point of both bodies; the com turns about it
      const Eigen::Vector3d rp = p >= 0 ? Eigen::Vector3d(anchor[s] - com[size_t(p)]) : zero;
      const Eigen::Vector3d rc = com[s] - anchor[s];
      w[s] = wp + u;
      v[s] = vp + wp.cross(rp) + w[s].cross(rc);
      alpha_[s] = ap + wp.cross(u);
      acc_[s] = accp + ap.cross(rp) + wp.cross(wp.cross(rp)) + alpha_[s].cross(rc) + w[s].cross(w[s].cross(rc));
    } else {
      const Eigen::Vector3d r = p >= 0 ? Eigen::Vector3d(com[s] - com[size_t(p)]) : zero;
      w[s] = wp;
      v[s] = vp + wp.cross(r) + u;
      alpha_[s] = ap;
      acc_[s] = accp + ap.cross(r) + wp.cross(wp.cross(r)) + 2.0 * wp.cross(u);
    }
  }
}

void JointSpaceDynamics::dynamics(const Eigen::Vector3d& gravity, const std::vector<Eigen::Vector3d>& force,
                                  const std::vector<Eigen::Vector3d>& torque) {
  M.setZero();
  f.setZero();
  for (int i = 0; i < size(); ++i) {
    const size_t s = size_t(i);
    const Body& b = bodies_[s];
    Eigen::Matrix3d& iw = inertia_w_[s];
    iw.noalias() = rot[s] * b.inertia * rot[s].transpose();
    // the residual wrench at the com: applied + gravity - (what the
    // velocity-product accelerations and the gyroscopic term take)
    const Eigen::Vector3d fi = force[s] + b.mass * (gravity - acc_[s]);
    const Eigen::Vector3d ti = torque[s] - iw * alpha_[s] - w[s].cross(iw * w[s]);
    // body i's Jacobian columns (linear at the com, angular) for its chain
    const std::vector<int>& ch = chain_[s];
    for (size_t a = 0; a < ch.size(); ++a) {
      const size_t d = size_t(ch[a]);
      const bool rd = bodies_[d].revolute;
      jv_[a] = rd ? Eigen::Vector3d(axis[d].cross(com[s] - anchor[d])) : axis[d];
      jw_[a] = rd ? axis[d] : Eigen::Vector3d::Zero();
      ijw_[a].noalias() = iw * jw_[a];
      f[ch[a]] += jv_[a].dot(fi) + jw_[a].dot(ti);
    }
    for (size_t a = 0; a < ch.size(); ++a)
      for (size_t e = 0; e <= a; ++e) M(ch[a], ch[e]) += b.mass * jv_[a].dot(jv_[e]) + ijw_[a].dot(jw_[e]);
  }
  for (int d = 0; d < size(); ++d)
    for (int e = 0; e < d; ++e) M(e, d) = M(d, e);
}

void JointSpaceDynamics::addPointRow(int b, const Eigen::Vector3d& p, const Eigen::Vector3d& u, double sign,
                                     double* row) const {
  for (int d : chain_[size_t(b)]) {
    const size_t s = size_t(d);
    row[d] += sign * (bodies_[s].revolute ? axis[s].cross(p - anchor[s]).dot(u) : axis[s].dot(u));
  }
}

int JointSpaceDynamics::addRow(double c, double lo, double hi, double cfm, int findex, uint64_t key) {
  if (rows_ >= capacity_) return -1;
  const int r = rows_++;
  J_.row(r).setZero();
  c_[r] = c;
  lo_[r] = lo;
  hi_[r] = hi;
  cfm_[r] = cfm;
  findex_[size_t(r)] = findex;
  key_[size_t(r)] = key;
  return r;
}

// x <- M^-1 x with the factor L L^T of M: two substitutions written out
// (for the 7 x 7 of an arm, Eigen's general triangular solvers cost more
// in set-up than in arithmetic).
void JointSpaceDynamics::solveM(double* x) const {
  const Eigen::MatrixXd& l = llt_.matrixLLT();  // lower triangle: L
  const int n = size();
  for (int i = 0; i < n; ++i) {
    double s = x[i];
    for (int k = 0; k < i; ++k) s -= l(i, k) * x[k];
    x[i] = s / l(i, i);
  }
  for (int i = n - 1; i >= 0; --i) {
    double s = x[i];
    for (int k = i + 1; k < n; ++k) s -= l(k, i) * x[k];
    x[i] = s / l(i, i);
  }
}

bool JointSpaceDynamics::solve(double h, Eigen::VectorXd* qd) {
  const int n = size(), m = rows_;
  llt_.compute(M);
  if (llt_.info() != Eigen::Success) return false;
  minv_f_ = f;
  solveM(minv_f_.data());
  lcp_result_ = LcpResult();
  if (m > 0) {
    for (int r = 0; r < m; ++r) {
      MinvJt_.col(r) = J_.row(r).transpose();
      solveM(MinvJt_.col(r).data());
    }
    const double inv_h = 1.0 / h;
    for (int r = 0; r < m; ++r) {
      for (int s = 0; s <= r; ++s) A_(r, s) = A_(s, r) = J_.row(r).dot(MinvJt_.col(s));
      A_(r, r) += cfm_[r] * inv_h;
      double jv = 0.0;
      for (int d = 0; d < n; ++d) jv += J_(r, d) * ((*qd)[d] * inv_h + minv_f_[d]);
      rhs_[r] = c_[r] * inv_h - jv;
      // the warm start: the multiplier this row's key had in the last solve
      lambda_[r] = 0.0;
      const uint64_t key = key_[size_t(r)];
      if (key == 0 || !lcp_options_.warm_start) continue;
      const auto it = std::lower_bound(warm_.begin(), warm_.end(), std::make_pair(key, -std::numeric_limits<double>::infinity()));
      if (it != warm_.end() && it->first == key) lambda_[r] = it->second;
    }
    lcp_result_ = lcp_.solve(m, A_.data(), int(A_.cols()), rhs_.data(), lo_.data(), hi_.data(), findex_.data(),
                             lambda_.data(), lcp_options_);
    for (int r = 0; r < m; ++r) minv_f_.noalias() += MinvJt_.col(r) * lambda_[r];
  }
  warm_.clear();
  for (int r = 0; r < m; ++r)
    if (key_[size_t(r)] != 0) warm_.emplace_back(key_[size_t(r)], lambda_[r]);
  std::sort(warm_.begin(), warm_.end());  // (in place: the rows come nearly sorted)
  *qd += h * minv_f_;
  return true;
}

}  // namespace tb
