// TeachMe's three networks (TeachMe, n.d., Fig. 4) and their model folder.
//
// The networks: the skeleton VAE (its encoder rho_s: 75 -> 200/100/50 ReLU ->
// 5-D mean and log-variance), the NAO VAE (its decoder psi_r: 5 -> 50/100/200
// tanh -> 10 joint angles) and the mapping policy pi: z_s -> z_r (actor and
// critic 2x64 tanh, learned log-std). A prediction is psi_r(pi(rho_s(x_s)))
// with the means (no sampling).
//
// The folder, written atomically (a temp folder renamed into place):
//   teachme.json          the manifest (version 1): architectures, seeds, data,
//                         phase, frames taught, metrics
//   skeleton_vae.{json,pt} nao_vae.{json,pt} policy.{json,pt}
//                         the learning layer's SaveModel files (state dicts
//                         PyTorch loads: python/teachme_models.py)
//   policy_script.pt      (when the policy came from TorchScript) the module
//                         with the current actor, for torch.jit.load
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/learning/gaussian_policy.h"
#include "engine/learning/model_io.h"
#include "engine/learning/vae.h"

namespace tb {

inline constexpr int kTeachMeManifestVersion = 1;
inline constexpr int kTeachMeLatentDim = 5;
inline constexpr const char* kTeachMeManifestFile = "teachme.json";

// The paper's architectures.
VaeSpec SkeletonVaeSpec();  // 75 -> 200/100/50 ReLU -> 5; decoder 50/100/200 tanh -> 75
VaeSpec NaoVaeSpec();       // 10 -> 200/100/50 ReLU -> 5; decoder psi_r 50/100/200 tanh -> 10
GaussianPolicySpec MappingPolicySpec();  // 5 -> 2x64 tanh -> 5, log-std 0

// What the manifest says besides the files. The *_json members are JSON object
// texts ("" = absent) the folder keeps as they are: the phases' settings and
// results, the training data, the last evaluation.
struct TeachMeManifest {
  int version = kTeachMeManifestVersion;
  int phase = 2;             // 2: pretrained (phases 1-2); 3: fine-tuned on taught frames
  std::uint64_t seed = 0;    // the pretrain seed
  long frames_taught = 0;    // taught frames all phase-3 updates used so far
  int phase3_updates = 0;
  std::string data_json;     // {"skeleton": {...}, "nao_reference": {...}, "taught": [...]}
  std::string phase1_json, phase2_json, phase3_json;
  std::string metrics_json;  // the last evaluation (TeachMeEvaluationToJson)
  std::string policy_script; // "policy_script.pt" or ""
};

struct TeachMeModels {
  Vae skeleton_vae;
  Vae nao_vae;
  GaussianPolicy policy;
  TeachMeManifest manifest;
  // The TorchScript module the policy's actor came from (ImportTorchScriptActor);
  // saved back with the current actor as policy_script.pt.
  std::shared_ptr<TorchScriptModule> policy_script;

  // Fresh networks with the paper's architectures, seeded from `seed`.
  static TeachMeModels Fresh(std::uint64_t seed);

  // z_s = rho_s(x_s) (means): rows x 75 -> rows x 5.
  Eigen::MatrixXd encodeSkeletons(const Eigen::MatrixXd& features) const;
  // The NAO joints psi_r(pi(z_s)) (policy mean, not clamped): rows x 5 -> rows x 10.
  Eigen::MatrixXd predictFromLatent(const Eigen::MatrixXd& z_s) const;
  Eigen::MatrixXd predict(const Eigen::MatrixXd& features) const { return predictFromLatent(encodeSkeletons(features)); }
};

// Replaces the policy's actor by a TorchScript module's (the 2x64 actor scripted
// in PyTorch, or a whole scripted GaussianPolicy); keeps the module for saving.
// UserError "PATH: NAME: ..." when it does not fit.
void ImportPolicyScript(TeachMeModels& models, const std::string& path);

// Writes the folder `dir` atomically: everything goes into "DIR.tmp-<pid>",
// which is renamed to DIR. An existing DIR is refused (UserError "DIR: already
// exists; pass --overwrite to replace it") unless `overwrite`.
void SaveTeachMeModels(const TeachMeModels& models, const std::string& dir, bool overwrite);

// Reads a folder. UserError "FILE: KEY: ..." for a missing folder or file, a
// manifest of a newer version, or networks whose shapes do not fit each other
// (the skeleton VAE must take 75 inputs, the NAO VAE 10, the policy map the
// skeleton latent to the NAO latent).
TeachMeModels LoadTeachMeModels(const std::string& dir);

// The manifest teachme.json as text (the networks' files aside); `file` names it
// in messages. UserError "FILE: KEY: ..." for broken JSON, another kind, a newer
// version or a missing or out-of-range field.
TeachMeManifest TeachMeManifestFromJson(const std::string& text, const std::string& file);

// The manifest as JSON text (what teachme.json holds).
std::string TeachMeManifestJson(const TeachMeModels& models);
// The same from the manifest and the networks' architectures.
std::string TeachMeManifestJson(const TeachMeManifest& manifest, const VaeSpec& skeleton_vae, const VaeSpec& nao_vae,
                                const GaussianPolicySpec& policy);

}  // namespace tb
