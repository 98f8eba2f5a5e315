// Weights in and out of teachbench in PyTorch's own formats.
//
// State dicts: a dict name -> tensor written with torch::pickle_save, which Python
// reads with torch.load(path) and module.load_state_dict(...) (the modules in
// python/teachbench_models.py have our names and shapes). LoadStateDict also reads
// Python's torch.save(dict(module.state_dict()), path); a bare module.state_dict()
// is an OrderedDict, whose contents libtorch's unpickler drops (the error says so).
//
// TorchScript: a module scripted in PyTorch (torch.jit.script(...).save(path)) loads
// here, its parameters can be read and overwritten by name, and it is saved back as
// TorchScript that Python's torch.jit.load runs: fine-tuning a PyTorch policy is
// "copy its parameters into ours, train, copy them back, save".
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/learning/named_tensor.h"

namespace tb {

// Writes `tensors` as a state dict (float32) to `path`, atomically.
void SaveStateDict(const std::string& path, const std::vector<NamedTensor>& tensors);

// Reads a state dict (floating-point tensors, converted to float32, in the file's
// order). Throws UserError "PATH: ..." for a missing, truncated or foreign file, or
// "PATH: KEY: ..." for an entry that is not a floating-point tensor.
std::vector<NamedTensor> LoadStateDict(const std::string& path);

class TorchScriptModule {
 public:
  // Throws UserError "PATH: ..." when the file is missing or not TorchScript.
  static TorchScriptModule Load(const std::string& path);
  ~TorchScriptModule();
  TorchScriptModule(const TorchScriptModule& other);  // deep (module.clone())
  TorchScriptModule& operator=(const TorchScriptModule& other);
  TorchScriptModule(TorchScriptModule&& other) noexcept;
  TorchScriptModule& operator=(TorchScriptModule&& other) noexcept;

  // Every parameter, recursively, named as in Python's named_parameters()
  // ("layers.0.weight"), as float32.
  std::vector<NamedTensor> parameters() const;
  // Overwrites the parameters named in `tensors` (each must exist with that shape;
  // the others keep their values). UserError "SOURCE: NAME: ..." otherwise.
  void setParameters(const std::vector<NamedTensor>& tensors,
                     const std::string& source = "parameters");

  // forward(inputs) with a samples x features float32 tensor; the module must
  // return one tensor (returned as samples x outputs). UserError when it cannot.
  Eigen::MatrixXd forward(const Eigen::MatrixXd& inputs) const;

  // Writes the module (code and current parameters) to `path`, atomically.
  void save(const std::string& path) const;

  struct Impl;

 private:
  explicit TorchScriptModule(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  std::string path_;
};

}  // namespace tb
