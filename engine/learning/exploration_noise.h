// Exploration noise for deterministic-policy learners (DDPG): independent Gaussian
// noise per step, or an Ornstein-Uhlenbeck process (Uhlenbeck & Ornstein 1930, as
// Lillicrap et al. 2016 use) whose samples are correlated in time:
//   x <- x + theta (0 - x) dt + sigma sqrt(dt) N(0, 1).
// Values are in the units the caller scales them to (DdpgAgent: half the action
// range). Seeded by the caller's generator, so runs repeat exactly.
#pragma once

#include <random>

#include <Eigen/Core>

namespace tb {

enum class NoiseKind { kGaussian, kOrnsteinUhlenbeck };

struct NoiseOptions {
  NoiseKind kind = NoiseKind::kGaussian;
  double sigma = 0.1;   // std of a Gaussian sample; OU's diffusion
  double theta = 0.15;  // OU's pull back to 0 (1 / steps)
  double dt = 1.0;      // OU's step
};

class ExplorationNoise {
 public:
  ExplorationNoise(const NoiseOptions& options, int dims);

  // The next sample (dims values).
  const Eigen::VectorXd& sample(std::mt19937_64& rng);
  // Back to x = 0 (start of an episode); a no-op for Gaussian noise.
  void reset();

  const NoiseOptions& options() const { return options_; }

 private:
  NoiseOptions options_;
  Eigen::VectorXd x_;
};

}  // namespace tb
