#include "engine/learning/model_files.h"

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/json_reader.h"

namespace tb {

namespace {

using nlohmann::json;
constexpr int kSpecVersion = 1;

json Header(const char* kind) { return json{{"version", kSpecVersion}, {"kind", kind}}; }

std::vector<std::string> ActivationNames(const std::vector<Activation>& acts) {
  std::vector<std::string> names;
  for (Activation a : acts) names.push_back(ActivationName(a));
  return names;
}

// The parsed object after the version and kind checks.
JsonValue ParseSpec(const std::string& text, const std::string& source, const std::string& kind) {
  const JsonValue j = JsonDocument::Parse(text, source).root();
  CheckFormatVersion(j, kind, kSpecVersion, FormatKey::kRequired, "kind");
  return j;
}

int Int(const JsonValue& j, const char* key) {
  const JsonValue v = j.find(key);
  if (!v) j.fail(key, std::string("missing; add \"") + key + "\": <size>");
  return static_cast<int>(v.asInteger(0, 1000000));
}

double Number(const JsonValue& j, const char* key) { return j.number(key); }

std::vector<int> Ints(const JsonValue& j, const char* key) {
  const JsonValue v = j.find(key);
  if (!v) j.fail(key, std::string("missing; add \"") + key + "\": [<layer sizes>]");
  std::vector<int> out;
  for (const JsonValue& e : v.elements()) out.push_back(static_cast<int>(e.asInteger(1, 1000000)));
  return out;
}

Activation Act(const JsonValue& j, const char* key) {
  const JsonValue v = j.find(key);
  if (!v) j.fail(key, std::string("missing; add \"") + key + "\": \"relu\" (identity, relu or tanh)");
  return ParseActivation(v.asString(), v.file(), v.place());
}

void WriteModel(const std::string& stem, const std::string& spec_json, const std::vector<NamedTensor>& weights) {
  SaveStateDict(stem + ".pt", weights);
  WriteFileAtomic(stem + ".json", spec_json + "\n");
}

}  // namespace

std::string SpecToJson(const MlpSpec& spec) {
  json j = Header("mlp");
  j["sizes"] = spec.sizes;
  j["activations"] = ActivationNames(spec.activations);
  return j.dump();
}

std::string SpecToJson(const GaussianPolicySpec& spec) {
  json j = Header("gaussian_policy");
  j["state_dim"] = spec.state_dim;
  j["action_dim"] = spec.action_dim;
  j["hidden"] = spec.hidden;
  j["activation"] = ActivationName(spec.activation);
  j["initial_log_std"] = spec.initial_log_std;
  return j.dump();
}

std::string SpecToJson(const VaeSpec& spec) {
  json j = Header("vae");
  j["input_dim"] = spec.input_dim;
  j["latent_dim"] = spec.latent_dim;
  j["encoder_hidden"] = spec.encoder_hidden;
  j["encoder_activation"] = ActivationName(spec.encoder_activation);
  j["decoder_hidden"] = spec.decoder_hidden;
  j["decoder_activation"] = ActivationName(spec.decoder_activation);
  j["output_activation"] = ActivationName(spec.output_activation);
  return j.dump();
}

std::string SpecToJson(const DdpgSpec& spec) {
  json j = Header("ddpg");
  j["state_dim"] = spec.state_dim;
  j["action_low"] = spec.action_low;
  j["action_high"] = spec.action_high;
  j["actor_hidden"] = spec.actor_hidden;
  j["critic_hidden"] = spec.critic_hidden;
  j["activation"] = ActivationName(spec.activation);
  return j.dump();
}

std::string SpecToJson(const GruSpec& spec) {
  json j = Header("gru");
  j["input_dim"] = spec.input_dim;
  j["output_dim"] = spec.output_dim;
  j["gru_layers"] = spec.gru_layers;
  j["gru_hidden"] = spec.gru_hidden;
  j["dense_hidden"] = spec.dense_hidden;
  j["dense_activation"] = ActivationName(spec.dense_activation);
  return j.dump();
}

MlpSpec MlpSpecFromJson(const std::string& text, const std::string& source) {
  const JsonValue j = ParseSpec(text, source, "mlp");
  MlpSpec spec;
  spec.sizes = Ints(j, "sizes");
  const JsonValue acts = j.find("activations");
  if (!acts) j.fail("activations", "missing; add \"activations\": [\"relu\", ...] (one per layer)");
  for (const JsonValue& a : acts.elements()) spec.activations.push_back(ParseActivation(a.asString(), source, a.place()));
  j.finishAll();
  Validate(spec, source);
  return spec;
}

GaussianPolicySpec GaussianPolicySpecFromJson(const std::string& text, const std::string& source) {
  const JsonValue j = ParseSpec(text, source, "gaussian_policy");
  GaussianPolicySpec spec;
  spec.state_dim = Int(j, "state_dim");
  spec.action_dim = Int(j, "action_dim");
  spec.hidden = Ints(j, "hidden");
  spec.activation = Act(j, "activation");
  spec.initial_log_std = Number(j, "initial_log_std");
  j.finishAll();
  Validate(spec, source);
  return spec;
}

VaeSpec VaeSpecFromJson(const std::string& text, const std::string& source) {
  const JsonValue j = ParseSpec(text, source, "vae");
  VaeSpec spec;
  spec.input_dim = Int(j, "input_dim");
  spec.latent_dim = Int(j, "latent_dim");
  spec.encoder_hidden = Ints(j, "encoder_hidden");
  spec.encoder_activation = Act(j, "encoder_activation");
  spec.decoder_hidden = Ints(j, "decoder_hidden");
  spec.decoder_activation = Act(j, "decoder_activation");
  spec.output_activation = Act(j, "output_activation");
  j.finishAll();
  Validate(spec, source);
  return spec;
}

DdpgSpec DdpgSpecFromJson(const std::string& text, const std::string& source) {
  const JsonValue j = ParseSpec(text, source, "ddpg");
  DdpgSpec spec;
  spec.state_dim = Int(j, "state_dim");
  spec.action_low = j.numbers("action_low");
  spec.action_high = j.numbers("action_high");
  spec.actor_hidden = Ints(j, "actor_hidden");
  spec.critic_hidden = Ints(j, "critic_hidden");
  spec.activation = Act(j, "activation");
  j.finishAll();
  Validate(spec, source);
  return spec;
}

GruSpec GruSpecFromJson(const std::string& text, const std::string& source) {
  const JsonValue j = ParseSpec(text, source, "gru");
  GruSpec spec;
  spec.input_dim = Int(j, "input_dim");
  spec.output_dim = Int(j, "output_dim");
  spec.gru_layers = Int(j, "gru_layers");
  spec.gru_hidden = Int(j, "gru_hidden");
  spec.dense_hidden = Ints(j, "dense_hidden");
  spec.dense_activation = Act(j, "dense_activation");
  j.finishAll();
  Validate(spec, source);
  return spec;
}

void SaveModel(const std::string& stem, const Mlp& model) {
  WriteModel(stem, SpecToJson(model.spec()), model.parameters());
}
void SaveModel(const std::string& stem, const GaussianPolicy& model) {
  WriteModel(stem, SpecToJson(model.spec()), model.parameters());
}
void SaveModel(const std::string& stem, const Vae& model) {
  WriteModel(stem, SpecToJson(model.spec()), model.parameters());
}

void SaveModel(const std::string& stem, const DdpgAgent& model) {
  WriteModel(stem, SpecToJson(model.spec()), model.parameters());
}

DdpgAgent LoadDdpgAgent(const std::string& stem, const DdpgOptions& options, std::uint64_t seed) {
  DdpgAgent model(DdpgSpecFromJson(ReadFile(stem + ".json"), stem + ".json"), options, seed);
  model.setParameters(LoadStateDict(stem + ".pt"), stem + ".pt");
  return model;
}

void SaveModel(const std::string& stem, const GruRegressor& model) {
  WriteModel(stem, SpecToJson(model.spec()), model.parameters());
}

GruRegressor LoadGruRegressor(const std::string& stem) {
  GruRegressor model(GruSpecFromJson(ReadFile(stem + ".json"), stem + ".json"), 0);
  model.setParameters(LoadStateDict(stem + ".pt"), stem + ".pt");
  return model;
}

Mlp LoadMlp(const std::string& stem) {
  Mlp model(MlpSpecFromJson(ReadFile(stem + ".json"), stem + ".json"), 0);
  model.setParameters(LoadStateDict(stem + ".pt"), stem + ".pt");
  return model;
}

GaussianPolicy LoadGaussianPolicy(const std::string& stem) {
  GaussianPolicy model(GaussianPolicySpecFromJson(ReadFile(stem + ".json"), stem + ".json"), 0);
  model.setParameters(LoadStateDict(stem + ".pt"), stem + ".pt");
  return model;
}

Vae LoadVae(const std::string& stem) {
  Vae model(VaeSpecFromJson(ReadFile(stem + ".json"), stem + ".json"), 0);
  model.setParameters(LoadStateDict(stem + ".pt"), stem + ".pt");
  return model;
}

namespace {
// A scripted Mlp (the actor alone) has only "layers.*" parameters.
bool IsActorAlone(const std::vector<NamedTensor>& module_params) {
  bool alone = !module_params.empty();
  for (const NamedTensor& t : module_params) alone = alone && t.name.rfind("layers.", 0) == 0;
  return alone;
}

// The module's parameters under our names: an actor alone gets "actor." in front.
std::vector<NamedTensor> AsPolicyNames(const std::vector<NamedTensor>& module_params) {
  return IsActorAlone(module_params) ? AddPrefix(module_params, "actor.") : module_params;
}
}  // namespace

void ImportTorchScriptActor(const TorchScriptModule& module, GaussianPolicy& policy, const std::string& source) {
  const std::vector<NamedTensor> given = AsPolicyNames(module.parameters());
  std::vector<NamedTensor> merged = policy.parameters();
  for (const NamedTensor& ours : merged)
    if (ours.name.rfind("actor.", 0) == 0 && !FindTensor(given, ours.name))
      ThrowUserError(source, ours.name.substr(6),
                     "missing actor parameter (expected shape " + ShapeText(ours.shape) +
                         "); script python/teachbench_models.py's Mlp or GaussianPolicy");
  for (const NamedTensor& g : given) {
    const NamedTensor* ours = FindTensor(merged, g.name);
    if (!ours) ThrowUserError(source, g.name, "not a parameter of this policy");
    if (ours->shape != g.shape)
      ThrowUserError(source, g.name,
                     "expected shape " + ShapeText(ours->shape) + ", got " + ShapeText(g.shape) +
                         " (the policy's state_dim " + std::to_string(policy.spec().state_dim) + ", action_dim " +
                         std::to_string(policy.spec().action_dim) + ")");
  }
  for (NamedTensor& ours : merged)
    if (const NamedTensor* g = FindTensor(given, ours.name)) ours.values = g->values;
  policy.setParameters(merged, source);
}

void ExportTorchScriptActor(const GaussianPolicy& policy, TorchScriptModule& module) {
  const std::vector<NamedTensor> module_params = module.parameters();
  const std::vector<NamedTensor> ours = policy.parameters();
  const bool actor_alone = IsActorAlone(module_params);
  std::vector<NamedTensor> out;
  for (const NamedTensor& m : module_params) {
    const NamedTensor* t = FindTensor(ours, actor_alone ? "actor." + m.name : m.name);
    if (t) out.push_back({m.name, t->shape, t->values});
  }
  module.setParameters(out, "policy");
}

}  // namespace tb
