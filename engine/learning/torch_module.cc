// The entry point of libtb_learning_torch.so: the one exported symbol,
// tb_learning_backend(), hands tb_learning (backend.cc) the object that makes the
// torch implementations of torch_backend.h.
#include "engine/learning/torch_module.h"

namespace tb {

namespace {

class ModuleBackend final : public TorchBackend {
 public:
  void useOneTorchThread() const override { TorchUseOneThread(); }

  std::unique_ptr<Mlp::Impl> makeMlp(const MlpSpec& spec, std::uint64_t seed) const override {
    return MakeTorchMlp(spec, seed);
  }
  std::unique_ptr<Adam::Impl> makeAdam(const AdamOptions& options) const override { return MakeTorchAdam(options); }
  std::unique_ptr<GaussianPolicy::Impl> makeGaussianPolicy(const GaussianPolicySpec& spec,
                                                           std::uint64_t seed) const override {
    return MakeTorchGaussianPolicy(spec, seed);
  }
  std::unique_ptr<PpoTrainerCore> makePpoTrainer(const PpoOptions& options, std::uint64_t seed) const override {
    return MakeTorchPpoTrainer(options, seed);
  }
  std::unique_ptr<Vae::Impl> makeVae(const VaeSpec& spec, std::uint64_t seed) const override {
    return MakeTorchVae(spec, seed);
  }
  std::unique_ptr<VaeTrainerCore> makeVaeTrainer(const VaeTrainOptions& options, std::uint64_t seed) const override {
    return MakeTorchVaeTrainer(options, seed);
  }
  std::unique_ptr<DdpgAgent::Impl> makeDdpgAgent(const DdpgSpec& spec, const DdpgOptions& options,
                                                 std::uint64_t seed) const override {
    return MakeTorchDdpgAgent(spec, options, seed);
  }
  std::unique_ptr<GruRegressor::Impl> makeGruRegressor(const GruSpec& spec, std::uint64_t seed) const override {
    return MakeTorchGruRegressor(spec, seed);
  }
  std::unique_ptr<GruTrainerCore> makeGruTrainer(const GruSpec& model, const GruTrainOptions& options) const override {
    return MakeTorchGruTrainer(model, options);
  }

  void saveStateDict(const std::string& path, const std::vector<NamedTensor>& tensors) const override {
    TorchSaveStateDict(path, tensors);
  }
  std::vector<NamedTensor> loadStateDict(const std::string& path) const override { return TorchLoadStateDict(path); }
  std::unique_ptr<TorchScriptModule::Impl> loadTorchScript(const std::string& path) const override {
    return TorchLoadScript(path);
  }
};

}  // namespace

}  // namespace tb

extern "C" __attribute__((visibility("default"))) const tb::TorchBackend* tb_learning_backend(int abi) {
  static const tb::ModuleBackend backend;
  return abi == tb::kTorchBackendAbi ? &backend : nullptr;
}
