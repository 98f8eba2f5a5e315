// A stochastic policy for continuous actions with its critic: actions are drawn from
// N(actor(s), diag(exp(log_std))^2). TeachMe's mapping policy z_s -> z_r (actor and
// critic 2x64 tanh, learned log-std) is the default; PpoTrainer trains it.
//
// Float32 inside (as PyTorch), double Eigen in and out, one sample per row.
// Everything is a function of the seed: the same spec and seed give the same
// weights, the same states (same rows) and sample seed the same actions (the noise of
// a row depends on the batch's size: torch draws small and large batches differently).
// Copies are deep.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "engine/learning/named_tensor.h"
#include "engine/learning/specs.h"

namespace tb {

class GaussianPolicy {
 public:
  GaussianPolicy(const GaussianPolicySpec& spec, std::uint64_t seed);
  ~GaussianPolicy();
  GaussianPolicy(const GaussianPolicy& other);
  GaussianPolicy& operator=(const GaussianPolicy& other);
  GaussianPolicy(GaussianPolicy&& other) noexcept;
  GaussianPolicy& operator=(GaussianPolicy&& other) noexcept;

  const GaussianPolicySpec& spec() const;

  // The deterministic action, the mean actor(s): state_dim -> action_dim.
  Eigen::VectorXd act(const Eigen::VectorXd& state) const;
  // Batch form: states samples x state_dim -> samples x action_dim.
  Eigen::MatrixXd actBatch(const Eigen::MatrixXd& states) const;

  // mean + exp(log_std) * noise, the standard normal noise drawn from `seed`.
  Eigen::VectorXd sample(const Eigen::VectorXd& state, std::uint64_t seed) const;
  Eigen::MatrixXd sampleBatch(const Eigen::MatrixXd& states, std::uint64_t seed) const;

  // The critic's value V(s) per row.
  Eigen::VectorXd valueBatch(const Eigen::MatrixXd& states) const;
  // Log density (natural log) of each row of `actions` at the matching state.
  Eigen::VectorXd logProbBatch(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const;
  // log of the action standard deviations (action_dim).
  Eigen::VectorXd logStd() const;

  // "actor.layers.i.weight/bias", "critic.layers.i.weight/bias", "log_std".
  std::vector<NamedTensor> parameters() const;
  // All of them (exact names and shapes); UserError "SOURCE: NAME: ..." otherwise.
  void setParameters(const std::vector<NamedTensor>& tensors,
                     const std::string& source = "parameters");

  struct Impl;

 private:
  friend class PpoTrainer;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tb
