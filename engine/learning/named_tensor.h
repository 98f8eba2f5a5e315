// A network parameter as plain data: a PyTorch state-dict key, a shape and float32
// values in row-major order. Models hand their weights out and take them back in
// this form, so state dicts, TorchScript modules and tests exchange weights without
// seeing torch.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tb {

struct NamedTensor {
  std::string name;                 // state-dict key, e.g. "actor.layers.0.weight"
  std::vector<std::int64_t> shape;  // e.g. {64, 5}: a Linear weight is outputs x inputs
  std::vector<float> values;        // row-major, NumValues(shape) of them
};

// Product of the dimensions (1 for a scalar's empty shape).
std::int64_t NumValues(const std::vector<std::int64_t>& shape);

// "[64, 5]".
std::string ShapeText(const std::vector<std::int64_t>& shape);

// The tensor named `name`, or nullptr.
const NamedTensor* FindTensor(const std::vector<NamedTensor>& tensors, const std::string& name);

// Copies of the tensors whose names start with `prefix`, with the prefix removed
// ("actor.layers.0.weight" -> "layers.0.weight" for prefix "actor.").
std::vector<NamedTensor> StripPrefix(const std::vector<NamedTensor>& tensors,
                                     const std::string& prefix);

// Copies with `prefix` put in front of every name.
std::vector<NamedTensor> AddPrefix(const std::vector<NamedTensor>& tensors,
                                   const std::string& prefix);

// Checks that `given` holds exactly the names of `expected`, with the same shapes and
// finite values; throws UserError "SOURCE: NAME: what is wrong" otherwise (SOURCE is
// the file the tensors came from, or a description).
void CheckTensorsMatch(const std::vector<NamedTensor>& expected,
                       const std::vector<NamedTensor>& given, const std::string& source);

}  // namespace tb
