#include "engine/model/kinematics.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace tb {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

void forwardKinematics(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                       std::vector<Eigen::Isometry3d>& link_poses) {
  assert(q.size() == model.numDofs());
  if (link_poses.size() != model.links.size()) link_poses.resize(model.links.size());
  for (size_t i = 0; i < model.links.size(); ++i) {
    const int ji = model.links[i].parent_joint;
    if (ji < 0) {
      link_poses[i].setIdentity();
      continue;
    }
    const Joint& j = model.joints[ji];
    // links are stored parent-before-child, so the parent pose is known
    Eigen::Isometry3d t = link_poses[j.parent_link] * j.origin;
    if (j.dof >= 0) {
      const double v = q[j.dof];
      if (j.type == JointType::kPrismatic) {
        t.translation() += t.linear() * (j.axis * v);
      } else {
        t.linear() = t.linear() * Eigen::AngleAxisd(v, j.axis).toRotationMatrix();
      }
    }
    link_poses[i] = t;
  }
}

void pointJacobian(const RobotModel& model, const std::vector<Eigen::Isometry3d>& link_poses,
                   int link, const Eigen::Vector3d& point_in_link,
                   Eigen::Ref<Eigen::MatrixXd> jacobian) {
  assert(jacobian.rows() == 6 && jacobian.cols() == model.numDofs());
  assert(link >= 0 && link < static_cast<int>(model.links.size()));
  jacobian.setZero();
  const Eigen::Vector3d p = link_poses[link] * point_in_link;
  for (int l = link; l >= 0 && model.links[l].parent_joint >= 0;) {
    const Joint& j = model.joints[model.links[l].parent_joint];
    if (j.dof >= 0) {
      // the joint frame is the child link frame; the axis is fixed in it
      const Eigen::Isometry3d& f = link_poses[j.child_link];
      const Eigen::Vector3d w = f.linear() * j.axis;
      if (j.type == JointType::kPrismatic) {
        jacobian.col(j.dof).head<3>() = w;
      } else {
        jacobian.col(j.dof).head<3>() = w.cross(p - f.translation());
        jacobian.col(j.dof).tail<3>() = w;
      }
    }
    l = j.parent_link;
  }
}

Eigen::VectorXd lowerLimits(const RobotModel& model) {
  Eigen::VectorXd v(model.numDofs());
  for (int d = 0; d < model.numDofs(); ++d) v[d] = model.dofJoint(d).lower;
  return v;
}

Eigen::VectorXd upperLimits(const RobotModel& model) {
  Eigen::VectorXd v(model.numDofs());
  for (int d = 0; d < model.numDofs(); ++d) v[d] = model.dofJoint(d).upper;
  return v;
}

void clampToLimits(const RobotModel& model, Eigen::Ref<Eigen::VectorXd> q) {
  for (int d = 0; d < model.numDofs(); ++d)
    q[d] = std::min(std::max(q[d], model.dofJoint(d).lower), model.dofJoint(d).upper);
}

IkSolver::IkSolver(const RobotModel& model, IkOptions options) : model_(&model) {
  const int n = model.numDofs();
  lower_ = lowerLimits(model);
  upper_ = upperLimits(model);
  weights_ = Eigen::VectorXd::Ones(n);
  active_weights_.resize(n);
  q_try_.resize(n);
  dq_.resize(n);
  rest_dq_.resize(n);
  q_best_.resize(n);
  q_start_.resize(n);
  q_conv_.resize(n);
  on_chain_.resize(n);
  jacobian_.resize(6, n);
  jw_.resize(6, n);
  poses_.resize(model.links.size());
  poses_try_.resize(model.links.size());
  setOptions(options);
}

void IkSolver::setOptions(const IkOptions& options) {
  const int n = model_->numDofs();
  if (options.joint_weights.size() != 0 && options.joint_weights.size() != n)
    throw std::invalid_argument("IkOptions::joint_weights must be empty or numDofs long");
  if (options.q_rest.size() != 0 && options.q_rest.size() != n)
    throw std::invalid_argument("IkOptions::q_rest must be empty or numDofs long");
  options_ = options;
  if (options_.joint_weights.size() == n) {
    weights_ = options_.joint_weights.cwiseMax(0.0);
  } else {
    weights_.setOnes();
  }
}

