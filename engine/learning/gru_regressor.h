// A GRU sequence regressor and its trainer: AMI's multi-joint reference generator
// (the multi-joint AMI paper, "Multi-Joint Adaptive Motion Imitation ... with DTW
// and Recurrent Neural Networks", §III). generate() feeds the same input vector at every
// step and returns one output row per step; it runs on Eigen (float32, the same
// arithmetic as PyTorch's GRU), fast enough to regenerate a trajectory online.
//
// Training loss (that paper's eqs. 3-4) over a batch of target sequences, per output x:
//   E_x = mean_j (o_j - y_j)^2 + velocity_weight * mean_j ((o_j - o_{j-1}) - (y_j - y_{j-1}))^2
//   E = sum_x kappa_x E_x
// (the shape error plus the velocity-difference term; the paper's 1 / (N T) is
// the mean here, T being a constant factor absorbed in lr). Adam as PyTorch's.
// Deterministic: the same spec, seeds and data give bit-identical weights.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "engine/learning/named_tensor.h"
#include "engine/learning/specs.h"

namespace tb {

class GruRegressor {
 public:
  GruRegressor(const GruSpec& spec, std::uint64_t seed);
  ~GruRegressor();
  GruRegressor(const GruRegressor& other);  // deep
  GruRegressor& operator=(const GruRegressor& other);
  GruRegressor(GruRegressor&& other) noexcept;
  GruRegressor& operator=(GruRegressor&& other) noexcept;

  const GruSpec& spec() const;

  // steps x output_dim: the outputs for `input` (input_dim) held for `steps` steps,
  // from a zero hidden state.
  Eigen::MatrixXd generate(const Eigen::VectorXd& input, int steps) const;

  // "gru.weight_ih_l0", "gru.weight_hh_l0", "gru.bias_ih_l0", "gru.bias_hh_l0", ...
  // (as nn.GRU), then "dense.layers.i.*".
  std::vector<NamedTensor> parameters() const;
  void setParameters(const std::vector<NamedTensor>& tensors,
                     const std::string& source = "parameters");

  struct Impl;

 private:
  friend class GruTrainer;
  std::unique_ptr<Impl> impl_;
};

struct GruTrainOptions {
  double lr = 1e-3;
  double weight_decay = 0.0;
  double velocity_weight = 1.0;       // the paper weighs both terms equally
  std::vector<double> joint_weights;  // kappa_x per output; empty: all 1
};

struct GruLoss {
  double total = 0.0;
  double shape = 0.0;     // sum_x kappa_x mean (o - y)^2
  double velocity = 0.0;  // sum_x kappa_x mean (do - dy)^2 (unweighted by velocity_weight)
};

class GruTrainer {
 public:
  GruTrainer(GruRegressor model, const GruTrainOptions& options);
  ~GruTrainer();
  GruTrainer(const GruTrainer& other);  // deep: model and Adam moments
  GruTrainer& operator=(const GruTrainer& other);
  GruTrainer(GruTrainer&& other) noexcept;
  GruTrainer& operator=(GruTrainer&& other) noexcept;

  const GruRegressor& model() const;
  const GruTrainOptions& options() const;
  // The Adam learning rate from the next step on (a schedule); the moments are kept.
  // Throws std::invalid_argument unless lr > 0 and finite.
  void setLearningRate(double lr);

  // One Adam step (backpropagation through time) on a batch: row i of `inputs`
  // (sequences x input_dim) is held for the length of targets[i] (steps x
  // output_dim, the same steps for all, at least 2). Returns the loss before it.
  GruLoss step(const Eigen::MatrixXd& inputs, const std::vector<Eigen::MatrixXd>& targets);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace tb
