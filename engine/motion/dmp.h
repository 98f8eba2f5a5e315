// Discrete Dynamic Movement Primitives in the Pastor/Hoffmann 2009 form the
// thesis (seed 003 §4.2) uses: N dimensions sharing one phase, learned from one
// demonstration, replayed with a new start, goal and duration tau.
//
//   tau * dv = K (g - x) - D v - K (g - x0) s + K f(s) + c_acc    (v = tau * dx/dt)
//   tau * dx = v
//   tau * ds = -alpha s / (1 + k_err * err^2)                      (phase, 1 -> ~0)
//
// f is a ForcingTerm (Gaussian bases or the ROS-dmp-compatible table). The model
// (Dmp) is immutable; everything that changes during a run lives in DmpState,
// sized once by makeState()/reset() so step() and rollout() never allocate.
#pragma once

#include <cmath>
#include <string>

#include <Eigen/Core>

#include "engine/motion/forcing_term.h"
#include "engine/motion/trajectory.h"

namespace tb {

// alpha = -ln(0.01): the phase reaches 0.01 at t = tau (ROS dmp's choice).
constexpr double kDefaultDmpAlpha = 4.605170185988091368;  // ln(100)

// How step() integrates the transformation system over dt.
enum class DmpIntegrator {
  // x and v both from the state at the start of the step (what ROS dmp's
  // generatePlan does). The default.
  kEuler,
  // v first, then x with the new v (symplectic Euler).
  kSemiImplicitEuler,
};
const char* integratorName(DmpIntegrator integrator);  // "euler" / "semi_implicit"

// Gains shared by all dimensions. D = 2 sqrt(K) is critical damping.
struct DmpGains {
  double K = 100.0;
  double D = 20.0;
  double alpha = kDefaultDmpAlpha;
  DmpIntegrator integrator = DmpIntegrator::kEuler;
};

// The shared phase. `progress` is normalised time t / tau accumulated as
// dt / (tau * slowdown); the phase is integrated exactly per step as
// s = exp(-alpha * progress), so with no slow-down s(t) = exp(-alpha t / tau)
// like ROS's calcPhase, whatever dt is.
struct CanonicalState {
  double time = 0.0;      // s since reset
  double progress = 0.0;  // t / tau (slowed), 1 at the nominal end
  double phase = 1.0;     // s
  double tau = 1.0;       // s, duration of this run
};

// Phase rate factor 1 / (1 + k_err * err^2) (1 when slowdown_gain is 0).
inline double phaseRateScale(double tracking_error, double slowdown_gain) {
  return 1.0 / (1.0 + slowdown_gain * tracking_error * tracking_error);
}
// Advances the phase by dt with the given rate factor (no allocation).
void advanceCanonical(CanonicalState& canonical, double dt, double alpha, double rate_scale);

// Coupling terms through which compliance, avoid zones and tracking feedback act
// on a running DMP. The caller owns and sizes the vectors once; an empty vector
// means "none".
struct Coupling {
  // Added to the right-hand side of tau*dv (units of K * position); the
  // position acceleration changes by acceleration / tau^2.
  Eigen::VectorXd acceleration;
  // Added to the output position y = x + offset (not fed back into the
  // dynamics, so it does not accumulate; to displace the DMP itself, edit
  // DmpState::x).
  Eigen::VectorXd position_offset;
  // Phase slow-down: tau*ds = -alpha s / (1 + slowdown_gain * tracking_error^2).
  double tracking_error = 0.0;  // position units, e.g. |commanded - actual|
  double slowdown_gain = 0.0;   // 1 / position^2
};

// Everything that changes while a DMP runs.
struct DmpState {
  CanonicalState canonical;
  Eigen::VectorXd start;  // x0 of this run
  Eigen::VectorXd goal;   // g of this run
  Eigen::VectorXd x;      // DMP position
  Eigen::VectorXd v;      // scaled velocity tau * dx/dt
  Eigen::VectorXd y;      // output position x + coupling offset
  Eigen::VectorXd f;      // forcing term at the last step (scratch, for plots)

