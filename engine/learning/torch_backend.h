// The interface between tb_learning and its libtorch module libtb_learning_torch.so,
// which tb_learning loads with dlopen on the first use of a network (backend.cc), so
// that programs that never train or run one do not pay libtorch's start-up (~0.6 s).
// Internal to engine/learning: no torch here, and callers use the public headers.
//
// Each model's pimpl Impl is an abstract interface implemented in the module
// (torch_networks.cc, torch_io.cc); the public classes forward to it (networks.cc).
// A trainer keeps its model as the public object plus a "core" from the module (its
// Adam moments and random stream), whose methods are handed the model's Impl.
// Errors cross the boundary as the same C++ exceptions (UserError,
// std::invalid_argument): one compiler, one libstdc++.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/learning/ddpg.h"
#include "engine/learning/gaussian_policy.h"
#include "engine/learning/gru_regressor.h"
#include "engine/learning/mlp.h"
#include "engine/learning/model_io.h"
#include "engine/learning/named_tensor.h"
#include "engine/learning/ppo.h"
#include "engine/learning/specs.h"
#include "engine/learning/vae.h"

namespace tb {

// Bumped whenever anything in this file changes: a module built from other sources
// is refused instead of being called through a different vtable.
constexpr int kTorchBackendAbi = 2;

struct Mlp::Impl {
  virtual ~Impl() = default;
  virtual std::unique_ptr<Impl> clone() const = 0;  // deep
  virtual const MlpSpec& spec() const = 0;
  virtual Eigen::MatrixXd forward(const Eigen::MatrixXd& inputs) const = 0;
  virtual std::vector<NamedTensor> parameters() const = 0;
  virtual void setParameters(const std::vector<NamedTensor>& tensors, const std::string& source) = 0;
};

struct Adam::Impl {
  virtual ~Impl() = default;
  virtual std::unique_ptr<Impl> clone() const = 0;
  virtual const AdamOptions& options() const = 0;
  virtual int steps() const = 0;
  virtual double stepMse(Mlp::Impl& net, const Eigen::MatrixXd& inputs, const Eigen::MatrixXd& targets) = 0;
  virtual void stepOutputGradient(Mlp::Impl& net, const Eigen::MatrixXd& inputs,
                                  const Eigen::MatrixXd& output_gradient) = 0;
};

struct GaussianPolicy::Impl {
  virtual ~Impl() = default;
  virtual std::unique_ptr<Impl> clone() const = 0;
  virtual const GaussianPolicySpec& spec() const = 0;
  virtual Eigen::MatrixXd actBatch(const Eigen::MatrixXd& states) const = 0;
  virtual Eigen::MatrixXd sampleBatch(const Eigen::MatrixXd& states, std::uint64_t seed) const = 0;
  virtual Eigen::VectorXd valueBatch(const Eigen::MatrixXd& states) const = 0;
  virtual Eigen::VectorXd logProbBatch(const Eigen::MatrixXd& states, const Eigen::MatrixXd& actions) const = 0;
  virtual Eigen::VectorXd logStd() const = 0;
  virtual std::vector<NamedTensor> parameters() const = 0;
  virtual void setParameters(const std::vector<NamedTensor>& tensors, const std::string& source) = 0;
};

// PpoTrainer's optimiser state and random stream; `policy` is the trainer's policy.
struct PpoTrainerCore {
  virtual ~PpoTrainerCore() = default;
  virtual std::unique_ptr<PpoTrainerCore> clone() const = 0;
  virtual const PpoOptions& options() const = 0;
  virtual Eigen::MatrixXd sample(GaussianPolicy::Impl& policy, const Eigen::MatrixXd& states) = 0;
  virtual PpoStats update(GaussianPolicy::Impl& policy, const Eigen::MatrixXd& states,
                          const Eigen::MatrixXd& actions, const Eigen::VectorXd& rewards) = 0;
};

struct Vae::Impl {
  virtual ~Impl() = default;
  virtual std::unique_ptr<Impl> clone() const = 0;
  virtual const VaeSpec& spec() const = 0;
  virtual Eigen::MatrixXd encode(const Eigen::MatrixXd& inputs) const = 0;
  virtual Eigen::MatrixXd encodeLogVar(const Eigen::MatrixXd& inputs) const = 0;
  virtual Eigen::MatrixXd decode(const Eigen::MatrixXd& latents) const = 0;
  virtual std::vector<NamedTensor> parameters() const = 0;
  virtual void setParameters(const std::vector<NamedTensor>& tensors, const std::string& source) = 0;
};

struct VaeTrainerCore {
  virtual ~VaeTrainerCore() = default;
  virtual std::unique_ptr<VaeTrainerCore> clone() const = 0;
  virtual const VaeTrainOptions& options() const = 0;
  virtual VaeStats step(Vae::Impl& vae, const Eigen::MatrixXd& batch) = 0;
  virtual VaeStats trainEpoch(Vae::Impl& vae, const Eigen::MatrixXd& data) = 0;
};

struct DdpgAgent::Impl {
  virtual ~Impl() = default;
  virtual std::unique_ptr<Impl> clone() const = 0;
  virtual const DdpgSpec& spec() const = 0;
  virtual const DdpgOptions& options() const = 0;
  virtual Eigen::MatrixXd actBatch(const Eigen::MatrixXd& states) const = 0;
  virtual Eigen::VectorXd explore(const Eigen::VectorXd& state) = 0;
  virtual void resetNoise() = 0;
  virtual void observe(const Eigen::VectorXd& state, const Eigen::VectorXd& action, double reward,
                       const Eigen::VectorXd& next_state, bool terminal) = 0;
  virtual int bufferSize() const = 0;
  virtual DdpgStats update() = 0;
  virtual double q(const Eigen::VectorXd& state, const Eigen::VectorXd& action) const = 0;
  virtual std::vector<NamedTensor> parameters() const = 0;
  virtual void setParameters(const std::vector<NamedTensor>& tensors, const std::string& source) = 0;
};

struct GruRegressor::Impl {
  virtual ~Impl() = default;
  virtual std::unique_ptr<Impl> clone() const = 0;
  virtual const GruSpec& spec() const = 0;
  virtual Eigen::MatrixXd generate(const Eigen::VectorXd& input, int steps) const = 0;
  virtual std::vector<NamedTensor> parameters() const = 0;
  virtual void setParameters(const std::vector<NamedTensor>& tensors, const std::string& source) = 0;
};

struct GruTrainerCore {
  virtual ~GruTrainerCore() = default;
  virtual std::unique_ptr<GruTrainerCore> clone() const = 0;
  virtual const GruTrainOptions& options() const = 0;
  virtual void setLearningRate(double lr) = 0;
  virtual GruLoss step(GruRegressor::Impl& model, const Eigen::MatrixXd& inputs,
                       const std::vector<Eigen::MatrixXd>& targets) = 0;
};

struct TorchScriptModule::Impl {
  virtual ~Impl() = default;
  virtual std::unique_ptr<Impl> clone() const = 0;  // module.clone()
  virtual std::vector<NamedTensor> parameters() const = 0;
  virtual void setParameters(const std::vector<NamedTensor>& tensors, const std::string& source) = 0;
  // `path`: the file it was loaded from, for error messages.
  virtual Eigen::MatrixXd forward(const Eigen::MatrixXd& inputs, const std::string& path) const = 0;
  virtual void save(const std::string& path) const = 0;
};

// What the module hands out: it makes the implementations and runs the free
// functions. One static object inside the module, never destroyed while in use (the
// module is never unloaded).
class TorchBackend {
 public:
  virtual void useOneTorchThread() const = 0;

