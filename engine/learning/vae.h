// A variational autoencoder and its trainer: TeachMe's phase 1 embeddings of
// skeleton poses and NAO poses (the TeachMe paper, "Three-phase learning framework for robotic motion imitation", §III-B). encode() gives the latent
// mean (the deterministic embedding), decode() maps latents back.
//
// Float32 inside, double Eigen in and out, one sample per row. The same spec and
// seed give the same weights; the same trainer seed and data the same training.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "engine/learning/named_tensor.h"
#include "engine/learning/specs.h"

namespace tb {

class Vae {
 public:
  Vae(const VaeSpec& spec, std::uint64_t seed);
  ~Vae();
  Vae(const Vae& other);  // deep
  Vae& operator=(const Vae& other);
  Vae(Vae&& other) noexcept;
  Vae& operator=(Vae&& other) noexcept;

  const VaeSpec& spec() const;

  // samples x input_dim -> samples x latent_dim: the mean of q(z|x).
  Eigen::MatrixXd encode(const Eigen::MatrixXd& inputs) const;
  // samples x input_dim -> samples x latent_dim: ln of the variance of q(z|x).
  Eigen::MatrixXd encodeLogVar(const Eigen::MatrixXd& inputs) const;
  // samples x latent_dim -> samples x input_dim.
  Eigen::MatrixXd decode(const Eigen::MatrixXd& latents) const;
  // decode(encode(inputs)).
  Eigen::MatrixXd reconstruct(const Eigen::MatrixXd& inputs) const;

  // "encoder.layers.i.*", "mean_head.*", "log_var_head.*", "decoder.layers.i.*".
  std::vector<NamedTensor> parameters() const;
  void setParameters(const std::vector<NamedTensor>& tensors,
                     const std::string& source = "parameters");

  struct Impl;

 private:
  friend class VaeTrainer;
  std::unique_ptr<Impl> impl_;
};

// Loss per sample: sum_d (decode(z) - x)_d^2 + beta * KL(q(z|x) || N(0, I)), with
// z = mean + exp(log_var / 2) * noise (the reparameterisation) and
// KL = -0.5 sum_k (1 + log_var_k - mean_k^2 - exp(log_var_k)); averaged over a batch.
// TeachMe: batch 128, l2 reconstruction; beta 1 is the plain VAE. beta trades
// precision for a smooth latent space: with this reconstruction term, beta acts like
// a Gaussian decoder of variance beta / 2 per input dimension, so for inputs in
// radians beta 1 blurs poses by ~0.1 rad and beta 0.01 keeps them to ~0.03 rad.
struct VaeTrainOptions {
  int batch_size = 128;
  double beta = 1.0;
  double lr = 1e-3;
  double weight_decay = 0.0;
};

// Means per sample over the batches of a step or an epoch, before each step.
struct VaeStats {
  int batches = 0;
  double loss = 0.0;
  double reconstruction = 0.0;  // sum of squared errors per sample
  double kl = 0.0;              // nats per sample
};

class VaeTrainer {
 public:
  VaeTrainer(Vae vae, const VaeTrainOptions& options, std::uint64_t seed);
  ~VaeTrainer();
  VaeTrainer(const VaeTrainer& other);  // deep: model, Adam moments, random stream
  VaeTrainer& operator=(const VaeTrainer& other);
  VaeTrainer(VaeTrainer&& other) noexcept;
  VaeTrainer& operator=(VaeTrainer&& other) noexcept;

  const Vae& vae() const;
  const VaeTrainOptions& options() const;

  // One Adam step on `batch` (all its rows).
  VaeStats step(const Eigen::MatrixXd& batch);
  // One pass over `data` in a shuffled order, batch_size rows per step (the last
  // batch may be smaller).
  VaeStats trainEpoch(const Eigen::MatrixXd& data);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace tb
