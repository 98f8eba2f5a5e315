#include "engine/workflows/teachme/models.h"

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/json_reader.h"
#include "engine/core/version.h"
#include "engine/learning/model_files.h"
#include "engine/skeleton/nao_arm.h"
#include "engine/workflows/teachme/datasets.h"

namespace tb {

namespace fs = std::filesystem;
using nlohmann::json;

VaeSpec SkeletonVaeSpec() {
  VaeSpec s;
  s.input_dim = kSkeletonFeatureCount;
  s.latent_dim = kTeachMeLatentDim;
  return s;  // encoder 200/100/50 ReLU, decoder 50/100/200 tanh (the VaeSpec defaults)
}

VaeSpec NaoVaeSpec() {
  VaeSpec s;
  s.input_dim = kNaoArmJointCount;
  s.latent_dim = kTeachMeLatentDim;
  return s;
}

GaussianPolicySpec MappingPolicySpec() {
  GaussianPolicySpec s;
  s.state_dim = kTeachMeLatentDim;
  s.action_dim = kTeachMeLatentDim;
  return s;  // 2x64 tanh, initial log-std 0
}

TeachMeModels TeachMeModels::Fresh(std::uint64_t seed) {
  TeachMeModels m{Vae(SkeletonVaeSpec(), seed * 3 + 1), Vae(NaoVaeSpec(), seed * 3 + 2),
                  GaussianPolicy(MappingPolicySpec(), seed * 3 + 3), TeachMeManifest{}, nullptr};
  m.manifest.seed = seed;
  return m;
}

Eigen::MatrixXd TeachMeModels::encodeSkeletons(const Eigen::MatrixXd& features) const {
  return skeleton_vae.encode(features);
}

Eigen::MatrixXd TeachMeModels::predictFromLatent(const Eigen::MatrixXd& z_s) const {
  return nao_vae.decode(policy.actBatch(z_s));
}

void ImportPolicyScript(TeachMeModels& models, const std::string& path) {
  auto module = std::make_shared<TorchScriptModule>(TorchScriptModule::Load(path));
  ImportTorchScriptActor(*module, models.policy, path);
  models.policy_script = std::move(module);
  models.manifest.policy_script = "policy_script.pt";
}

namespace {

json ObjectOrNull(const std::string& text) { return text.empty() ? json(nullptr) : json::parse(text); }

json Network(const char* stem, const char* role, const std::string& spec_json) {
  return {{"files", {std::string(stem) + ".json", std::string(stem) + ".pt"}},
          {"role", role},
          {"architecture", json::parse(spec_json)}};
}

}  // namespace

std::string TeachMeManifestJson(const TeachMeModels& m) {
  return TeachMeManifestJson(m.manifest, m.skeleton_vae.spec(), m.nao_vae.spec(), m.policy.spec());
}

std::string TeachMeManifestJson(const TeachMeManifest& mf, const VaeSpec& skeleton_vae, const VaeSpec& nao_vae,
                                const GaussianPolicySpec& policy) {
  json j;
  j["version"] = kTeachMeManifestVersion;
  j["kind"] = "teachme_models";
  j["teachbench"] = ProgramVersion();
  j["paper"] = "TeachMe, n.d.: three-phase learning framework for robotic motion imitation (TeachMe)";
  j["phase"] = mf.phase;
  j["frames_taught"] = mf.frames_taught;
  j["phase3_updates"] = mf.phase3_updates;
  j["seeds"] = {{"pretrain", mf.seed}};
  j["networks"] = {
      {"skeleton_vae", Network("skeleton_vae", "rho_s: calibrated skeleton (75, m) -> z_s (5)",
                               SpecToJson(skeleton_vae))},
      {"nao_vae", Network("nao_vae", "its decoder psi_r: z_r (5) -> 10 NAO joint angles (rad, TeachMe order)",
                          SpecToJson(nao_vae))},
      {"policy", Network("policy", "pi: z_s (5) -> z_r (5), Gaussian, actor and critic 2x64 tanh",
                         SpecToJson(policy))}};
  j["joint_order"] = std::vector<std::string>(kNaoArmJointNames.begin(), kNaoArmJointNames.end());
  j["policy_script"] = mf.policy_script.empty() ? json(nullptr) : json(mf.policy_script);
  j["data"] = ObjectOrNull(mf.data_json);
  j["phase1"] = ObjectOrNull(mf.phase1_json);
  j["phase2"] = ObjectOrNull(mf.phase2_json);
  j["phase3"] = ObjectOrNull(mf.phase3_json);
  j["metrics"] = ObjectOrNull(mf.metrics_json);
  return j.dump(2) + "\n";
}

void SaveTeachMeModels(const TeachMeModels& m, const std::string& dir_in, bool overwrite) {
  const fs::path dir = fs::path(dir_in).lexically_normal();
  std::error_code ec;
  if (Exists(dir) && !overwrite) ThrowUserError(dir_in, "", "already exists; pass --overwrite to replace it");
  if (fs::exists(dir) && !fs::exists(dir / kTeachMeManifestFile) && !fs::is_empty(dir, ec))
    ThrowUserError(dir_in, "", "exists and is not a TeachMe model folder (no teachme.json); refusing to replace it");
  const fs::path parent = dir.has_parent_path() ? dir.parent_path() : fs::path(".");
  if (!IsFolder(parent)) ThrowUserError(dir_in, "", "the parent folder does not exist");
  const fs::path tmp = dir.string() + ".tmp-" + std::to_string(::getpid());
  fs::remove_all(tmp, ec);
  if (!fs::create_directory(tmp, ec)) ThrowUserError(tmp.string(), "", "cannot create the folder: " + ec.message());
  try {
    SaveModel((tmp / "skeleton_vae").string(), m.skeleton_vae);
    SaveModel((tmp / "nao_vae").string(), m.nao_vae);
    SaveModel((tmp / "policy").string(), m.policy);
    TeachMeModels copy_for_manifest{m.skeleton_vae, m.nao_vae, m.policy, m.manifest, nullptr};
    if (m.policy_script) {
      TorchScriptModule module = *m.policy_script;  // deep copy: the caller's module is untouched
      ExportTorchScriptActor(m.policy, module);
      module.save((tmp / "policy_script.pt").string());
      copy_for_manifest.manifest.policy_script = "policy_script.pt";
    } else {
      copy_for_manifest.manifest.policy_script.clear();
    }
    WriteFileAtomic((tmp / kTeachMeManifestFile).string(), TeachMeManifestJson(copy_for_manifest));
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  // swap in: the old folder moves aside first, so DIR is always whole (old or new)
  const fs::path old = dir.string() + ".old-" + std::to_string(::getpid());
  if (Exists(dir)) {
    fs::remove_all(old, ec);
    fs::rename(dir, old, ec);
    if (ec) {
      fs::remove_all(tmp, ec);
      ThrowUserError(dir_in, "", "cannot replace the folder: " + ec.message());
    }
  }
  fs::rename(tmp, dir, ec);
  if (ec) {
    const std::string why = ec.message();
    if (fs::exists(old)) fs::rename(old, dir, ec);
    ThrowUserError(dir_in, "", "cannot write the folder: " + why);
  }
  fs::remove_all(old, ec);
}

namespace {

// A text kept as it is (phase results, metrics): an object's JSON, or "" for null.
std::string TextOf(const JsonValue& j, const char* key) {
  const JsonValue v = j.find(key);
  if (!v || v.isNull()) return std::string();
  if (!v.isObject()) v.fail("expected an object or null, got " + v.shown());
  v.allowAnyKeys();
  return v.dump();
}

}  // namespace

TeachMeManifest TeachMeManifestFromJson(const std::string& text, const std::string& file) {
  const JsonValue j = JsonDocument::Parse(text, file).root();
  CheckFormatVersion(j, "teachme_models", kTeachMeManifestVersion, FormatKey::kRequired, "kind");
  TeachMeManifest mf;
  mf.phase = int(j.get("phase").asInteger(2, 3));
  mf.frames_taught = j.get("frames_taught").asInteger(0, 1000000000L);
  mf.phase3_updates = int(j.get("phase3_updates").asInteger(0, 100000000L));
  if (const JsonValue seeds = j.find("seeds")) {
    if (const JsonValue p = seeds.find("pretrain")) mf.seed = p.asUnsigned();
  }
  if (const JsonValue ps = j.find("policy_script"); ps && !ps.isNull()) {
    mf.policy_script = ps.asString();
    if (mf.policy_script.empty())
      ps.fail("expected the file name of a TorchScript module in the folder, e.g. \"policy_script.pt\", or null");
  }
  mf.data_json = TextOf(j, "data");
  mf.phase1_json = TextOf(j, "phase1");
  mf.phase2_json = TextOf(j, "phase2");
  mf.phase3_json = TextOf(j, "phase3");
  mf.metrics_json = TextOf(j, "metrics");
  // notes for a reader, written by SaveTeachMeModels: what made the folder,
  // the networks' roles and layers (their own .json files are what is loaded)
  j.string("teachbench", "");
  j.string("paper", "");
  if (const JsonValue n = j.find("networks")) n.allowAnyKeys();
  if (const JsonValue order = j.find("joint_order")) order.asStrings();
  j.finishAll();
  return mf;
}

TeachMeModels LoadTeachMeModels(const std::string& dir_in) {
  const fs::path dir(dir_in);
  const std::string file = (dir / kTeachMeManifestFile).string();
  if (!IsFolder(dir)) ThrowUserError(dir_in, "", "no such model folder (make one with teachme pretrain)");
  if (!IsFile(file)) ThrowUserError(file, "", "missing: not a TeachMe model folder (make one with teachme pretrain)");
  const TeachMeManifest mf = TeachMeManifestFromJson(ReadFile(file), file);

  TeachMeModels m{LoadVae((dir / "skeleton_vae").string()), LoadVae((dir / "nao_vae").string()),
                  LoadGaussianPolicy((dir / "policy").string()), mf, nullptr};
  const std::string sk = (dir / "skeleton_vae.json").string(), nv = (dir / "nao_vae.json").string(),
                    po = (dir / "policy.json").string();
  if (m.skeleton_vae.spec().input_dim != kSkeletonFeatureCount)
    ThrowUserError(sk, "input_dim", "the skeleton VAE must take the 75 calibrated coordinates, got " +
                                        std::to_string(m.skeleton_vae.spec().input_dim));
  if (m.nao_vae.spec().input_dim != kNaoArmJointCount)
    ThrowUserError(nv, "input_dim", "the NAO VAE must take the 10 arm joints, got " +
                                        std::to_string(m.nao_vae.spec().input_dim));
  if (m.policy.spec().state_dim != m.skeleton_vae.spec().latent_dim)
    ThrowUserError(po, "state_dim", "the policy takes " + std::to_string(m.policy.spec().state_dim) +
                                        "-D states but the skeleton VAE's latent is " +
                                        std::to_string(m.skeleton_vae.spec().latent_dim) + "-D");
  if (m.policy.spec().action_dim != m.nao_vae.spec().latent_dim)
    ThrowUserError(po, "action_dim", "the policy gives " + std::to_string(m.policy.spec().action_dim) +
                                         "-D actions but the NAO VAE's latent is " +
                                         std::to_string(m.nao_vae.spec().latent_dim) + "-D");
  if (!mf.policy_script.empty()) {
    const std::string script = (dir / mf.policy_script).string();
    auto module = std::make_shared<TorchScriptModule>(TorchScriptModule::Load(script));
    // the saved module must still fit the policy (its actor was written from it)
    GaussianPolicy check = m.policy;
    ImportTorchScriptActor(*module, check, script);
    m.policy_script = std::move(module);
  }
  return m;
}

}  // namespace tb
