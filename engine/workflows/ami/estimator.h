// Estimating Taghavi et al.'s shape and speed factors {alpha, w'}: the adapted motion
// F_m(i) = a0 + alpha [sum_k a_k cos(k w' i) + b_k sin(k w' i)] (eq. (2)) that
// best imitates a person's sequence phi(i), i = 0..n-1, under the paper's
// reward R = -sum_i |phi(i) - F_m(i)| (eqs. (3)-(4)). FactorEstimator is the
// interface the adapt step calls, so the fast estimator here and DDPG
// (engine/learning, registered by name) are interchangeable.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "engine/motion/fourier.h"

namespace tb {

// Extremes of the bracket g(theta) = sum_k a_k cos(k theta) + b_k sin(k theta)
// of eq. (2) over one cycle and of its slope |dg/dtheta| (sampled at 4096
// phases): F_m spans a0 + alpha [g_min, g_max] and its peak speed is
// alpha w' slope_max / dt.
struct ShapeExtremes {
  double g_min = 0.0, g_max = 0.0, slope_max = 0.0;
};
ShapeExtremes FindShapeExtremes(const FourierSeries& series);

// The robot's safe range for the factors, and optionally its joint limits:
// alpha is further bounded so F_m stays within [position_lower,
// position_upper] and its peak speed (alpha w' max|dg/dtheta| / dt) within
// velocity_limit_rad_s.
struct SafeRange {
  double alpha_min = 0.2, alpha_max = 2.0;
  double w_min = 0.02, w_max = 0.5;  // rad/sample
  double position_lower = -std::numeric_limits<double>::infinity();
  double position_upper = std::numeric_limits<double>::infinity();
  double velocity_limit_rad_s = std::numeric_limits<double>::infinity();
  double sample_period_s = 0.022;

  // Throws UserError naming `source` and the field when empty or not finite.
  void validate(const std::string& source) const;
  // The alpha interval allowed at speed factor w for a series of mean a0 and
  // shape `e` (empty, lo > hi, when even alpha_min breaks a limit).
  void alphaBounds(double a0, const ShapeExtremes& e, double w, double& lo, double& hi) const;
};

// Why alpha `wanted` cannot be played at speed factor w on `range` (a robot
// joint's limits): "" when it can, else one line naming the limit that holds
// alpha below it and the bound, e.g. "at w' 0.300 rad/sample the joint's
// 3.00 rad/s velocity limit allows alpha <= 0.458 (peak speed alpha w'
// max|g'| / 22 ms); 0.950 cannot be played". `joint` names the joint.
std::string ExplainAlphaBound(const FourierSeries& series, const SafeRange& range, double w, double wanted,
                              const std::string& joint);

struct FactorEstimate {
  double alpha = 1.0, w = 0.0;
  double episodic_reward = 0.0;  // -sum_i |phi(i) - F_m(i; alpha, w)| (rad)
  std::string method;            // "fast", "ddpg", ...
  // Per-episode training curves (DDPG: reward, alpha_ave, w_ave); empty for fast.
  std::vector<double> curve_reward, curve_alpha, curve_w;
};

// What an estimator may need beyond the data (DDPG's training length and seed).
struct EstimatorSettings {
  int episodes = 3000;  // Taghavi et al., n.d., Figs. 3 and 6 train 3000 episodes
  unsigned seed = 1;
  // Called after each training episode (done, of episodes) by estimators that
  // train (DDPG); may throw to stop the training (the exception propagates).
  std::function<void(int done, int episodes)> on_episode;
};

class FactorEstimator {
 public:
  virtual ~FactorEstimator() = default;
  virtual std::string name() const = 0;
  // `person` is one joint's sequence at the default's sample rate.
  virtual FactorEstimate estimate(const FourierSeries& default_series, const Eigen::Ref<const Eigen::VectorXd>& person,
                                  const SafeRange& range) = 0;
};

// sum_i |phi(i) - F_m(i; alpha, w)|.
double AbsImitationLoss(const FourierSeries& series, const Eigen::Ref<const Eigen::VectorXd>& person, double alpha,
                        double w);

// The alpha minimising sum_i |r_i - alpha g_i| within [lo, hi]: the weighted
// median of r_i / g_i with weights |g_i| (exact: the loss is convex and
// piecewise linear in alpha, so clamping its minimiser to the interval is
// the constrained minimiser). Uses and reorders the scratch arrays.
double WeightedMedianAlpha(const double* r, const double* g, int n, double lo, double hi,
                           std::vector<std::pair<double, double>>& scratch);

// No training: for each w' the best alpha is exact (WeightedMedianAlpha), so
// only a 1-D search over w' remains: a grid over [w_min, w_max] with a step
// of pi / (4 n) (the fundamental's phase at the last sample moves by at most
// pi/4 between grid points), then golden-section refinement within one grid
// step of the three best local minima. Buffers are reused between calls.
class FastEstimator : public FactorEstimator {
 public:
  std::string name() const override { return "fast"; }
  FactorEstimate estimate(const FourierSeries& default_series, const Eigen::Ref<const Eigen::VectorXd>& person,
                          const SafeRange& range) override;
  int evaluations() const { return evaluations_; }  // loss evaluations in the last estimate

 private:
  double bestLoss(const FourierSeries& s, const Eigen::Ref<const Eigen::VectorXd>& person, const SafeRange& range,
                  const ShapeExtremes& e, double w, double& alpha);
  Eigen::VectorXd g_;
  std::vector<double> r_;
  std::vector<std::pair<double, double>> scratch_;  // (r_i / g_i, |g_i|)
  int evaluations_ = 0;
};

// Estimators by method name: "fast" is built in; others (DDPG) register a
// factory from their own library. Make throws UserError naming --method for an
// unknown or unregistered name ("ddpg needs the learning module").
using FactorEstimatorFactory = std::function<std::unique_ptr<FactorEstimator>(const EstimatorSettings&)>;
void RegisterFactorEstimator(const std::string& method, FactorEstimatorFactory factory);
std::unique_ptr<FactorEstimator> MakeFactorEstimator(const std::string& method,
                                                     const EstimatorSettings& settings = {});

}  // namespace tb
