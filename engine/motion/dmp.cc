#include "engine/motion/dmp.h"

#include <cmath>
#include <stdexcept>

#include "engine/core/error.h"

namespace tb {

const char* integratorName(DmpIntegrator integrator) {
  return integrator == DmpIntegrator::kEuler ? "euler" : "semi_implicit";
}

void advanceCanonical(CanonicalState& canonical, double dt, double alpha, double rate_scale) {
  canonical.time += dt;
  canonical.progress += rate_scale * dt / canonical.tau;
  canonical.phase = std::exp(-alpha * canonical.progress);
}

Eigen::Index rolloutSampleCount(double duration, double dt) {
  if (!(dt > 0.0) || !(duration >= 0.0)) return 1;
  // the small slack keeps duration = k * dt from gaining a sample to rounding.
  return static_cast<Eigen::Index>(std::ceil(duration / dt - 1e-9)) + 1;
}

Dmp::Dmp(const DmpGains& gains, const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
         double tau, ForcingTerm forcing)
    : gains_(gains), start_(start), goal_(goal), tau_(tau), forcing_(std::move(forcing)) {
  if (start_.size() != goal_.size() || forcing_.dims() != start_.size()) {
    throw std::invalid_argument("Dmp: start, goal and forcing dimensions differ");
  }
}

DmpState Dmp::makeState() const {
  DmpState s;
  reset(s);
  return s;
}

void Dmp::reset(DmpState& state) const { reset(state, start_, goal_, tau_); }

void Dmp::reset(DmpState& state, const Eigen::Ref<const Eigen::VectorXd>& start,
                const Eigen::Ref<const Eigen::VectorXd>& goal, double tau) const {
  const Eigen::Index n = dims();
  if (start.size() != n || goal.size() != n) {
    throw std::invalid_argument("Dmp::reset: start/goal size does not match the DMP");
  }
  if (!(tau > 0.0)) throw std::invalid_argument("Dmp::reset: tau must be > 0");
  state.canonical = CanonicalState{};
  state.canonical.tau = tau;
  state.start = start;
  state.goal = goal;
  state.x = start;
  state.v.setZero(n);
  state.y = start;
  state.f.setZero(n);
}

void Dmp::integrateTransform(DmpState& state, const CanonicalState& canonical, double dt,
                             const double* acceleration, const double* position_offset) const {
  const double s = canonical.phase;
  const double tau = canonical.tau;
  const double k = gains_.K;
  const double d = gains_.D;
  forcing_.evaluate(s, canonical.progress, state.f);
  const Eigen::Index n = dims();
  for (Eigen::Index i = 0; i < n; ++i) {
    const double g = state.goal[i];
    double rhs = k * (g - state.x[i]) - d * state.v[i] - k * (g - state.start[i]) * s +
                 k * state.f[i];
    if (acceleration != nullptr) rhs += acceleration[i];
    const double dv = rhs / tau;  // dv/dt
    if (gains_.integrator == DmpIntegrator::kEuler) {
      state.x[i] += state.v[i] / tau * dt;
      state.v[i] += dv * dt;
    } else {
      state.v[i] += dv * dt;
      state.x[i] += state.v[i] / tau * dt;
    }
    state.y[i] = state.x[i] + (position_offset != nullptr ? position_offset[i] : 0.0);
  }
}

void Dmp::step(DmpState& state, double dt) const {
  integrateTransform(state, state.canonical, dt, nullptr, nullptr);
  advanceCanonical(state.canonical, dt, gains_.alpha, 1.0);
}

void Dmp::step(DmpState& state, double dt, const Coupling& coupling) const {
  const double* acc = coupling.acceleration.size() == dims() ? coupling.acceleration.data()
                                                             : nullptr;
  const double* off = coupling.position_offset.size() == dims()
                          ? coupling.position_offset.data()
                          : nullptr;
  integrateTransform(state, state.canonical, dt, acc, off);
  advanceCanonical(state.canonical, dt, gains_.alpha,
                   phaseRateScale(coupling.tracking_error, coupling.slowdown_gain));
}

void Dmp::rollout(DmpState& state, double dt, Eigen::Ref<Eigen::MatrixXd> positions) const {
  const Eigen::Index n = positions.rows();
  if (n == 0) return;
  positions.row(0) = state.y.transpose();
  for (Eigen::Index k = 1; k < n; ++k) {
    step(state, dt);
    positions.row(k) = state.y.transpose();
  }
}

Trajectory Dmp::rollout(const DmpRolloutOptions& options) const {
  const double tau = options.tau > 0.0 ? options.tau : tau_;
  const double duration = options.duration > 0.0 ? options.duration : tau;
  if (!(options.dt > 0.0)) throw std::invalid_argument("Dmp::rollout: dt must be > 0");
  DmpState state;
  reset(state, options.start.size() > 0 ? options.start : start_,
        options.goal.size() > 0 ? options.goal : goal_, tau);
  const Eigen::Index n = rolloutSampleCount(duration, options.dt);
  Trajectory out;
  out.times = Eigen::VectorXd::LinSpaced(n, 0.0, options.dt * static_cast<double>(n - 1));
  out.positions.resize(n, dims());
  rollout(state, options.dt, out.positions);
  return out;
}

DmpGains ResolveGains(const DmpLearnOptions& o) {
  if (!(o.K > 0.0) || !std::isfinite(o.K)) {
    ThrowUserError(o.source, "K", "must be a positive number, got " + std::to_string(o.K));
  }
  if (!std::isfinite(o.D)) ThrowUserError(o.source, "D", "must be a finite number");
  if (!(o.alpha > 0.0) || !std::isfinite(o.alpha)) {
    ThrowUserError(o.source, "alpha", "must be a positive number");
  }
  if (o.forcing == ForcingMode::kGaussian) {
    if (o.bases < 1) {
      ThrowUserError(o.source, "bases", "need at least 1 basis function, got " +
                                            std::to_string(o.bases));
    }
    if (!(o.width_scale > 0.0)) ThrowUserError(o.source, "width", "must be > 0");
    if (!(o.regularization >= 0.0)) ThrowUserError(o.source, "regularization", "must be >= 0");
  }
  DmpGains g;
  g.K = o.K;
  g.D = o.D < 0.0 ? 2.0 * std::sqrt(o.K) : o.D;
  g.alpha = o.alpha;
  g.integrator = o.integrator;
  return g;
}

ForcingTerm FitForcingTerm(const DmpLearnOptions& options, double alpha, const Eigen::VectorXd& phase,
                           const Eigen::VectorXd& progress, Eigen::MatrixXd targets) {
  if (options.forcing == ForcingMode::kGaussian)
    return FitGaussianForcing(MakeGaussianBases(options.bases, options.width_scale, alpha), phase, targets,
                              options.regularization);
  // ROS-compatible: the table stores f_target / s, interpolated over normalised time
  for (Eigen::Index k = 0; k < targets.rows(); ++k) targets.row(k) /= phase[k];
  return ForcingTerm::RosLinear(progress, targets);
}

Dmp LearnDmp(const Trajectory& demo, const DmpLearnOptions& options) {
  validateTrajectory(demo, options.source, 2);
  const DmpGains gains = ResolveGains(options);
  const Eigen::Index n = demo.samples();
  const Eigen::Index dims = demo.dims();
  const double t0 = demo.times[0];
  const double tau = demo.times[n - 1] - t0;
  const Eigen::VectorXd times = demo.times.array() - t0;
  const Eigen::VectorXd progress = times / tau;
  const Eigen::VectorXd phase = (-gains.alpha * progress.array()).exp();
  const Eigen::VectorXd x0 = demo.positions.row(0).transpose();
  const Eigen::VectorXd g = demo.positions.row(n - 1).transpose();

  Eigen::MatrixXd vel(n, dims);
  Eigen::MatrixXd acc(n, dims);
  if (options.forcing == ForcingMode::kGaussian) {
    centralDifference(times, demo.positions, vel);
    centralDifference(times, vel, acc);
  } else {
    backwardDifference(times, demo.positions, vel);
    backwardDifference(times, vel, acc);
  }
  // f_target = (tau*dv + D*v)/K - (g - x) + (g - x0) s with v = tau xd, tau*dv = tau^2 xdd
  // (ROS: (tau^2 v_dot + D tau v)/K - (goal - x) + (goal - x_0) phase, the same thing).
  Eigen::MatrixXd targets(n, dims);
  for (Eigen::Index k = 0; k < n; ++k) {
    targets.row(k) = (tau * tau * acc.row(k) + gains.D * tau * vel.row(k)) / gains.K -
                     (g.transpose() - demo.positions.row(k)) +
                     (g - x0).transpose() * phase[k];
  }
  ForcingTerm forcing = FitForcingTerm(options, gains.alpha, phase, progress, std::move(targets));
  return Dmp(gains, x0, g, tau, std::move(forcing));
}

}  // namespace tb