double IkSolver::taskError(const IkTarget& target, const std::vector<Eigen::Isometry3d>& poses,
                           TaskVector& error, double* pos_err, double* rot_err) const {
  const Eigen::Isometry3d& pose = poses[target.link];
  const int m = target.position_only ? 3 : 6;
  error.resize(m);
  error.head<3>() = target.position - pose * target.point_in_link;
  *pos_err = error.head<3>().norm();
  *rot_err = 0.0;
  if (!target.position_only) {
    // rotation vector taking the current orientation to the target, root frame
    const Eigen::AngleAxisd aa(target.orientation * pose.linear().transpose());
    error.tail<3>() = aa.axis() * aa.angle();
    *rot_err = std::abs(aa.angle());
  }
  return error.squaredNorm();
}

IkResult IkSolver::solve(const IkTarget& target, Eigen::Ref<Eigen::VectorXd> q) {
  assert(q.size() == model_->numDofs());
  assert(target.link >= 0 && target.link < static_cast<int>(model_->links.size()));
  q = q.cwiseMax(lower_).cwiseMin(upper_);
  double err2 = 0.0;
  IkResult result = descend(target, q, &err2);
  if (result.success || options_.random_restarts <= 0) return result;

  q_best_ = q;
  double best_err2 = err2;
  IkResult best = result;
  int iterations = result.iterations;
  // only the joints that move the target link are re-seeded
  on_chain_.setZero();
  for (int l = target.link; l >= 0 && model_->links[l].parent_joint >= 0;) {
    const Joint& j = model_->joints[model_->links[l].parent_joint];
    if (j.dof >= 0) on_chain_[j.dof] = 1.0;
    l = j.parent_link;
  }
  for (int r = 0; r < options_.random_restarts && !best.success; ++r) {
    for (int d = 0; d < q_start_.size(); ++d) {
      // splitmix64: a fixed, allocation-free sequence of seeds
      uint64_t z = (rng_state_ += 0x9E3779B97F4A7C15ull);
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      z ^= z >> 31;
      const double u = static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
      const double lo = std::isfinite(lower_[d]) ? lower_[d] : -kPi;
      const double hi = std::isfinite(upper_[d]) ? upper_[d] : kPi;
      // joints with weight 0 are frozen: they keep the caller's value
      q_start_[d] = weights_[d] > 0.0 && on_chain_[d] > 0.0 ? lo + u * (hi - lo) : q[d];
    }
    const IkResult attempt = descend(target, q_start_, &err2);
    iterations += attempt.iterations;
    if (attempt.success || err2 < best_err2) {
      best = attempt;
      best_err2 = err2;
      q_best_ = q_start_;
    }
  }
  q = q_best_;
  forwardKinematics(*model_, q, poses_);  // linkPoses() describe the returned q
  best.iterations = iterations;
  return best;
}

