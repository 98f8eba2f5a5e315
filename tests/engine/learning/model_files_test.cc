#include "engine/learning/model_files.h"

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "tests/common/temp_dir.h"
#include "tests/engine/learning/torch_skip.h"

namespace tb {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const UserError& e) {
    return e.what();
  }
  return "(no UserError)";
}

bool SameValues(const std::vector<NamedTensor>& a, const std::vector<NamedTensor>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].name != b[i].name || a[i].shape != b[i].shape || a[i].values != b[i].values) return false;
  return true;
}

GaussianPolicySpec PolicySpec() {
  GaussianPolicySpec spec;
  spec.state_dim = 5;
  spec.action_dim = 5;
  spec.initial_log_std = -0.5;
  return spec;
}

TEST(ModelFiles, SpecsRoundTripThroughJson) {
  const MlpSpec mlp = MlpSpec::Make(3, {8, 4}, 2, Activation::kRelu, Activation::kTanh);
  EXPECT_EQ(SpecToJson(mlp),
            R"({"activations":["relu","relu","tanh"],"kind":"mlp","sizes":[3,8,4,2],"version":1})");
  const MlpSpec mlp2 = MlpSpecFromJson(SpecToJson(mlp), "m.json");
  EXPECT_EQ(mlp2.sizes, mlp.sizes);
  EXPECT_EQ(mlp2.activations, mlp.activations);
  const GaussianPolicySpec p = GaussianPolicySpecFromJson(SpecToJson(PolicySpec()), "p.json");
  EXPECT_EQ(p.hidden, (std::vector<int>{64, 64}));
  EXPECT_EQ(p.initial_log_std, -0.5);
  VaeSpec v;
  v.input_dim = 75;
  v.latent_dim = 5;
  v.output_activation = Activation::kTanh;
  const VaeSpec v2 = VaeSpecFromJson(SpecToJson(v), "v.json");
  EXPECT_EQ(v2.encoder_hidden, v.encoder_hidden);
  EXPECT_EQ(v2.output_activation, Activation::kTanh);
}

TEST(ModelFiles, DdpgAndGruSpecsRoundTrip) {
  DdpgSpec d;
  d.state_dim = 2;
  d.action_low = {0.5, 0.03};
  d.action_high = {1.5, 0.4};
  const DdpgSpec d2 = DdpgSpecFromJson(SpecToJson(d), "d.json");
  EXPECT_EQ(d2.action_low, d.action_low);
  EXPECT_EQ(d2.action_high, d.action_high);
  EXPECT_EQ(d2.critic_hidden, d.critic_hidden);
  d.action_high[1] = 0.01;
  EXPECT_THROW(DdpgSpecFromJson(SpecToJson(d), "d.json"), UserError);
  GruSpec g;
  g.input_dim = 6;
  g.output_dim = 4;
  const GruSpec g2 = GruSpecFromJson(SpecToJson(g), "g.json");
  EXPECT_EQ(g2.gru_layers, 5);
  EXPECT_EQ(g2.dense_hidden, g.dense_hidden);
}

TEST(ModelFiles, BadSpecsNameTheFileAndKey) {
  EXPECT_EQ(ErrorOf([] { MlpSpecFromJson(R"({"version": 2, "kind": "mlp"})", "a.json"); }),
            "a.json: line 1: version: this file is version 2, newer than this teachbench reads (1); update teachbench "
            "or save the file from the newer version in the older format");
  EXPECT_EQ(ErrorOf([] { MlpSpecFromJson(R"({"version": 1, "kind": "vae"})", "a.json"); }),
            "a.json: line 1: kind: expected \"mlp\", got \"vae\"; this is not a mlp file");
  EXPECT_EQ(ErrorOf([] { MlpSpecFromJson(R"({"version": 1, "kind": "mlp", "sizes": [3, -1]})", "a.json"); }),
            "a.json: line 1: sizes[1]: must be in [1, 1000000], got -1");
  EXPECT_EQ(ErrorOf([] { GaussianPolicySpecFromJson(R"({"version": 1, "kind": "gaussian_policy"})", "p.json"); }),
            "p.json: line 1: state_dim: missing; add \"state_dim\": <size>");
  EXPECT_EQ(ErrorOf([] { MlpSpecFromJson(R"({"version": 1, "kind": "mlp", "sizes": [3, 2], "activations": ["gelu"]})", "a.json"); }),
            "a.json: line 1: activations[0]: unknown activation 'gelu'; use identity, relu or tanh");
  EXPECT_EQ(ErrorOf([] { MlpSpecFromJson("{\"version\": 1,", "a.json"); }).substr(0, 39),
            "a.json: line 1, column 15: invalid JSON");
}

// A model folder's network files are hand-editable JSON like the rest: an
// unknown key (a misspelt layer list falls back to nothing) is refused.
TEST(ModelFiles, UnknownKeysInSpecsAreRefused) {
  std::string text = SpecToJson(PolicySpec());
  const size_t at = text.find("\"hidden\"");
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "\"hiden\":[3],");
  EXPECT_EQ(ErrorOf([&] { GaussianPolicySpecFromJson(text, "p.json"); }),
            "p.json: line 1: hiden: unknown key; did you mean 'hidden'? known keys here: kind, version, state_dim, "
            "action_dim, hidden, activation, initial_log_std");
}

