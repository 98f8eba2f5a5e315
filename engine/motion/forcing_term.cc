#include "engine/motion/forcing_term.h"

#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>

#include "engine/core/error.h"

namespace tb {

const char* forcingModeName(ForcingMode mode) {
  return mode == ForcingMode::kGaussian ? "gaussian" : "ros";
}

ForcingMode ParseForcingMode(const std::string& text, const std::string& source,
                             const std::string& place) {
  if (text == "gaussian") return ForcingMode::kGaussian;
  if (text == "ros" || text == "ros_linear") return ForcingMode::kRosLinear;
  ThrowUserError(source, place, "expected gaussian or ros, got '" + text + "'");
}

GaussianBases MakeGaussianBases(int count, double width_scale, double alpha) {
  if (count < 1) throw std::invalid_argument("MakeGaussianBases: count must be >= 1");
  GaussianBases b;
  b.centers.resize(count);
  b.widths.resize(count);
  if (count == 1) {
    // one normalised basis is the constant 1 whatever its width: f = w * s.
    b.centers[0] = 1.0;
    b.widths[0] = 1.0;
    return b;
  }
  for (int i = 0; i < count; ++i) b.centers[i] = std::exp(-alpha * i / (count - 1.0));
  for (int i = 0; i < count; ++i) {
    const double d = (i + 1 < count) ? b.centers[i] - b.centers[i + 1]
                                     : b.centers[i - 1] - b.centers[i];
    const double w = width_scale * d;
    b.widths[i] = 4.0 * std::log(2.0) / (w * w);
  }
  return b;
}

ForcingTerm ForcingTerm::Gaussian(const GaussianBases& bases, const Eigen::MatrixXd& weights) {
  if (bases.centers.size() != bases.widths.size() || weights.cols() != bases.centers.size()) {
    throw std::invalid_argument("ForcingTerm::Gaussian: sizes of centres, widths, weights differ");
  }
  ForcingTerm f;
  f.mode_ = ForcingMode::kGaussian;
  f.dims_ = static_cast<int>(weights.rows());
  f.centers_ = bases.centers;
  f.widths_ = bases.widths;
  f.weights_ = weights;
  return f;
}

ForcingTerm ForcingTerm::RosLinear(const Eigen::VectorXd& domain, const Eigen::MatrixXd& targets) {
  if (domain.size() != targets.rows()) {
    throw std::invalid_argument("ForcingTerm::RosLinear: domain and targets sizes differ");
  }
  ForcingTerm f;
  f.mode_ = ForcingMode::kRosLinear;
  f.dims_ = static_cast<int>(targets.cols());
  f.ros_domain_ = domain;
  f.ros_targets_ = targets;
  return f;
}

void ForcingTerm::evaluate(double phase, double progress, Eigen::Ref<Eigen::VectorXd> out) const {
  out.setZero();
  if (mode_ == ForcingMode::kGaussian) {
    double sum = 0.0;
    const Eigen::Index nb = centers_.size();
    for (Eigen::Index i = 0; i < nb; ++i) {
      const double d = phase - centers_[i];
      const double psi = std::exp(-widths_[i] * d * d);
      sum += psi;
      out.noalias() += psi * weights_.col(i);
    }
    // far from every centre all psi underflow; f is then ~0 anyway (s -> 0).
    if (sum > 1e-300) out *= phase / sum;
    else out.setZero();
    return;
  }
  // ROS LinearApprox::evalAt and generatePlan's "log_s >= 1 -> 0".
  const Eigen::Index n = ros_domain_.size();
  if (n == 0 || progress <= 0.0 || progress >= 1.0) return;
  const double x = progress;
  if (x < ros_domain_[0]) {
    // interpolate from (0, 0) to the first stored pair.
    out = ros_targets_.row(0).transpose() * (x / ros_domain_[0]);
  } else if (x > ros_domain_[n - 1]) {
    // interpolate from the last pair to (1, 0). (ROS indexes one past its
    // array here; it is unreachable when the demo's last t / tau is 1.)
    const double span = 1.0 - ros_domain_[n - 1];
    out = ros_targets_.row(n - 1).transpose() * ((1.0 - x) / span);
  } else {
    // first index with domain >= x (ROS's linear scan; we bisect).
    Eigen::Index lo = 0;
    Eigen::Index hi = n - 1;
    while (hi - lo > 1) {
      const Eigen::Index mid = (lo + hi) / 2;
      if (ros_domain_[mid] < x) lo = mid;
      else hi = mid;
    }
    if (ros_domain_[lo] >= x) hi = lo;  // x equals the first entry
    if (hi == lo) {
      out = ros_targets_.row(hi).transpose();
    } else {
      const double a = (x - ros_domain_[lo]) / (ros_domain_[hi] - ros_domain_[lo]);
      out = ros_targets_.row(lo).transpose() +
            a * (ros_targets_.row(hi) - ros_targets_.row(lo)).transpose();
    }
  }
  out *= phase;
}

void ForcingTerm::basisActivations(double phase, Eigen::Ref<Eigen::VectorXd> out) const {
  for (Eigen::Index i = 0; i < centers_.size(); ++i) {
    const double d = phase - centers_[i];
    out[i] = std::exp(-widths_[i] * d * d);
  }
}

ForcingTerm FitGaussianForcing(const GaussianBases& bases, const Eigen::VectorXd& phases,
                               const Eigen::MatrixXd& targets, double regularization) {
  const Eigen::Index n = phases.size();
  const Eigen::Index nb = bases.centers.size();
  Eigen::MatrixXd phi(n, nb);
  for (Eigen::Index k = 0; k < n; ++k) {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < nb; ++i) {
      const double d = phases[k] - bases.centers[i];
      phi(k, i) = std::exp(-bases.widths[i] * d * d);
      sum += phi(k, i);
    }
    if (sum > 1e-300) phi.row(k) *= phases[k] / sum;
    else phi.row(k).setZero();
  }
  Eigen::MatrixXd a = phi.transpose() * phi;
  const double scale = a.trace() / static_cast<double>(nb);
  const double lambda = regularization * (scale > 0.0 ? scale : 1.0);
  a.diagonal().array() += lambda;
  Eigen::MatrixXd w = a.ldlt().solve(phi.transpose() * targets);  // bases x dims
  return ForcingTerm::Gaussian(bases, w.transpose());
}

}  // namespace tb
