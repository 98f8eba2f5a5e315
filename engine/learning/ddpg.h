// Deep deterministic policy gradient (Lillicrap et al. 2016) as AMI uses it
// (the AMI paper, Taghavi, Alqatamin and Popa, Tables 1-2): actor and critic with target networks, a
// replay buffer, exploration noise, gamma 0.99, soft target updates tau 0.005, and
// actions bounded to a box. The caller runs the episodes: explore() or act(),
// observe() each transition, update() after each step.
//
// Per update (one minibatch drawn uniformly from the buffer):
//   y = r + gamma (1 - terminal) Q'(s', mu'(s'))      (targets, no gradient)
//   critic: minimise mean (Q(s, a) - y)^2; actor: maximise mean Q(s, mu(s));
//   targets: theta' <- tau theta + (1 - tau) theta'.
// Deterministic: the same spec, options, seed and transitions give bit-identical
// weights (minibatches and noise come from the agent's own seeded generator).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "engine/learning/exploration_noise.h"
#include "engine/learning/named_tensor.h"
#include "engine/learning/specs.h"

namespace tb {

// Learning rates as Lillicrap et al.; gamma and tau as AMI. The noise's sigma is in
// units of half the action range (0.1: 10 % of the way to the bound).
struct DdpgOptions {
  double gamma = 0.99;
  double tau = 0.005;
  double actor_lr = 1e-4;
  double critic_lr = 1e-3;
  double critic_weight_decay = 0.0;
  int batch_size = 64;
  int buffer_capacity = 100000;
  int warmup = 64;  // transitions stored before update() starts learning (>= 1)
  NoiseOptions noise;
};

struct DdpgStats {
  bool updated = false;  // false until the buffer holds max(warmup, 1) transitions
  double critic_loss = 0.0;
  double actor_loss = 0.0;  // -mean Q(s, mu(s)) before the actor step
};

class DdpgAgent {
 public:
  DdpgAgent(const DdpgSpec& spec, const DdpgOptions& options, std::uint64_t seed);
  ~DdpgAgent();
  DdpgAgent(const DdpgAgent& other);  // deep: networks, targets, Adam, buffer, noise
  DdpgAgent& operator=(const DdpgAgent& other);
  DdpgAgent(DdpgAgent&& other) noexcept;
  DdpgAgent& operator=(DdpgAgent&& other) noexcept;

  const DdpgSpec& spec() const;
  const DdpgOptions& options() const;

  // The actor's action mu(s), inside the box.
  Eigen::VectorXd act(const Eigen::VectorXd& state) const;
  Eigen::MatrixXd actBatch(const Eigen::MatrixXd& states) const;
  // mu(s) + noise * half_range, clipped to the box; advances the noise.
  Eigen::VectorXd explore(const Eigen::VectorXd& state);
  // Starts a new episode's noise (OU back to 0).
  void resetNoise();

  // Stores a transition (action in box units).
  void observe(const Eigen::VectorXd& state, const Eigen::VectorXd& action, double reward,
               const Eigen::VectorXd& next_state, bool terminal);
  int bufferSize() const;

  // One minibatch update of critic, actor and targets.
  DdpgStats update();

  // The critic's Q(s, a) (action in box units).
  double q(const Eigen::VectorXd& state, const Eigen::VectorXd& action) const;

  // "actor.layers.i.*", "critic.layers.i.*", "actor_target.layers.i.*",
  // "critic_target.layers.i.*".
  std::vector<NamedTensor> parameters() const;
  void setParameters(const std::vector<NamedTensor>& tensors,
                     const std::string& source = "parameters");

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace tb
