// Inside libtb_learning_torch.so only: what torch_networks.cc and torch_io.cc
// define, handed out by the module's backend (torch_module.cc).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/learning/torch_backend.h"

namespace tb {

// UseOneTorchThread() as the module runs it (backend.h).
void TorchUseOneThread();

std::unique_ptr<Mlp::Impl> MakeTorchMlp(const MlpSpec& spec, std::uint64_t seed);
std::unique_ptr<Adam::Impl> MakeTorchAdam(const AdamOptions& options);
std::unique_ptr<GaussianPolicy::Impl> MakeTorchGaussianPolicy(const GaussianPolicySpec& spec, std::uint64_t seed);
std::unique_ptr<PpoTrainerCore> MakeTorchPpoTrainer(const PpoOptions& options, std::uint64_t seed);
std::unique_ptr<Vae::Impl> MakeTorchVae(const VaeSpec& spec, std::uint64_t seed);
std::unique_ptr<VaeTrainerCore> MakeTorchVaeTrainer(const VaeTrainOptions& options, std::uint64_t seed);
std::unique_ptr<DdpgAgent::Impl> MakeTorchDdpgAgent(const DdpgSpec& spec, const DdpgOptions& options,
                                                    std::uint64_t seed);
std::unique_ptr<GruRegressor::Impl> MakeTorchGruRegressor(const GruSpec& spec, std::uint64_t seed);
std::unique_ptr<GruTrainerCore> MakeTorchGruTrainer(const GruSpec& model, const GruTrainOptions& options);

void TorchSaveStateDict(const std::string& path, const std::vector<NamedTensor>& tensors);
std::vector<NamedTensor> TorchLoadStateDict(const std::string& path);
std::unique_ptr<TorchScriptModule::Impl> TorchLoadScript(const std::string& path);

}  // namespace tb