  virtual std::unique_ptr<Mlp::Impl> makeMlp(const MlpSpec& spec, std::uint64_t seed) const = 0;
  virtual std::unique_ptr<Adam::Impl> makeAdam(const AdamOptions& options) const = 0;
  virtual std::unique_ptr<GaussianPolicy::Impl> makeGaussianPolicy(const GaussianPolicySpec& spec,
                                                                   std::uint64_t seed) const = 0;
  virtual std::unique_ptr<PpoTrainerCore> makePpoTrainer(const PpoOptions& options, std::uint64_t seed) const = 0;
  virtual std::unique_ptr<Vae::Impl> makeVae(const VaeSpec& spec, std::uint64_t seed) const = 0;
  virtual std::unique_ptr<VaeTrainerCore> makeVaeTrainer(const VaeTrainOptions& options,
                                                         std::uint64_t seed) const = 0;
  virtual std::unique_ptr<DdpgAgent::Impl> makeDdpgAgent(const DdpgSpec& spec, const DdpgOptions& options,
                                                         std::uint64_t seed) const = 0;
  virtual std::unique_ptr<GruRegressor::Impl> makeGruRegressor(const GruSpec& spec, std::uint64_t seed) const = 0;
  // `model`: the spec of the regressor the trainer will train.
  virtual std::unique_ptr<GruTrainerCore> makeGruTrainer(const GruSpec& model,
                                                         const GruTrainOptions& options) const = 0;

  virtual void saveStateDict(const std::string& path, const std::vector<NamedTensor>& tensors) const = 0;
  virtual std::vector<NamedTensor> loadStateDict(const std::string& path) const = 0;
  virtual std::unique_ptr<TorchScriptModule::Impl> loadTorchScript(const std::string& path) const = 0;

 protected:
  ~TorchBackend() = default;
};

// The module's one exported symbol: the backend, or nullptr when `abi` is not the
// kTorchBackendAbi it was built with.
extern "C" {
using TorchBackendFactory = const TorchBackend* (*)(int abi);
}
constexpr const char* kTorchBackendFactoryName = "tb_learning_backend";

// The module's backend, loaded on the first call (thread-safe). Throws UserError
// ("teachbench: cannot load the learning module ...") when the module cannot be
// found or loaded, and UserError(NoTorchMessage()) when built with TB_WITH_TORCH=OFF.
const TorchBackend& Torch();

}  // namespace tb
