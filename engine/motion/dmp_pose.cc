#include "engine/motion/dmp_pose.h"

#include <stdexcept>

#include "engine/core/error.h"

namespace tb {

const char* orientationModeName(OrientationMode mode) {
  return mode == OrientationMode::kQuaternion ? "quaternion" : "components";
}

OrientationMode ParseOrientationMode(const std::string& text, const std::string& source,
                                     const std::string& place) {
  if (text == "quaternion") return OrientationMode::kQuaternion;
  if (text == "components") return OrientationMode::kComponents;
  ThrowUserError(source, place, "expected quaternion or components, got '" + text + "'");
}

PoseDmp::PoseDmp(Dmp position, QuaternionDmp orientation)
    : mode_(OrientationMode::kQuaternion), position_(std::move(position)),
      orientation_(std::move(orientation)) {
  if (position_.dims() != 3) throw std::invalid_argument("PoseDmp: position DMP must be 3-D");
}

PoseDmp::PoseDmp(Dmp position, Dmp components)
    : mode_(OrientationMode::kComponents), position_(std::move(position)),
      components_(std::move(components)) {
  if (position_.dims() != 3 || components_.dims() != 4) {
    throw std::invalid_argument("PoseDmp: need a 3-D position and a 4-D component DMP");
  }
}

Eigen::VectorXd PoseDmp::start() const {
  Eigen::VectorXd v(7);
  v.head<3>() = position_.start();
  if (mode_ == OrientationMode::kQuaternion) {
    const Eigen::Quaterniond& q = orientation_.start();
    v.tail<4>() << q.w(), q.x(), q.y(), q.z();
  } else {
    v.tail<4>() = components_.start();
  }
  return v;
}

Eigen::VectorXd PoseDmp::goal() const {
  Eigen::VectorXd v(7);
  v.head<3>() = position_.goal();
  if (mode_ == OrientationMode::kQuaternion) {
    const Eigen::Quaterniond& q = orientation_.goal();
    v.tail<4>() << q.w(), q.x(), q.y(), q.z();
  } else {
    v.tail<4>() = components_.goal();
  }
  return v;
}

PoseDmp PoseDmp::withDefaults(const Eigen::VectorXd& start, const Eigen::VectorXd& goal, double tau) const {
  if (start.size() != 7 || goal.size() != 7 || !(tau > 0))
    throw std::invalid_argument("PoseDmp::withDefaults: need 7-D start and goal and tau > 0");
  Dmp position(position_.gains(), start.head<3>(), goal.head<3>(), tau, position_.forcing());
  if (mode_ == OrientationMode::kComponents)
    return PoseDmp(std::move(position), Dmp(components_.gains(), start.tail<4>(), goal.tail<4>(), tau,
                                            components_.forcing()));
  const Eigen::Quaterniond qs(start[3], start[4], start[5], start[6]), qg(goal[3], goal[4], goal[5], goal[6]);
  return PoseDmp(std::move(position),
                 QuaternionDmp(orientation_.gains(), qs.normalized(), qg.normalized(), tau, orientation_.forcing()));
}

PoseDmpState PoseDmp::makeState() const {
  PoseDmpState s;
  reset(s);
  return s;
}

void PoseDmp::reset(PoseDmpState& state) const { reset(state, start(), goal(), tau()); }

void PoseDmp::reset(PoseDmpState& state, const Eigen::Ref<const Eigen::VectorXd>& start,
                    const Eigen::Ref<const Eigen::VectorXd>& goal, double tau) const {
  if (start.size() != 7 || goal.size() != 7) {
    throw std::invalid_argument("PoseDmp::reset: start and goal must be 7-vectors");
  }
  position_.reset(state.position, start.head<3>(), goal.head<3>(), tau);
  Eigen::Vector4d qs = start.tail<4>();
  Eigen::Vector4d qg = goal.tail<4>();
  if (!(qs.norm() > 0.0) || !(qg.norm() > 0.0)) {
    throw std::invalid_argument("PoseDmp::reset: zero quaternion");
  }
  qs.normalize();
  qg.normalize();
  if (mode_ == OrientationMode::kQuaternion) {
    orientation_.reset(state.orientation, Eigen::Quaterniond(qs[0], qs[1], qs[2], qs[3]),
                       Eigen::Quaterniond(qg[0], qg[1], qg[2], qg[3]), tau);
  } else {
    // same rotation, but the component-wise path would go the long way round.
    if (qs.dot(qg) < 0.0) qg = -qg;
    components_.reset(state.components, qs, qg, tau);
  }
  state.canonical = state.position.canonical;
  updateOutput(state);
}

void PoseDmp::updateOutput(PoseDmpState& state) const {
  state.p = state.position.y;
  if (mode_ == OrientationMode::kQuaternion) {
    state.q = state.orientation.y;
  } else {
    const Eigen::VectorXd& c = state.components.y;
    state.q = Eigen::Quaterniond(c[0], c[1], c[2], c[3]);
    const double n = state.q.norm();
    if (n > 1e-12) state.q.coeffs() /= n;
    else state.q = Eigen::Quaterniond::Identity();
  }
}

void PoseDmp::stepImpl(PoseDmpState& state, double dt, const PoseCoupling* coupling) const {
  const CanonicalState& c = state.canonical;
  position_.integrateTransform(state.position, c, dt,
                               coupling ? coupling->acceleration.data() : nullptr,
                               coupling ? coupling->position_offset.data() : nullptr);
  if (mode_ == OrientationMode::kQuaternion) {
    orientation_.integrateTransform(state.orientation, c, dt, coupling);
  } else {
    components_.integrateTransform(state.components, c, dt, nullptr, nullptr);
  }
  const double rate =
      coupling ? phaseRateScale(coupling->tracking_error, coupling->slowdown_gain) : 1.0;
  advanceCanonical(state.canonical, dt, position_.gains().alpha, rate);
  state.position.canonical = state.canonical;
  state.orientation.canonical = state.canonical;
  state.components.canonical = state.canonical;
  updateOutput(state);
  if (mode_ == OrientationMode::kComponents && coupling != nullptr &&
      !coupling->rotation_offset.isZero(0.0)) {
    state.q = quaternionExp(0.5 * coupling->rotation_offset) * state.q;
  }
}

void PoseDmp::step(PoseDmpState& state, double dt) const { stepImpl(state, dt, nullptr); }

void PoseDmp::step(PoseDmpState& state, double dt, const PoseCoupling& coupling) const {
  stepImpl(state, dt, &coupling);
}

void PoseDmp::rollout(PoseDmpState& state, double dt, Eigen::Ref<Eigen::MatrixXd> poses) const {
  for (Eigen::Index k = 0; k < poses.rows(); ++k) {
    if (k > 0) step(state, dt);
    poses(k, 0) = state.p.x();
    poses(k, 1) = state.p.y();
    poses(k, 2) = state.p.z();
    poses(k, 3) = state.q.w();
    poses(k, 4) = state.q.x();
    poses(k, 5) = state.q.y();
    poses(k, 6) = state.q.z();
  }
}

Trajectory PoseDmp::rollout(const DmpRolloutOptions& options) const {
  const double tau_run = options.tau > 0.0 ? options.tau : tau();
  const double duration = options.duration > 0.0 ? options.duration : tau_run;
  if (!(options.dt > 0.0)) throw std::invalid_argument("PoseDmp::rollout: dt must be > 0");
  PoseDmpState state;
  reset(state, options.start.size() > 0 ? options.start : start(),
        options.goal.size() > 0 ? options.goal : goal(), tau_run);
  const Eigen::Index n = rolloutSampleCount(duration, options.dt);
  Trajectory out;
  out.times = Eigen::VectorXd::LinSpaced(n, 0.0, options.dt * static_cast<double>(n - 1));
  out.positions.resize(n, 7);
  rollout(state, options.dt, out.positions);
  return out;
}

PoseDmp LearnPoseDmp(const Trajectory& demo, const DmpLearnOptions& options,
                     OrientationMode orientation) {
  validateTrajectory(demo, options.source, 2);
  if (demo.dims() != 7) {
    ThrowUserError(options.source, "", "a pose demonstration needs 7 columns "
                                       "(x, y, z, qw, qx, qy, qz), got " +
                                           std::to_string(demo.dims()));
  }
  Trajectory pos{demo.times, demo.positions.leftCols<3>()};
  Trajectory rot{demo.times, MakeQuaternionsContinuous(demo.positions.rightCols<4>(),
                                                       options.source)};
  Dmp p = LearnDmp(pos, options);
  if (orientation == OrientationMode::kQuaternion) {
    return PoseDmp(std::move(p), LearnQuaternionDmp(rot, options));
  }
  return PoseDmp(std::move(p), LearnDmp(rot, options));
}

}  // namespace tb
