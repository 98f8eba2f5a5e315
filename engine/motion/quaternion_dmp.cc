#include "engine/motion/quaternion_dmp.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "engine/core/error.h"

namespace tb {

Eigen::Vector3d quaternionLog(const Eigen::Quaterniond& q_in) {
  const double sign = q_in.w() < 0.0 ? -1.0 : 1.0;
  const double w = sign * q_in.w();
  const Eigen::Vector3d v = sign * q_in.vec();
  const double n = v.norm();
  if (n < 1e-12) return v / (w > 0.0 ? w : 1.0);  // log ~ v for tiny angles
  return std::atan2(n, w) / n * v;
}

Eigen::Quaterniond quaternionExp(const Eigen::Vector3d& r) {
  const double n = r.norm();
  const double sinc = n < 1e-8 ? 1.0 - n * n / 6.0 : std::sin(n) / n;
  const Eigen::Vector3d v = sinc * r;
  return Eigen::Quaterniond(std::cos(n), v.x(), v.y(), v.z());
}

Eigen::Vector3d rotationError(const Eigen::Quaterniond& to, const Eigen::Quaterniond& from) {
  return 2.0 * quaternionLog(to * from.conjugate());
}

QuaternionDmp::QuaternionDmp(const DmpGains& gains, const Eigen::Quaterniond& start,
                             const Eigen::Quaterniond& goal, double tau, ForcingTerm forcing)
    : gains_(gains), start_(start.normalized()), goal_(goal.normalized()), tau_(tau),
      forcing_(std::move(forcing)) {
  if (forcing_.dims() != 3) throw std::invalid_argument("QuaternionDmp: forcing must be 3-D");
}

QuaternionDmpState QuaternionDmp::makeState() const {
  QuaternionDmpState s;
  reset(s);
  return s;
}

void QuaternionDmp::reset(QuaternionDmpState& state) const { reset(state, start_, goal_, tau_); }

void QuaternionDmp::reset(QuaternionDmpState& state, const Eigen::Quaterniond& start,
                          const Eigen::Quaterniond& goal, double tau) const {
  if (!(tau > 0.0)) throw std::invalid_argument("QuaternionDmp::reset: tau must be > 0");
  state.canonical = CanonicalState{};
  state.canonical.tau = tau;
  state.start = start.normalized();
  state.goal = goal.normalized();
  state.q = state.start;
  state.y = state.start;
  state.eta.setZero();
  state.f.setZero();
}

void QuaternionDmp::integrateTransform(QuaternionDmpState& state, const CanonicalState& canonical,
                                       double dt, const PoseCoupling* coupling) const {
  const double tau = canonical.tau;
  forcing_.evaluate(canonical.phase, canonical.progress, state.f);
  Eigen::Vector3d rhs = gains_.K * rotationError(state.goal, state.q) - gains_.D * state.eta +
                        gains_.K * state.f;
  if (coupling != nullptr) rhs += coupling->angular_acceleration;
  if (gains_.integrator == DmpIntegrator::kEuler) {
    state.q = quaternionExp(0.5 * dt / tau * state.eta) * state.q;
    state.eta += rhs / tau * dt;
  } else {
    state.eta += rhs / tau * dt;
    state.q = quaternionExp(0.5 * dt / tau * state.eta) * state.q;
  }
  if (coupling != nullptr && !coupling->rotation_offset.isZero(0.0)) {
    state.y = quaternionExp(0.5 * coupling->rotation_offset) * state.q;
  } else {
    state.y = state.q;
  }
}

void QuaternionDmp::step(QuaternionDmpState& state, double dt) const {
  integrateTransform(state, state.canonical, dt, nullptr);
  advanceCanonical(state.canonical, dt, gains_.alpha, 1.0);
}

void QuaternionDmp::step(QuaternionDmpState& state, double dt, const PoseCoupling& coupling) const {
  integrateTransform(state, state.canonical, dt, &coupling);
  advanceCanonical(state.canonical, dt, gains_.alpha,
                   phaseRateScale(coupling.tracking_error, coupling.slowdown_gain));
}

void QuaternionDmp::rollout(QuaternionDmpState& state, double dt,
                            Eigen::Ref<Eigen::MatrixXd> wxyz) const {
  for (Eigen::Index k = 0; k < wxyz.rows(); ++k) {
    if (k > 0) step(state, dt);
    wxyz(k, 0) = state.y.w();
    wxyz(k, 1) = state.y.x();
    wxyz(k, 2) = state.y.y();
    wxyz(k, 3) = state.y.z();
  }
}

Eigen::MatrixXd MakeQuaternionsContinuous(const Eigen::MatrixXd& wxyz, const std::string& source) {
  Eigen::MatrixXd out = wxyz;
  for (Eigen::Index k = 0; k < out.rows(); ++k) {
    const double n = out.row(k).norm();
    if (!(n > 1e-9)) {
      ThrowUserError(source, "sample " + std::to_string(k),
                     "quaternion (qw, qx, qy, qz) has zero norm");
    }
    out.row(k) /= n;
    if (k > 0 && out.row(k).dot(out.row(k - 1)) < 0.0) out.row(k) *= -1.0;
  }
  return out;
}

namespace {

Eigen::Quaterniond rowQuaternion(const Eigen::MatrixXd& wxyz, Eigen::Index k) {
  return Eigen::Quaterniond(wxyz(k, 0), wxyz(k, 1), wxyz(k, 2), wxyz(k, 3));
}

}  // namespace

Eigen::MatrixXd AngularVelocity(const Eigen::VectorXd& times, const Eigen::MatrixXd& wxyz,
                                ForcingMode mode) {
  const Eigen::Index n = wxyz.rows();
  // cumulative rotation vector: its finite differences are the interval rates.
  Eigen::MatrixXd path(n, 3);
  path.row(0).setZero();
  for (Eigen::Index k = 1; k < n; ++k) {
    path.row(k) = path.row(k - 1) +
                  rotationError(rowQuaternion(wxyz, k), rowQuaternion(wxyz, k - 1)).transpose();
  }
  Eigen::MatrixXd omega(n, 3);
  if (mode == ForcingMode::kGaussian) centralDifference(times, path, omega);
  else backwardDifference(times, path, omega);
  return omega;
}

QuaternionDmp LearnQuaternionDmp(const Trajectory& demo, const DmpLearnOptions& options) {
  validateTrajectory(demo, options.source, 2);
  if (demo.dims() != 4) {
    ThrowUserError(options.source, "", "an orientation demonstration needs 4 columns "
                                       "(qw, qx, qy, qz), got " + std::to_string(demo.dims()));
  }
  const DmpGains gains = ResolveGains(options);
  const Eigen::Index n = demo.samples();
  const Eigen::MatrixXd quats = MakeQuaternionsContinuous(demo.positions, options.source);
  const double t0 = demo.times[0];
  const double tau = demo.times[n - 1] - t0;
  const Eigen::VectorXd times = demo.times.array() - t0;
  const Eigen::VectorXd progress = times / tau;
  const Eigen::VectorXd phase = (-gains.alpha * progress.array()).exp();
  const Eigen::MatrixXd omega = AngularVelocity(times, quats, options.forcing);
  Eigen::MatrixXd domega(n, 3);
  if (options.forcing == ForcingMode::kGaussian) centralDifference(times, omega, domega);
  else backwardDifference(times, omega, domega);

  const Eigen::Quaterniond q0 = rowQuaternion(quats, 0);
  const Eigen::Quaterniond g = rowQuaternion(quats, n - 1);
  Eigen::MatrixXd targets(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) {
    targets.row(k) = (tau * tau * domega.row(k) + gains.D * tau * omega.row(k)) / gains.K -
                     rotationError(g, rowQuaternion(quats, k)).transpose();
  }
  ForcingTerm forcing = FitForcingTerm(options, gains.alpha, phase, progress, std::move(targets));
  return QuaternionDmp(gains, q0, g, tau, std::move(forcing));
}

}  // namespace tb
