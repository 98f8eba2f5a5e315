// Taghavi et al.'s DDPG learner of the factors {alpha, w'} (Tables 1-2), through
// engine/learning's DdpgAgent (actor, critic, their targets, the replay
// buffer and the exploration noise; gamma 0.99, tau 0.005).
//
// One episode is as long as the person's recording (n samples). Table 1: the
// first state comes from phi(0); at step t = 0..n-2 the agent picks
// a_t = {alpha_t, w'_t} in the safe range, the phase advances, theta_{t+1} =
// theta_t + w'_t (theta_0 = 0), and the robot's next sample is
// F_m(t+1) = a0 + alpha_t g(theta_{t+1}) (g the bracket of eq. (2)), rewarded
// R_t = -|phi(t+1) - F_m(t+1)| (eq. (3)). The episodic reward is R = sum R_t
// over the n - 1 steps (eq. (4)); alpha_ave and w_ave are the means of the
// n - 1 actions (alpha after the joint-limit clamp).
//   - The phase: with constant factors theta_i = w' i, which is eq. (2)
//     exactly (R then equals -AbsImitationLoss less its i = 0 term); with
//     per-step factors w'_t is the instantaneous speed (as the generated
//     people drift), instead of cos(k w'_t t) jumping by k dw' t when w'
//     changes late in an episode.
//   - The state: the paper names only F_m. Ours is s_t = ((F_m(t) - a0) / A,
//     2 t / n - 1, cos theta_t, sin theta_t, (phi(t+1) - a0) / A), with
//     F_m(0) = phi(0) and A the default's amplitude max |g|: F_m and the
//     normalised sample index as the issue asks, plus the robot's own phase
//     (F_m alone does not say whether the motion rises or falls, so the state
//     would not be Markov) and the person's sample the step is rewarded
//     against (the robot imitates what it observes). Without the last three
//     the learner does not find the person's speed within a few hundred
//     episodes: the reward of constant factors over 171 samples has a single
//     narrow peak in w' (about +-0.01 rad/sample wide) among flat ripples.
//   - Hyperparameters: gamma 0.99 and tau 0.005 (Taghavi et al., n.d.); actor and critic
//     64-64 ReLU, Adam 1e-3 both (Lillicrap et al. give the actor 1e-4: it
//     learns the same, 3x slower), batch 64, Gaussian noise sigma 0.1 of the
//     half ranges, one update per step (Table 1 line 11). The critic learns
//     R_t / A (a scale the learner does not care about); every reported
//     reward is in radians.
// What it converges to: the person's average speed and shape, which are the
// fast estimator's constant-factor answer up to the person's lag and drift
// (tests/engine/workflows/ami/ddpg_estimator_test.cc states the tolerance).
// Seeded and deterministic on one thread: the same inputs and seed give the
// same curves and factors, bit for bit.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "engine/motion/fourier.h"
#include "engine/workflows/ami/estimator.h"
#include "engine/workflows/ami/instructor.h"

namespace tb {

// One episode's figures (Taghavi et al., n.d., Fig. 3: episodic reward, alpha_ave, w_ave).
struct AmiEpisode {
  int episode = 0;       // 1-based
  double reward = 0.0;   // R = sum_i R_i (rad)
  double alpha_ave = 0.0, w_ave = 0.0;
};

// The robot's side of an episode: the phase theta (rad) and the next sample
// F_m(t+1) = a0 + alpha g(theta + w') for per-step factors, alpha clamped to
// the joint's limits at that w'. Allocation-free.
class FactorRollout {
 public:
  FactorRollout(const FourierSeries& series, const SafeRange& range);
  void reset() { theta_ = 0.0; }
  // Advances by one step; returns F_m(t+1) and the alpha actually used.
  double step(double alpha, double w, double* alpha_used = nullptr);
  double theta() const { return theta_; }
  // alpha clamped to the range and the joint limits at speed w.
  double boundAlpha(double alpha, double w) const;
  double amplitude() const { return amplitude_; }  // max |g|

 private:
  const FourierSeries* series_;
  SafeRange range_;
  ShapeExtremes extremes_;
  double amplitude_ = 1.0, theta_ = 0.0;
};

struct DdpgLearnerOptions {
  std::vector<int> hidden = {64, 64};  // actor and critic hidden layers (ReLU)
  double actor_lr = 1e-3, critic_lr = 1e-3;
  int batch_size = 64;
  double noise_sigma = 0.1;  // Gaussian, in half action ranges
  int updates_per_step = 1;  // Table 1 line 11: one update per time step
};

class DdpgFactorLearner {
 public:
  // `person` at the default's sample rate (>= 2 samples). Throws UserError
  // for a bad range, std::invalid_argument for a too-short person.
  DdpgFactorLearner(const FourierSeries& default_series, const Eigen::Ref<const Eigen::VectorXd>& person,
                    const SafeRange& range, const DdpgLearnerOptions& options, std::uint64_t seed);
  ~DdpgFactorLearner();
  DdpgFactorLearner(DdpgFactorLearner&&) noexcept;
  DdpgFactorLearner& operator=(DdpgFactorLearner&&) noexcept;

  // One training episode (explored actions, a DDPG update per step).
  AmiEpisode trainEpisode();
  // The actor's own actions without noise or learning (not counted).
  AmiEpisode greedyEpisode() const;
  int episodes() const;
  // The averaged factors of an episode, clamped to the safe range and the
  // joint's position and speed limits.
  Factors boundedFactors(const AmiEpisode& e) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// FactorEstimator "ddpg": trains settings.episodes episodes and answers the
// averaged factors of the last greedy episode (the actor's actions without
// noise), bounded; episodic_reward is eq. (2)'s with those constant factors,
// as for the fast estimator; curves per training episode.
class DdpgEstimator : public FactorEstimator {
 public:
  explicit DdpgEstimator(const EstimatorSettings& settings, DdpgLearnerOptions options = {});
  std::string name() const override { return "ddpg"; }
  FactorEstimate estimate(const FourierSeries& default_series, const Eigen::Ref<const Eigen::VectorXd>& person,
                          const SafeRange& range) override;

  // Called after every episode (a GUI job copies the curves); may be empty.
  std::function<void(const AmiEpisode&)> on_episode;
  // Stops training early; the answer is then from the episodes run.
  const std::atomic<bool>* cancel = nullptr;

 private:
  EstimatorSettings settings_;
  DdpgLearnerOptions options_;
};

// Registers "ddpg" with RegisterFactorEstimator (RegisterWorkflows calls it).
void RegisterDdpgEstimator();

}  // namespace tb