// A number beyond a double is nlohmann's out_of_range, not a parse_error: it
// escaped as a crash (found by fuzz_model_spec).
TEST(ModelFiles, NumberBeyondADoubleIsAUserError) {
  EXPECT_EQ(ErrorOf([] { MlpSpecFromJson("\n\n71e777", "a.json"); }).substr(0, 59),
            "a.json: line 3, column 1: the number 71e777 is out of range");
  EXPECT_EQ(ErrorOf([] { GruSpecFromJson(R"({"version": 1, "kind": "gru", "input_dim": 1e999})", "g.json"); }).substr(0, 48),
            "g.json: line 1, column 44: input_dim: the number");
}

TEST(ModelFiles, AVersionBeyondAnIntIsNewerNotOne) {
  // 2^32 + 1: read as an int it wrapped to 1 and passed as this version
  const std::string e =
      ErrorOf([] { GruSpecFromJson(R"({"version": 4294967297, "kind": "gru", "input_dim": 1})", "g.json"); });
  EXPECT_NE(e.find("g.json: line 1: version: this file is version 4294967297, newer than this teachbench reads (1)"),
            std::string::npos)
      << e;
}

TEST(ModelFiles, ModelsRoundTripBitForBit) {
  TB_SKIP_WITHOUT_TORCH();
  TempDir dir;
  const GaussianPolicy policy(PolicySpec(), 3);
  SaveModel(dir / "policy", policy);
  EXPECT_TRUE(SameValues(LoadGaussianPolicy(dir / "policy").parameters(), policy.parameters()));
  EXPECT_NE(ReadFile(dir / "policy.json").find("\"version\":1"), std::string::npos);
  VaeSpec vs;
  vs.input_dim = 10;
  vs.latent_dim = 5;
  const Vae vae(vs, 4);
  SaveModel(dir / "vae", vae);
  const Vae vae2 = LoadVae(dir / "vae");
  EXPECT_TRUE(SameValues(vae2.parameters(), vae.parameters()));
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(4, 10);
  EXPECT_EQ(vae2.reconstruct(x), vae.reconstruct(x));
  const Mlp mlp(MlpSpec::Make(2, {3}, 1, Activation::kTanh), 5);
  SaveModel(dir / "mlp", mlp);
  EXPECT_TRUE(SameValues(LoadMlp(dir / "mlp").parameters(), mlp.parameters()));
  // A state dict alone, too.
  SaveStateDict(dir / "sd.pt", mlp.parameters());
  EXPECT_TRUE(SameValues(LoadStateDict(dir / "sd.pt"), mlp.parameters()));
}

TEST(ModelFiles, BrokenWeightFilesNameTheFile) {
  TB_SKIP_WITHOUT_TORCH();
  TempDir dir;
  const GaussianPolicy policy(PolicySpec(), 3);
  SaveModel(dir / "policy", policy);
  const std::string bytes = ReadFile(dir / "policy.pt");
  WriteFileAtomic(dir / "policy.pt", bytes.substr(0, bytes.size() / 2));
  const std::string truncated = ErrorOf([&] { LoadGaussianPolicy(dir / "policy"); });
  EXPECT_EQ(truncated.rfind(dir / "policy.pt: not a state dict", 0), 0u) << truncated;
  WriteFileAtomic(dir / "policy.pt", "hello");
  EXPECT_EQ(ErrorOf([&] { LoadGaussianPolicy(dir / "policy"); }).rfind(dir / "policy.pt: not a state dict", 0), 0u);
  // one flipped bit in a tensor's data: the zip check's CRC-32 refuses it before libtorch reads it
  std::string flipped = bytes;
  flipped[bytes.size() / 3] = char(flipped[bytes.size() / 3] ^ 0x04);
  WriteFileAtomic(dir / "policy.pt", flipped);
  EXPECT_EQ(ErrorOf([&] { LoadGaussianPolicy(dir / "policy"); }).rfind(dir / "policy.pt: not a state dict", 0), 0u);
  // a sound zip archive of another kind (Python's zipfile, no data.pkl) is refused before libtorch
  // (which leaked what it had built when it refused one itself: found under ASan)
  const std::string other_zip = ReadFile(std::string(TB_TEST_DATA_DIR) + "/other_kind.zip");
  WriteFileAtomic(dir / "policy.pt", other_zip);
  EXPECT_EQ(ErrorOf([&] { LoadGaussianPolicy(dir / "policy"); }),
            dir / "policy.pt: not a state dict written by torch.save or teachbench (a zip archive, but not one torch wrote: "
                  "no data.pkl entry in its folder notes)");
  WriteFileAtomic(dir / "script.pt", other_zip);
  EXPECT_EQ(ErrorOf([&] { TorchScriptModule::Load(dir / "script.pt"); }).rfind(dir / "script.pt: not a TorchScript module", 0), 0u);
  // Weights of another architecture: a 4-D state.
  GaussianPolicySpec other = PolicySpec();
  other.state_dim = 4;
  SaveStateDict(dir / "policy.pt", GaussianPolicy(other, 1).parameters());
  EXPECT_EQ(ErrorOf([&] { LoadGaussianPolicy(dir / "policy"); }),
            dir / "policy.pt: actor.layers.0.weight: expected shape [64, 5], got [64, 4]");
  EXPECT_EQ(ErrorOf([&] { LoadGaussianPolicy(dir / "missing"); }).rfind(dir / "missing.json: cannot open", 0), 0u);
  EXPECT_EQ(ErrorOf([&] { TorchScriptModule::Load(dir / "policy.json"); }).rfind(dir / "policy.json: not a TorchScript module", 0), 0u);
}

}  // namespace
}  // namespace tb
