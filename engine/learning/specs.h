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

// Throws UserError "SOURCE: PLACE: what" when the spec cannot be built.
void Validate(const MlpSpec& spec, const std::string& source = "mlp");

}  // namespace tb
