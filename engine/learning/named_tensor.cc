#include "engine/learning/named_tensor.h"

#include <cmath>
#include <unordered_map>

#include "engine/core/error.h"

namespace tb {

std::int64_t NumValues(const std::vector<std::int64_t>& shape) {
  std::int64_t n = 1;
  for (std::int64_t d : shape) n *= d;
  return n;
}

std::string ShapeText(const std::vector<std::int64_t>& shape) {
  std::string s = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

const NamedTensor* FindTensor(const std::vector<NamedTensor>& tensors, const std::string& name) {
  for (const NamedTensor& t : tensors)
    if (t.name == name) return &t;
  return nullptr;
}

std::vector<NamedTensor> StripPrefix(const std::vector<NamedTensor>& tensors,
                                     const std::string& prefix) {
  std::vector<NamedTensor> out;
  for (const NamedTensor& t : tensors)
    if (t.name.compare(0, prefix.size(), prefix) == 0)
      out.push_back({t.name.substr(prefix.size()), t.shape, t.values});
  return out;
}

std::vector<NamedTensor> AddPrefix(const std::vector<NamedTensor>& tensors,
                                   const std::string& prefix) {
  std::vector<NamedTensor> out = tensors;
  for (NamedTensor& t : out) t.name = prefix + t.name;
  return out;
}

void CheckTensorsMatch(const std::vector<NamedTensor>& expected,
                       const std::vector<NamedTensor>& given, const std::string& source) {
  std::unordered_map<std::string, const NamedTensor*> by_name;
  for (const NamedTensor& t : given) {
    if (!by_name.emplace(t.name, &t).second) ThrowUserError(source, t.name, "appears twice");
    if (static_cast<std::int64_t>(t.values.size()) != NumValues(t.shape))
      ThrowUserError(source, t.name,
                     "holds " + std::to_string(t.values.size()) + " values for shape " +
                         ShapeText(t.shape));
  }
  for (const NamedTensor& e : expected) {
    auto it = by_name.find(e.name);
    if (it == by_name.end())
      ThrowUserError(source, e.name, "missing parameter (expected shape " + ShapeText(e.shape) + ")");
    const NamedTensor& g = *it->second;
    if (g.shape != e.shape)
      ThrowUserError(source, e.name,
                     "expected shape " + ShapeText(e.shape) + ", got " + ShapeText(g.shape));
    for (float v : g.values)
      if (!std::isfinite(v)) ThrowUserError(source, e.name, "holds a NaN or infinite value");
  }
  if (given.size() != expected.size()) {
    for (const NamedTensor& g : given)
      if (!FindTensor(expected, g.name))
        ThrowUserError(source, g.name, "unexpected parameter (not part of this architecture)");
  }
}

}  // namespace tb