  // Velocity dx/dt in position units per second.
  Eigen::VectorXd velocity() const { return v / canonical.tau; }
};

// Options for LearnDmp (and the quaternion and pose variants).
// Bounds every reader of DMP settings applies (command line, sessions,
// scripts): beyond them a learn or a rollout only runs out of memory or time.
inline constexpr int kMaxDmpBases = 1000;
inline constexpr double kMaxDmpTau_s = 1e4;
inline constexpr double kMaxRolloutDuration_s = 1e5;

struct DmpLearnOptions {
  double K = 100.0;
  double D = -1.0;  // < 0: 2 sqrt(K), critical damping
  double alpha = kDefaultDmpAlpha;
  ForcingMode forcing = ForcingMode::kGaussian;
  int bases = 4;                  // Gaussian mode only (ROS mode ignores it, as ROS does)
  double width_scale = 1.0;       // see MakeGaussianBases
  double regularization = 1e-6;   // see FitGaussianForcing
  DmpIntegrator integrator = DmpIntegrator::kEuler;
  std::string source = "demonstration";  // names the data in error messages
};

// Rollout parameters; empty vectors / non-positive numbers mean "as learned".
struct DmpRolloutOptions {
  Eigen::VectorXd start;
  Eigen::VectorXd goal;
  double tau = -1.0;       // s
  double dt = 0.001;       // s, integration step and output spacing
  double duration = -1.0;  // s, <= 0: tau
};

// Number of output samples for a rollout of `duration` s at `dt` s, including
// t = 0: ceil(duration / dt) + 1.
Eigen::Index rolloutSampleCount(double duration, double dt);

class Dmp {
 public:
  Dmp() = default;
  // A DMP from its parts (learned, loaded, or hand-made, e.g. zero forcing).
  Dmp(const DmpGains& gains, const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
      double tau, ForcingTerm forcing);

  int dims() const { return static_cast<int>(start_.size()); }
  const DmpGains& gains() const { return gains_; }
  const Eigen::VectorXd& start() const { return start_; }  // demonstration's x0
  const Eigen::VectorXd& goal() const { return goal_; }    // demonstration's g
  double tau() const { return tau_; }                      // demonstration's duration, s
  const ForcingTerm& forcing() const { return forcing_; }

  // A state sized for this DMP, reset to the learned start, goal and tau.
  DmpState makeState() const;
  // Restarts `state` (allocates only if it was sized for another DMP).
  void reset(DmpState& state) const;
  void reset(DmpState& state, const Eigen::Ref<const Eigen::VectorXd>& start,
             const Eigen::Ref<const Eigen::VectorXd>& goal, double tau) const;

  // One step of dt seconds (transformation, then phase). Does not allocate.
  void step(DmpState& state, double dt) const;
  void step(DmpState& state, double dt, const Coupling& coupling) const;

  // The transformation system only, at the given phase (for composite DMPs
  // that share one phase, e.g. PoseDmp). acceleration / position_offset point
  // to dims() values or are null. Does not advance any phase.
  void integrateTransform(DmpState& state, const CanonicalState& canonical, double dt,
                          const double* acceleration, const double* position_offset) const;

  // Writes positions.rows() samples spaced dt apart, the first being the
  // state's current output; leaves the state after the last sample. No
  // allocation. positions must have dims() columns.
  void rollout(DmpState& state, double dt, Eigen::Ref<Eigen::MatrixXd> positions) const;
  // Convenience (allocates the result): reset with the options, then roll out.
  Trajectory rollout(const DmpRolloutOptions& options) const;

 private:
  DmpGains gains_;
  Eigen::VectorXd start_;
  Eigen::VectorXd goal_;
  double tau_ = 1.0;
  ForcingTerm forcing_;
};

// Learns a DMP from one demonstration: tau = t_last - t_first, x0 and g the
// first and last samples, phase s_k = exp(-alpha (t_k - t_0) / tau), and
//   f_target(s) = (tau*dv + D*v)/K - (g - x) + (g - x0) s, with v = tau*dx/dt,
// dx/dt and d2x/dt2 by finite differences of the samples: central differences
// (centralDifference) in Gaussian mode; in ROS mode ROS dmp's backward
// differences with v_0 = a_0 = 0 (backwardDifference), stored as f_target / s.
// Throws UserError naming options.source for bad data or options.
Dmp LearnDmp(const Trajectory& demo, const DmpLearnOptions& options);

// Fits the forcing term chosen in `options` to per-sample f_target values (rows:
// samples, columns: dimensions) at the given phases and
// normalised times; shared by the position and quaternion DMPs.
ForcingTerm FitForcingTerm(const DmpLearnOptions& options, double alpha, const Eigen::VectorXd& phase,
                           const Eigen::VectorXd& progress, Eigen::MatrixXd targets);

// Checks options (K > 0, D >= 0, alpha > 0, bases >= 1, width_scale > 0) and
// resolves D < 0 to 2 sqrt(K). Throws UserError naming options.source.
DmpGains ResolveGains(const DmpLearnOptions& options);

}  // namespace tb
