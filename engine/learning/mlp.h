// A multilayer perceptron and the Adam optimiser: the first building block of the
// learning layer, used inside the policies, VAEs, DDPG and GRU models and usable
// alone for supervised regression.
//
// Numbers are computed in float32 (PyTorch's default dtype) by libtorch; inputs and
// outputs are double Eigen matrices, one sample per row (batch-major).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "engine/learning/named_tensor.h"
#include "engine/learning/specs.h"

namespace tb {

// Weights initialised as PyTorch's nn.Linear does (weight and bias uniform in
// +-1/sqrt(inputs)), drawn from `seed`: the same spec and seed give the same weights.
// Copies are deep (a copy trains independently of the original).
class Mlp {
 public:
  Mlp(const MlpSpec& spec, std::uint64_t seed);
  ~Mlp();
  Mlp(const Mlp& other);
  Mlp& operator=(const Mlp& other);
  Mlp(Mlp&& other) noexcept;
  Mlp& operator=(Mlp&& other) noexcept;

  const MlpSpec& spec() const;

  // inputs: samples x spec().inputs(); returns samples x spec().outputs().
  // Throws std::invalid_argument on a column count that does not fit.
  Eigen::MatrixXd forward(const Eigen::MatrixXd& inputs) const;

  // "layers.i.weight" (outputs x inputs) and "layers.i.bias", in layer order.
  std::vector<NamedTensor> parameters() const;
  // Sets every parameter from `tensors` (exactly our names and shapes, finite values);
  // throws UserError "SOURCE: NAME: ..." otherwise, leaving the weights unchanged.
  void setParameters(const std::vector<NamedTensor>& tensors,
                     const std::string& source = "parameters");

  struct Impl;

 private:
  friend class Adam;
  std::unique_ptr<Impl> impl_;
};

// PyTorch's Adam (torch.optim.Adam, same update and bias correction); weight_decay
// adds weight_decay * w to the gradient (L2, not AdamW).
struct AdamOptions {
  double lr = 1e-3;
  double weight_decay = 0.0;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
};

// Adam's moment estimates for one network: use one Adam per Mlp (the first step
// sizes the moments; a network with other shapes is refused).
class Adam {
 public:
  explicit Adam(const AdamOptions& options = {});
  ~Adam();
  Adam(const Adam& other);
  Adam& operator=(const Adam& other);
  Adam(Adam&& other) noexcept;
  Adam& operator=(Adam&& other) noexcept;

  const AdamOptions& options() const;
  int steps() const;  // steps taken

  // One step on mean((net(inputs) - targets)^2) over all entries (nn.MSELoss).
  // Returns that loss before the step.
  double stepMse(Mlp& net, const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets);

  // One step for a loss the caller computes: `output_gradient` is dLoss/dOutput at
  // net(inputs) (samples x outputs); it is backpropagated through the network.
  void stepOutputGradient(Mlp& net, const Eigen::MatrixXd& inputs,
                          const Eigen::MatrixXd& output_gradient);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace tb
