// The learned nonlinear forcing term f(s) of a DMP, in one of two modes:
// Gaussian basis functions over the phase (the textbook DMP) or the ROS `dmp`
// package's behaviour (a table of the demonstration's forcing targets,
// linearly interpolated over normalised time), which the bed-bathing thesis
// used (RL for Robotic Assisted Tasks, n.d., §4.2; docs/papers.md).
#pragma once

#include <string>

#include <Eigen/Core>

namespace tb {

enum class ForcingMode {
  // f(s) = sum_i w_i psi_i(s) s / sum_i psi_i(s), psi_i = exp(-h_i (s - c_i)^2).
  kGaussian,
  // ROS dmp (sniekum/dmp, learnFromDemo + generatePlan with LinearApprox): the
  // number of bases is ignored; learning stores the pairs
  // (t_k / tau, f_target_k / s_k) for every demonstration sample, and
  // f = s * interp(t / tau), with interp linear between stored pairs and 0 for
  // t / tau <= 0 or >= 1. We evaluate t / tau as the DMP's phase progress
  // (see CanonicalState), which equals ROS's clock time / tau when there is no
  // phase slow-down.
  // Other ROS details we reproduce elsewhere: learning uses backward
  // differences with v_0 = a_0 = 0 (backwardDifference) and
  // f_target = (tau^2 a + D tau v)/K - (g - x) + (g - x0) s, which is the
  // SPEC's (tau*dv + D*v)/K - ... with v = tau * dx/dt; generatePlan's explicit
  // Euler with integrate_iter = 1 is DmpIntegrator::kEuler. Known differences:
  // ROS takes tau = the last demo time (assumes t_0 = 0), we take t_last - t_0;
  // ROS's plan omits the t = 0 sample, ours includes it; with integrate_iter > 1
  // ROS holds the interpolation time over the sub-steps, we have no sub-steps;
  // ROS starts from v = x_dot_0 unscaled by tau, we start at rest; ROS plans
  // past tau until within goal_thresh, we roll out for an explicit duration.
  kRosLinear,
};

// "gaussian" / "ros".
const char* forcingModeName(ForcingMode mode);
// Parses "gaussian" or "ros" (also "ros_linear"); throws UserError
// "SOURCE: PLACE: expected gaussian or ros, got 'x'".
ForcingMode ParseForcingMode(const std::string& text, const std::string& source,
                             const std::string& place);

// Gaussian basis layout. Centres are spaced evenly in normalised time
// (c_i = exp(-alpha * i / (count - 1)), so c_0 = 1 at the start and the last at
// the phase reached at t = tau); widths make neighbouring Gaussians cross at
// half height when width_scale = 1: h_i = 4 ln 2 / (width_scale * d_i)^2, d_i
// the distance to the next centre (the last basis reuses the previous spacing).
// Larger width_scale means wider, more overlapping bases.
struct GaussianBases {
  Eigen::VectorXd centers;  // in phase units (0, 1]
  Eigen::VectorXd widths;   // h_i, 1 / phase^2
};
GaussianBases MakeGaussianBases(int count, double width_scale, double alpha);

// An immutable forcing term over `dims` dimensions.
class ForcingTerm {
 public:
  ForcingTerm() = default;

  // Gaussian mode; weights is dims x bases.
  static ForcingTerm Gaussian(const GaussianBases& bases, const Eigen::MatrixXd& weights);
  // ROS mode: domain[k] = t_k / tau (sorted ascending), targets is samples x dims
  // and holds f_target / s (ROS's stored f_targets).
  static ForcingTerm RosLinear(const Eigen::VectorXd& domain, const Eigen::MatrixXd& targets);

  ForcingMode mode() const { return mode_; }
  int dims() const { return dims_; }
  int basisCount() const { return static_cast<int>(centers_.size()); }
  const Eigen::VectorXd& centers() const { return centers_; }
  const Eigen::VectorXd& widths() const { return widths_; }
  const Eigen::MatrixXd& weights() const { return weights_; }
  const Eigen::VectorXd& rosDomain() const { return ros_domain_; }
  const Eigen::MatrixXd& rosTargets() const { return ros_targets_; }

  // f at phase s and normalised time `progress` (t / tau); out has dims()
  // entries. Does not allocate.
  void evaluate(double phase, double progress, Eigen::Ref<Eigen::VectorXd> out) const;

  // Gaussian activations psi_i(s) (unnormalised), for plots; out has
  // basisCount() entries. No-op in ROS mode.
  void basisActivations(double phase, Eigen::Ref<Eigen::VectorXd> out) const;

 private:
  ForcingMode mode_ = ForcingMode::kGaussian;
  int dims_ = 0;
  Eigen::VectorXd centers_;
  Eigen::VectorXd widths_;
  Eigen::MatrixXd weights_;  // dims x bases
  Eigen::VectorXd ros_domain_;
  Eigen::MatrixXd ros_targets_;  // samples x dims
};

// Regularised least squares for Gaussian weights: minimises
// sum_k |f_target_k - f(s_k)|^2 + lambda |w|^2 per dimension, with
// lambda = regularization * trace(Phi^T Phi) / bases (scale-free).
// phases: samples; targets: samples x dims.
ForcingTerm FitGaussianForcing(const GaussianBases& bases, const Eigen::VectorXd& phases,
                               const Eigen::MatrixXd& targets, double regularization);

}  // namespace tb
