#include "engine/learning/specs.h"

#include <cmath>

#include "engine/core/error.h"

namespace tb {

const char* ActivationName(Activation activation) {
  switch (activation) {
    case Activation::kRelu: return "relu";
    case Activation::kTanh: return "tanh";
    case Activation::kIdentity: break;
  }
  return "identity";
}

Activation ParseActivation(const std::string& name, const std::string& source,
                           const std::string& place) {
  for (Activation a : {Activation::kIdentity, Activation::kRelu, Activation::kTanh})
    if (name == ActivationName(a)) return a;
  ThrowUserError(source, place, "unknown activation '" + name + "'; use identity, relu or tanh");
}

MlpSpec MlpSpec::Make(int inputs, const std::vector<int>& hidden, int outputs,
                      Activation hidden_activation, Activation output_activation) {
  MlpSpec s;
  s.sizes.push_back(inputs);
  s.sizes.insert(s.sizes.end(), hidden.begin(), hidden.end());
  s.sizes.push_back(outputs);
  s.activations.assign(hidden.size(), hidden_activation);
  s.activations.push_back(output_activation);
  return s;
}

void Validate(const MlpSpec& spec, const std::string& source) {
  if (spec.sizes.size() < 2)
    ThrowUserError(source, "sizes", "expected at least 2 layer sizes (inputs and outputs)");
  for (std::size_t i = 0; i < spec.sizes.size(); ++i)
    if (spec.sizes[i] <= 0 || spec.sizes[i] > 1000000)
      ThrowUserError(source, "sizes[" + std::to_string(i) + "]",
                     "expected a positive layer size, got " + std::to_string(spec.sizes[i]));
  if (spec.activations.size() + 1 != spec.sizes.size())
    ThrowUserError(source, "activations",
                   "expected " + std::to_string(spec.sizes.size() - 1) +
                       " activations (one per layer), got " +
                       std::to_string(spec.activations.size()));
}

void Validate(const GaussianPolicySpec& spec, const std::string& source) {
  if (spec.state_dim <= 0) ThrowUserError(source, "state_dim", "expected a positive size");
  if (spec.action_dim <= 0) ThrowUserError(source, "action_dim", "expected a positive size");
  if (!std::isfinite(spec.initial_log_std) || std::abs(spec.initial_log_std) > 20.0)
    ThrowUserError(source, "initial_log_std", "expected a number in [-20, 20]");
  Validate(spec.actor(), source + ": actor");
}

MlpSpec VaeSpec::encoder() const {
  MlpSpec s;
  s.sizes.push_back(input_dim);
  s.sizes.insert(s.sizes.end(), encoder_hidden.begin(), encoder_hidden.end());
  s.activations.assign(encoder_hidden.size(), encoder_activation);
  return s;
}

MlpSpec VaeSpec::decoder() const {
  return MlpSpec::Make(latent_dim, decoder_hidden, input_dim, decoder_activation, output_activation);
}

void Validate(const VaeSpec& spec, const std::string& source) {
  if (spec.input_dim <= 0) ThrowUserError(source, "input_dim", "expected a positive size");
  if (spec.latent_dim <= 0) ThrowUserError(source, "latent_dim", "expected a positive size");
  if (spec.encoder_hidden.empty())
    ThrowUserError(source, "encoder_hidden", "expected at least one hidden layer before the heads");
  Validate(spec.encoder(), source + ": encoder");
  Validate(spec.decoder(), source + ": decoder");
}

void Validate(const DdpgSpec& spec, const std::string& source) {
  if (spec.state_dim <= 0) ThrowUserError(source, "state_dim", "expected a positive size");
  if (spec.action_low.empty() || spec.action_low.size() != spec.action_high.size())
    ThrowUserError(source, "action_low", "expected one low and one high bound per action dimension");
  for (std::size_t k = 0; k < spec.action_low.size(); ++k)
    if (!std::isfinite(spec.action_low[k]) || !std::isfinite(spec.action_high[k]) ||
        !(spec.action_low[k] < spec.action_high[k]))
      ThrowUserError(source, "action_high[" + std::to_string(k) + "]", "expected finite bounds with low < high");
  Validate(spec.actor(), source + ": actor");
  Validate(spec.critic(), source + ": critic");
}

void Validate(const GruSpec& spec, const std::string& source) {
  if (spec.input_dim <= 0) ThrowUserError(source, "input_dim", "expected a positive size");
  if (spec.output_dim <= 0) ThrowUserError(source, "output_dim", "expected a positive size");
  if (spec.gru_layers < 1 || spec.gru_layers > 100) ThrowUserError(source, "gru_layers", "expected 1 to 100 layers");
  if (spec.gru_hidden < 1 || spec.gru_hidden > 100000) ThrowUserError(source, "gru_hidden", "expected a positive size");
  Validate(spec.dense(), source + ": dense");
}

}  // namespace tb
