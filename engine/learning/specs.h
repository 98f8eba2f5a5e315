// Architectures of the networks in engine/learning as plain structs: what a model is
// made of, not its weights. The same layer names and shapes are built by the PyTorch
// modules in python/teachbench_models.py, so a state dict saved here loads there.
#pragma once

#include <string>
#include <vector>

namespace tb {

// Applied after a Linear layer.
enum class Activation { kIdentity, kRelu, kTanh };

// "identity", "relu", "tanh" (the names the JSON specs and the Python twin use).
const char* ActivationName(Activation activation);
// Inverse of ActivationName; throws UserError "SOURCE: PLACE: unknown activation".
Activation ParseActivation(const std::string& name, const std::string& source,
                           const std::string& place);

// A stack of Linear layers `layers.i` (PyTorch nn.Linear: weight outputs x inputs,
// bias outputs), each followed by its activation. sizes = {inputs, hidden..., outputs}.
struct MlpSpec {
  std::vector<int> sizes;               // at least 2, all positive
  std::vector<Activation> activations;  // one per layer: sizes.size() - 1

  int inputs() const { return sizes.empty() ? 0 : sizes.front(); }
  int outputs() const { return sizes.empty() ? 0 : sizes.back(); }
  int layers() const { return static_cast<int>(activations.size()); }

  // {inputs, hidden..., outputs} with `hidden_activation` on the hidden layers and
  // `output_activation` on the last.
  static MlpSpec Make(int inputs, const std::vector<int>& hidden, int outputs,
                      Activation hidden_activation,
                      Activation output_activation = Activation::kIdentity);
};

// A Gaussian policy with a critic for one-step episodes (TeachMe's mapping policy,
// the TeachMe paper §III-C): actor `actor.layers.i` (state -> action mean), critic
// `critic.layers.i` (state -> value), and a learned, state-independent `log_std`
// (natural log of the action standard deviation, one per action dimension).
struct GaussianPolicySpec {
  int state_dim = 0;
  int action_dim = 0;
  std::vector<int> hidden = {64, 64};  // the same hidden layers for actor and critic
  Activation activation = Activation::kTanh;
  double initial_log_std = 0.0;  // std 1 at the start

  MlpSpec actor() const { return MlpSpec::Make(state_dim, hidden, action_dim, activation); }
  MlpSpec critic() const { return MlpSpec::Make(state_dim, hidden, 1, activation); }
};

// A variational autoencoder (Kingma & Welling 2014): the encoder `encoder.layers.i`
// (input -> encoder_hidden, each followed by encoder_activation) feeds two Linear
// heads `mean_head` and `log_var_head` (latent_dim each: the mean and natural-log
// variance of q(z|x)); the decoder `decoder.layers.i` maps latent -> decoder_hidden
// (decoder_activation) -> input_dim (output_activation). TeachMe (the TeachMe
// paper §III-B): skeleton encoder 75 -> 200/100/50 ReLU -> 5; NAO decoder 5 -> 50/100/200
// tanh -> 10 joint angles.
struct VaeSpec {
  int input_dim = 0;
  int latent_dim = 0;
  std::vector<int> encoder_hidden = {200, 100, 50};  // at least one layer
  Activation encoder_activation = Activation::kRelu;
  std::vector<int> decoder_hidden = {50, 100, 200};
  Activation decoder_activation = Activation::kTanh;
  Activation output_activation = Activation::kIdentity;

  MlpSpec encoder() const;  // input -> last encoder_hidden, all encoder_activation
  MlpSpec decoder() const;  // latent -> input
};

// DDPG's deterministic actor and Q critic (Lillicrap et al. 2016; the AMI paper by
// Taghavi, Alqatamin and Popa, Tables 1-2) with their target copies. Actions live in the box
// [action_low, action_high]: the actor `actor.layers.i` ends in tanh, scaled as
// a = centre + half_range * tanh(.). The critic `critic.layers.i` takes the state
// followed by the normalised action (a - centre) / half_range in [-1, 1]. Targets:
// `actor_target.layers.i`, `critic_target.layers.i`.
struct DdpgSpec {
  int state_dim = 0;
  std::vector<double> action_low, action_high;  // one per action dimension, low < high
  std::vector<int> actor_hidden = {64, 64};
  std::vector<int> critic_hidden = {64, 64};
  Activation activation = Activation::kRelu;  // hidden layers of both

  int action_dim() const { return static_cast<int>(action_low.size()); }
  MlpSpec actor() const {
    return MlpSpec::Make(state_dim, actor_hidden, action_dim(), activation, Activation::kTanh);
  }
  MlpSpec critic() const { return MlpSpec::Make(state_dim + action_dim(), critic_hidden, 1, activation); }
};

// A sequence generator for AMI's multi-joint reference trajectories (the
// multi-joint AMI paper §III: "5 GRU layers then 5 dense layers"): the same input vector
// (e.g. fundamental Fourier coefficients and range of motion) at every time step, a
// stack of GRU layers `gru` (PyTorch nn.GRU, batch_first: gru.weight_ih_lK,
// gru.weight_hh_lK, gru.bias_ih_lK, gru.bias_hh_lK, gates ordered r, z, n) and dense
// layers `dense.layers.i` on each step's top hidden state -> output_dim values
// (e.g. joint angles) per time step.
struct GruSpec {
  int input_dim = 0;
  int output_dim = 0;
  int gru_layers = 5;
  int gru_hidden = 64;
  std::vector<int> dense_hidden = {64, 64, 64, 64};  // with the output layer: 5 dense layers
  Activation dense_activation = Activation::kTanh;

  MlpSpec dense() const { return MlpSpec::Make(gru_hidden, dense_hidden, output_dim, dense_activation); }
};

// Throws UserError "SOURCE: PLACE: what" when the spec cannot be built.
void Validate(const MlpSpec& spec, const std::string& source = "mlp");
void Validate(const GaussianPolicySpec& spec, const std::string& source = "gaussian_policy");
void Validate(const VaeSpec& spec, const std::string& source = "vae");
void Validate(const DdpgSpec& spec, const std::string& source = "ddpg");
void Validate(const GruSpec& spec, const std::string& source = "gru");

}  // namespace tb
