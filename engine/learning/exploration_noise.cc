#include "engine/learning/exploration_noise.h"

#include <cmath>
#include <stdexcept>

namespace tb {

ExplorationNoise::ExplorationNoise(const NoiseOptions& options, int dims)
    : options_(options), x_(Eigen::VectorXd::Zero(dims)) {
  if (dims < 1) throw std::invalid_argument("ExplorationNoise: dims must be positive");
  if (!(options.sigma >= 0.0) || !(options.theta >= 0.0) || !(options.dt > 0.0))
    throw std::invalid_argument("ExplorationNoise: sigma and theta must be >= 0, dt > 0");
}

const Eigen::VectorXd& ExplorationNoise::sample(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const NoiseOptions& o = options_;
  for (Eigen::Index k = 0; k < x_.size(); ++k) {
    if (o.kind == NoiseKind::kGaussian)
      x_[k] = o.sigma * normal(rng);
    else
      x_[k] += -o.theta * x_[k] * o.dt + o.sigma * std::sqrt(o.dt) * normal(rng);
  }
  return x_;
}

void ExplorationNoise::reset() { x_.setZero(); }

}  // namespace tb
