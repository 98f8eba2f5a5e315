// State dicts and TorchScript on libtorch (the jit headers stay in this file). Part
// of the module libtb_learning_torch.so, behind torch_backend.h.
#include <torch/script.h>

#include <sstream>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/zip_check.h"
#include "engine/learning/torch_module.h"

namespace tb {

namespace {

// c10::Error messages run over many lines (with a C++ stack): keep the first.
std::string FirstLine(const std::string& what) {
  const std::string line = what.substr(0, what.find('\n'));
  return line.size() > 200 ? line.substr(0, 200) + "..." : line;
}

at::Tensor TensorFrom(const NamedTensor& t) {
  return at::from_blob(const_cast<float*>(t.values.data()), t.shape, at::kFloat).clone();
}

NamedTensor NamedFrom(const std::string& name, const at::Tensor& t) {
  const at::Tensor c = t.detach().to(at::kFloat).contiguous();
  NamedTensor n;
  n.name = name;
  n.shape.assign(c.sizes().begin(), c.sizes().end());
  n.values.assign(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
  return n;
}

}  // namespace

void TorchSaveStateDict(const std::string& path, const std::vector<NamedTensor>& tensors) {
  c10::Dict<std::string, at::Tensor> dict;
  for (const NamedTensor& t : tensors) {
    if (static_cast<std::int64_t>(t.values.size()) != NumValues(t.shape))
      throw std::invalid_argument("SaveStateDict: " + t.name + " holds the wrong number of values");
    dict.insert(t.name, TensorFrom(t));
  }
  const std::vector<char> bytes = torch::jit::pickle_save(c10::IValue(dict));
  WriteFileAtomic(path, std::string_view(bytes.data(), bytes.size()));
}

// PyTorch's state dicts are zip archives. libtorch 1.13's reader reads past
// the end of a buffer whose archive is cut short (AddressSanitizer:
// heap-buffer-overflow in mz_zip_reader_init), so the archive's end record is
// checked here first: it must be there, and the central directory it points
// at must lie inside the file.
std::vector<NamedTensor> TorchLoadStateDict(const std::string& path) {
  const std::string data = ReadFile(path);
  // a damaged file never reaches libtorch's unpickler (engine/core/zip_check.h)
  CheckTorchArchive(path, data, "a state dict written by torch.save or teachbench");
  c10::IValue value;
  try {
    value = torch::jit::pickle_load(std::vector<char>(data.begin(), data.end()));
  } catch (const std::exception& e) {
    // libtorch's unpickler turns a non-empty OrderedDict into None, then asserts.
    if (std::string(e.what()).find("Expected GenericDict but got None") != std::string::npos)
      ThrowUserError(path, "", "holds an OrderedDict (torch.save(module.state_dict())), which libtorch cannot read: "
                               "save dict(module.state_dict()) instead (teachbench_models.save does)");
    ThrowUserError(path, "", "not a state dict written by torch.save or teachbench (" + FirstLine(e.what()) + ")");
  }
  if (!value.isGenericDict())
    ThrowUserError(path, "", "holds a " + value.tagKind() + ", not a dict of tensors (a state dict)");
  std::vector<NamedTensor> out;
  for (const auto& entry : value.toGenericDict()) {
    if (!entry.key().isString()) ThrowUserError(path, "", "a key is not a string; expected a state dict");
    const std::string key = entry.key().toStringRef();
    if (!entry.value().isTensor()) ThrowUserError(path, key, "is a " + entry.value().tagKind() + ", not a tensor");
    const at::Tensor t = entry.value().toTensor();
    if (!at::isFloatingType(t.scalar_type())) ThrowUserError(path, key, "is not a floating-point tensor");
    out.push_back(NamedFrom(key, t));
  }
  return out;
}

namespace {

struct TorchScript final : TorchScriptModule::Impl {
  torch::jit::Module module;

  explicit TorchScript(torch::jit::Module m) : module(std::move(m)) {}

  std::unique_ptr<TorchScriptModule::Impl> clone() const override {
    return std::make_unique<TorchScript>(module.clone());
  }

  std::vector<NamedTensor> parameters() const override {
    std::vector<NamedTensor> out;
    for (const auto& p : module.named_parameters(/*recurse=*/true)) out.push_back(NamedFrom(p.name, p.value));
    return out;
  }

  void setParameters(const std::vector<NamedTensor>& tensors, const std::string& source) override {
    std::vector<std::pair<at::Tensor, const NamedTensor*>> targets;
    for (const NamedTensor& t : tensors) {
      at::Tensor target;
      for (const auto& p : module.named_parameters(true))
        if (p.name == t.name) target = p.value;
      if (!target.defined()) ThrowUserError(source, t.name, "the TorchScript module has no such parameter");
      const std::vector<std::int64_t> shape(target.sizes().begin(), target.sizes().end());
      if (shape != t.shape)
        ThrowUserError(source, t.name, "expected shape " + ShapeText(shape) + ", got " + ShapeText(t.shape));
      targets.emplace_back(target, &t);
    }
    CheckTensorsMatch(tensors, tensors, source);  // value counts and finiteness
    at::NoGradGuard no_grad;
    for (auto& [target, t] : targets) target.copy_(TensorFrom(*t));
  }

  Eigen::MatrixXd forward(const Eigen::MatrixXd& inputs, const std::string& path) const override {
    using RowMajorF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    TorchUseOneThread();
    at::NoGradGuard no_grad;
    at::Tensor x = at::empty({inputs.rows(), inputs.cols()}, at::kFloat);
    if (inputs.size() > 0) Eigen::Map<RowMajorF>(x.data_ptr<float>(), inputs.rows(), inputs.cols()) = inputs.cast<float>();
    c10::IValue y;
    try {
      y = const_cast<torch::jit::Module&>(module).forward({x});
    } catch (const std::exception& e) {
      ThrowUserError(path, "forward", FirstLine(e.what()));
    }
    if (!y.isTensor()) ThrowUserError(path, "forward", "returned a " + y.tagKind() + ", expected one tensor");
    at::Tensor out = y.toTensor().detach().to(at::kFloat).contiguous();
    if (out.dim() == 1) out = out.unsqueeze(1);
    if (out.dim() != 2) ThrowUserError(path, "forward", "returned a " + std::to_string(out.dim()) + "-D tensor, expected samples x outputs");
    return Eigen::Map<const RowMajorF>(out.data_ptr<float>(), out.size(0), out.size(1)).cast<double>();
  }

  void save(const std::string& path) const override {
    std::ostringstream out;
    module.save(out);
    WriteFileAtomic(path, out.str());
  }
};

}  // namespace

std::unique_ptr<TorchScriptModule::Impl> TorchLoadScript(const std::string& path) {
  TorchUseOneThread();
  const std::string data = ReadFile(path);
  CheckTorchArchive(path, data, "a TorchScript module");
  std::istringstream in(data);
  torch::jit::Module module;
  try {
    module = torch::jit::load(in);
  } catch (const std::exception& e) {
    ThrowUserError(path, "", "not a TorchScript module (" + FirstLine(e.what()) + ")");
  }
  return std::make_unique<TorchScript>(std::move(module));
}

}  // namespace tb