IkResult IkSolver::descend(const IkTarget& target, Eigen::Ref<Eigen::VectorXd> q, double* err2_out) {
  const RobotModel& model = *model_;
  const int n = model.numDofs();
  const int m = target.position_only ? 3 : 6;
  const bool rest_on = options_.rest_gain > 0.0 && options_.q_rest.size() == n;

  forwardKinematics(model, q, poses_);
  IkResult result;
  double pos_err = 0.0, rot_err = 0.0;
  double err2 = taskError(target, poses_, error_, &pos_err, &rot_err);
  const auto converged = [&](double pe, double re) {
    return pe <= options_.position_tolerance &&
           (target.position_only || re <= options_.orientation_tolerance);
  };

  double lambda = std::max(options_.damping, 1e-9);
  double rest_scale = 1.0;
  // Once on target, a few more tries let the rest-pose bias act (this is what
  // pulls the redundancy toward q_rest when called every control step). The
  // returned q is always one that met the tolerances, if any did.
  int polish_left = rest_on ? 4 : 0;
  a_.resize(m, m);
  y_.resize(m);
  jr_.resize(m);
  int it = 0;
  bool have_conv = false;  // q_conv_ holds the last on-target q
  double conv_pe = 0.0, conv_re = 0.0, conv_err2 = 0.0;
  for (;;) {
    const bool conv = converged(pos_err, rot_err);
    if (conv && polish_left <= 0) break;
    if (it >= options_.max_iterations) break;
    if (conv) {
      --polish_left;
      q_conv_ = q;
      have_conv = true;
      conv_pe = pos_err;
      conv_re = rot_err;
      conv_err2 = err2;
    }
    ++it;
    pointJacobian(model, poses_, target.link, target.point_in_link, jacobian_);
    active_weights_ = weights_;
    for (int pass = 0; pass < 3; ++pass) {
      // dq = W J^T (J W J^T + lambda^2 I)^-1 e
      jw_.topRows(m).noalias() = jacobian_.topRows(m) * active_weights_.asDiagonal();
      a_.noalias() = jw_.topRows(m) * jacobian_.topRows(m).transpose();
      a_.diagonal().array() += lambda * lambda;
      ldlt_.compute(a_);
      y_ = ldlt_.solve(error_);
      dq_.noalias() = jw_.topRows(m).transpose() * y_;
      if (rest_on) {
        // null-space projection of z = gain (q_rest - q): z - J# J z
        for (int d = 0; d < n; ++d)
          rest_dq_[d] = active_weights_[d] > 0.0
                            ? rest_scale * options_.rest_gain * (options_.q_rest[d] - q[d])
                            : 0.0;
        jr_.noalias() = jacobian_.topRows(m) * rest_dq_;
        y_ = ldlt_.solve(jr_);
        dq_ += rest_dq_;
        dq_.noalias() -= jw_.topRows(m).transpose() * y_;
      }
      // a joint at its limit that the step pushes outward is frozen, and the
      // step recomputed, so the other joints make up for it
      bool changed = false;
      for (int d = 0; d < n; ++d) {
        if (active_weights_[d] <= 0.0) continue;
        if ((q[d] <= lower_[d] && dq_[d] < 0.0) || (q[d] >= upper_[d] && dq_[d] > 0.0)) {
          active_weights_[d] = 0.0;
          changed = true;
        }
      }
      if (!changed) break;
    }
    const double largest = dq_.cwiseAbs().maxCoeff();
    if (largest > options_.max_step) dq_ *= options_.max_step / largest;
    q_try_ = (q + dq_).cwiseMax(lower_).cwiseMin(upper_);

    forwardKinematics(model, q_try_, poses_try_);
    double pe_try = 0.0, re_try = 0.0;
    const double err2_try = taskError(target, poses_try_, error_try_, &pe_try, &re_try);
    // a rest step may leave the tolerance a little (second-order drift of a
    // null-space motion); the following plain steps bring it back
    const bool polish_ok = pe_try <= 20.0 * options_.position_tolerance &&
                           (target.position_only || re_try <= 20.0 * options_.orientation_tolerance);
    if ((!conv && err2_try < err2) || (conv && polish_ok)) {
      q = q_try_;
      std::swap(poses_, poses_try_);
      error_ = error_try_;
      err2 = err2_try;
      pos_err = pe_try;
      rot_err = re_try;
      lambda = std::max(options_.damping, 0.5 * lambda);
      rest_scale = 1.0;
    } else {
      // Levenberg-Marquardt style: a failed step means the linearisation is
      // poor here, so damp harder (and pull less toward rest) and retry
      lambda *= 4.0;
      rest_scale *= 0.5;
      if (lambda > 1e6) break;
    }
  }
  if (have_conv && !converged(pos_err, rot_err)) {
    // the last rest step did not settle in time: return the on-target q
    q = q_conv_;
    forwardKinematics(model, q, poses_);
    pos_err = conv_pe;
    rot_err = conv_re;
    err2 = conv_err2;
    taskError(target, poses_, error_, &pos_err, &rot_err);
  }
  result.success = converged(pos_err, rot_err);
  result.iterations = it;
  result.position_error = pos_err;
  result.orientation_error = rot_err;
  *err2_out = err2;
  return result;
}

}  // namespace tb
