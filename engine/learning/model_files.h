// Models as file pairs PyTorch users can load: STEM.pt holds the weights (a state
// dict, see model_io.h) and STEM.json the architecture ({"version": 1, "kind":
// "mlp" | "gaussian_policy" | "vae" | "ddpg" | "gru", then the spec's fields}), which
// python/teachbench_models.py's load(STEM) reads to build the same module. Versioned
// manifests of whole model folders are the caller's.
//
// And a policy's actor in and out of TorchScript, for fine-tuning a policy scripted
// in PyTorch (torch.jit.script of the actor) and handing it back.
#pragma once

#include <string>

#include "engine/learning/ddpg.h"
#include "engine/learning/gaussian_policy.h"
#include "engine/learning/gru_regressor.h"
#include "engine/learning/mlp.h"
#include "engine/learning/model_io.h"
#include "engine/learning/specs.h"
#include "engine/learning/vae.h"

namespace tb {

// The architecture JSON of each spec (one line, with "version" and "kind").
std::string SpecToJson(const MlpSpec& spec);
std::string SpecToJson(const GaussianPolicySpec& spec);
std::string SpecToJson(const VaeSpec& spec);
std::string SpecToJson(const DdpgSpec& spec);
std::string SpecToJson(const GruSpec& spec);

// Parses and validates; UserError "SOURCE: KEY: ..." (SOURCE: the file name) for
// broken JSON, another kind, a version newer than 1, or a missing or bad field.
MlpSpec MlpSpecFromJson(const std::string& json, const std::string& source);
GaussianPolicySpec GaussianPolicySpecFromJson(const std::string& json, const std::string& source);
VaeSpec VaeSpecFromJson(const std::string& json, const std::string& source);
DdpgSpec DdpgSpecFromJson(const std::string& json, const std::string& source);
GruSpec GruSpecFromJson(const std::string& json, const std::string& source);

// Writes STEM.json and STEM.pt (atomically, each).
void SaveModel(const std::string& stem, const Mlp& model);
void SaveModel(const std::string& stem, const GaussianPolicy& model);
void SaveModel(const std::string& stem, const Vae& model);
void SaveModel(const std::string& stem, const DdpgAgent& model);  // networks and targets
void SaveModel(const std::string& stem, const GruRegressor& model);

// Reads STEM.json and STEM.pt; the weights must match the architecture exactly.
Mlp LoadMlp(const std::string& stem);
GaussianPolicy LoadGaussianPolicy(const std::string& stem);
Vae LoadVae(const std::string& stem);
GruRegressor LoadGruRegressor(const std::string& stem);
// The networks and targets; the replay buffer and Adam moments start empty.
DdpgAgent LoadDdpgAgent(const std::string& stem, const DdpgOptions& options = {},
                        std::uint64_t seed = 0);

// Copies a TorchScript module's parameters into `policy`. The module is either the
// actor alone (parameters "layers.i.weight/bias", python/teachbench_models.Mlp
// scripted: the actor is replaced, the critic and log_std kept) or a whole
// GaussianPolicy (our names: everything replaced). Shapes must match ours; UserError
// "SOURCE: NAME: ..." otherwise (SOURCE: the module's file).
void ImportTorchScriptActor(const TorchScriptModule& module, GaussianPolicy& policy,
                            const std::string& source);
// The reverse: writes the policy's parameters that the module has (the actor, or all)
// into the module; then module.save(path) gives the fine-tuned TorchScript.
void ExportTorchScriptActor(const GaussianPolicy& policy, TorchScriptModule& module);

}  // namespace tb
