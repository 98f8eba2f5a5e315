// Proximal policy optimisation (Schulman et al. 2017, the clipped objective) for
// one-step episodes: each sample is a state s, an action a and a reward r that the
// caller computed (TeachMe's L_p2 or L_p3 plug in), so the return is r and the
// advantage is r - V(s), normalised over the batch.
//
// Loss per minibatch: -mean(min(ratio A, clip(ratio, 1 - clip, 1 + clip) A))
//   + value_coef mean((V(s) - r)^2) - entropy_coef H, with ratio = p_new(a|s) /
//   p_old(a|s), p_old the policy at the start of update(), H the Gaussian's entropy.
//   Adam (PyTorch's, L2 weight decay) over actor, critic and log_std together.
//
// Deterministic: the same policy, seed, options and data give bit-identical weights
// (minibatch shuffles and sampled actions come from the trainer's own seeded stream).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "engine/learning/async_update.h"
#include "engine/learning/gaussian_policy.h"

namespace tb {

// Defaults: TeachMe phase 2 (batch 2048 is the caller's; entropy 0.005, 10 epochs,
// lr 1e-4, weight decay 1e-5). Phase 3: lr 1e-3, 2 epochs, batch 64. The paper gives
// no minibatch size, value coefficient or gradient clipping: 64, 0.5 and 0.5 are the
// common PyTorch PPO choices.
struct PpoOptions {
  double clip = 0.2;
  double entropy_coef = 0.005;
  double value_coef = 0.5;
  int epochs = 10;
  int minibatch_size = 64;  // the last minibatch of an epoch may be smaller
  double lr = 1e-4;
  double weight_decay = 1e-5;
  double max_grad_norm = 0.5;  // clip the gradient's L2 norm to this; 0 = no clipping
  bool normalize_advantages = true;  // (A - mean) / (std + 1e-8) when >= 2 samples
};

struct PpoStats {
  int samples = 0;
  int gradient_steps = 0;
  double mean_reward = 0.0;
  double policy_loss = 0.0;    // clipped surrogate, mean over gradient steps
  double value_loss = 0.0;     // mean((V - r)^2), mean over gradient steps
  double entropy = 0.0;        // Gaussian entropy (nats) after the update
  double approx_kl = 0.0;      // mean(log p_old - log p_new) over the batch after the update
  double clip_fraction = 0.0;  // share of samples with |ratio - 1| > clip in the last epoch
};

// Rewards for sampled actions: one per row of `actions`; state_rows[i] is the row of
// the states given to sampleAndUpdate() that action i was drawn for.
using PpoReward =
    std::function<Eigen::VectorXd(const Eigen::MatrixXd& actions, const std::vector<int>& state_rows)>;

struct PpoUpdateResult;

class PpoTrainer {
 public:
  PpoTrainer(GaussianPolicy policy, const PpoOptions& options, std::uint64_t seed);
  ~PpoTrainer();
  PpoTrainer(const PpoTrainer& other);  // deep: policy, Adam moments, random stream
  PpoTrainer& operator=(const PpoTrainer& other);
  PpoTrainer(PpoTrainer&& other) noexcept;
  PpoTrainer& operator=(PpoTrainer&& other) noexcept;

  const GaussianPolicy& policy() const;
  const PpoOptions& options() const;

  // Actions drawn from the current policy with the trainer's stream (advances it).
  Eigen::MatrixXd sample(const Eigen::MatrixXd& states);

  // One PPO update on the batch (rows: samples). p_old is the policy as it is now,
  // so pass actions sampled from it. Rewards must be finite.
  PpoStats update(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions,
                  const Eigen::VectorXd& rewards);

  // Draws `actions_per_state` actions per state, scores them with `reward` and
  // runs update() on all of them.
  PpoStats sampleAndUpdate(const Eigen::MatrixXd& states, const PpoReward& reward,
                           int actions_per_state = 1);

  // update() on a copy of this trainer on a worker thread, returning at once; this
  // trainer is untouched and usable meanwhile (act, sample, even update). The
  // result equals what update() here would have given, bit for bit, whenever it is
  // taken; swap it in with `trainer = std::move(job.take().trainer)`.
  AsyncUpdate<PpoUpdateResult> updateAsync(const Eigen::MatrixXd& states,
                                           const Eigen::MatrixXd& actions,
                                           const Eigen::VectorXd& rewards) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// The trainer after the update (its policy is the new policy) and the update's stats.
struct PpoUpdateResult {
  PpoTrainer trainer;
  PpoStats stats;
};

inline AsyncUpdate<PpoUpdateResult> PpoTrainer::updateAsync(const Eigen::MatrixXd& states,
                                                            const Eigen::MatrixXd& actions,
                                                            const Eigen::VectorXd& rewards) const {
  return StartAsync([copy = *this, states, actions, rewards]() mutable {
    PpoStats stats = copy.update(states, actions, rewards);
    return PpoUpdateResult{std::move(copy), stats};
  });
}

}  // namespace tb
