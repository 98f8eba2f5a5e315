// The model folder: a round trip gives the same networks, the manifest is
// versioned, writes are atomic and refuse to replace without overwrite, and
// broken folders give one line naming the file and key.
#include "engine/workflows/teachme/models.h"

#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/learning/model_files.h"
#include "tests/common/line_of.h"
#include "tests/common/temp_dir.h"
#include "tests/engine/workflows/teachme/teachme_test_util.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const UserError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(TeachMeModels, PaperArchitectures) {
  TB_SKIP_WITHOUT_TORCH_TEACHME();
  const TeachMeModels m = TeachMeModels::Fresh(3);
  EXPECT_EQ(m.skeleton_vae.spec().input_dim, 75);
  EXPECT_EQ(m.skeleton_vae.spec().encoder_hidden, (std::vector<int>{200, 100, 50}));
  EXPECT_EQ(m.skeleton_vae.spec().encoder_activation, Activation::kRelu);
  EXPECT_EQ(m.skeleton_vae.spec().latent_dim, 5);
  EXPECT_EQ(m.nao_vae.spec().input_dim, 10);
  EXPECT_EQ(m.nao_vae.spec().decoder_hidden, (std::vector<int>{50, 100, 200}));
  EXPECT_EQ(m.nao_vae.spec().decoder_activation, Activation::kTanh);
  EXPECT_EQ(m.policy.spec().hidden, (std::vector<int>{64, 64}));
  EXPECT_EQ(m.policy.spec().activation, Activation::kTanh);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(4, 75);
  EXPECT_EQ(m.predict(x).cols(), 10);
  EXPECT_EQ(m.predict(x), m.nao_vae.decode(m.policy.actBatch(m.skeleton_vae.encode(x))));
}

TEST(TeachMeModels, RoundTripIsExact) {
  TB_SKIP_WITHOUT_TORCH_TEACHME();
  TempDir dir;
  TeachMeModels m = TeachMeModels::Fresh(4);
  m.manifest.phase = 3;
  m.manifest.frames_taught = 128;
  m.manifest.phase3_updates = 2;
  m.manifest.metrics_json = R"({"L_p2": 0.5})";
  SaveTeachMeModels(m, dir / "models", false);
  EXPECT_TRUE(fs::is_regular_file(dir / "models/teachme.json"));
  for (const char* f : {"skeleton_vae.pt", "skeleton_vae.json", "nao_vae.pt", "nao_vae.json", "policy.pt", "policy.json"})
    EXPECT_TRUE(fs::is_regular_file(dir / ("models/" + std::string(f)))) << f;
  EXPECT_FALSE(fs::exists(dir / ("models.tmp-" + std::to_string(::getpid()))));
  const TeachMeModels back = LoadTeachMeModels(dir / "models");
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(6, 75);
  EXPECT_EQ(back.predict(x), m.predict(x));
  EXPECT_EQ(back.policy.logStd(), m.policy.logStd());
  EXPECT_EQ(back.manifest.phase, 3);
  EXPECT_EQ(back.manifest.frames_taught, 128);
  EXPECT_EQ(back.manifest.phase3_updates, 2);
  EXPECT_EQ(back.manifest.seed, 4u);
  const nlohmann::json j = nlohmann::json::parse(ReadFile(dir / "models/teachme.json"));
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["networks"]["policy"]["architecture"]["hidden"], nlohmann::json::array({64, 64}));
  EXPECT_EQ(j["metrics"]["L_p2"], 0.5);
}

TEST(TeachMeModels, ExistingFolderNeedsOverwrite) {
  TB_SKIP_WITHOUT_TORCH_TEACHME();
  TempDir dir;
  const TeachMeModels a = TeachMeModels::Fresh(1), b = TeachMeModels::Fresh(2);
  SaveTeachMeModels(a, dir / "m", false);
  EXPECT_EQ(ErrorOf([&] { SaveTeachMeModels(b, dir / "m", false); }),
            dir / "m" + ": already exists; pass --overwrite to replace it");
  SaveTeachMeModels(b, dir / "m", true);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(2, 75);
  EXPECT_EQ(LoadTeachMeModels(dir / "m").predict(x), b.predict(x));
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename(), "m") << "left behind: " << e.path();
  // a folder that is not a model folder is never replaced
  fs::create_directories(dir / "other");
  WriteFileAtomic(dir / "other/notes.txt", "mine");
  EXPECT_NE(ErrorOf([&] { SaveTeachMeModels(a, dir / "other", true); }).find("not a TeachMe model folder"),
            std::string::npos);
  EXPECT_EQ(ReadFile(dir / "other/notes.txt"), "mine");
}

// The manifest alone (no networks, no torch): a number beyond a double was
// nlohmann's out_of_range and escaped as a crash (found by fuzz_teachme_manifest).
TEST(TeachMeModels, ManifestTextErrorsAreUserErrors) {
  EXPECT_EQ(ErrorOf([] { TeachMeManifestFromJson("55577E778", "teachme.json"); }).substr(0, 68),
            "teachme.json: line 1, column 1: the number 55577E778 is out of range");
  EXPECT_EQ(ErrorOf([] { TeachMeManifestFromJson("{\"version\": 1,", "teachme.json"); }).substr(0, 45),
            "teachme.json: line 1, column 15: invalid JSON");
  EXPECT_EQ(ErrorOf([] { TeachMeManifestFromJson(R"({"version": 1, "kind": "other"})", "teachme.json"); }),
            "teachme.json: line 1: kind: expected \"teachme_models\", got \"other\"; this is not a teachme models file");
  const TeachMeManifest mf = TeachMeManifestFromJson(
      TeachMeManifestJson(TeachMeManifest{}, SkeletonVaeSpec(), NaoVaeSpec(), MappingPolicySpec()), "teachme.json");
  EXPECT_EQ(mf.phase, 2);
  EXPECT_EQ(mf.frames_taught, 0);
}

// teachme.json by hand: a misspelt key is refused (a "phase_3_updates" kept the
// count at its default), the notes written for a reader are accepted.
TEST(TeachMeModels, ManifestUnknownKeysAreRefused) {
  const std::string good = TeachMeManifestJson(TeachMeManifest{}, SkeletonVaeSpec(), NaoVaeSpec(), MappingPolicySpec());
  std::string typo = good;
  const size_t at = typo.find("\"frames_taught\"");
  ASSERT_NE(at, std::string::npos);
  typo.insert(at, "\"frame_taught\": 3,\n  ");
  EXPECT_THAT(ErrorOf([&] { TeachMeManifestFromJson(typo, "teachme.json"); }),
              ::testing::StartsWith("teachme.json: " + LineOf(typo, "\"frame_taught\"") +
                                    ": frame_taught: unknown key; did you mean 'frames_taught'? known keys here: kind, "
                                    "version, phase, frames_taught"));
  std::string seeds = good;
  seeds.replace(seeds.find("\"pretrain\""), 10, "\"pretrian\"");
  EXPECT_THAT(ErrorOf([&] { TeachMeManifestFromJson(seeds, "teachme.json"); }),
              ::testing::HasSubstr(": seeds.pretrian: unknown key; did you mean 'pretrain'?"));
}

TEST(TeachMeModels, BrokenFoldersNameFileAndKey) {
  TB_SKIP_WITHOUT_TORCH_TEACHME();
  TempDir dir;
  SaveTeachMeModels(TeachMeModels::Fresh(1), dir / "m", false);
  const std::string manifest = ReadFile(dir / "m/teachme.json");

  EXPECT_EQ(ErrorOf([&] { LoadTeachMeModels(dir / "nothing"); }),
            dir / "nothing" + ": no such model folder (make one with teachme pretrain)");

  nlohmann::json j = nlohmann::json::parse(manifest);
  j["version"] = 2;
  WriteFileAtomic(dir / "m/teachme.json", j.dump());
  EXPECT_EQ(ErrorOf([&] { LoadTeachMeModels(dir / "m"); }),
            dir / "m/teachme.json" +
                ": line 1: version: this file is version 2, newer than this teachbench reads (1); update teachbench or "
                "save the file from the newer version in the older format");
  j["version"] = 1;
  j["phase"] = 7;
  WriteFileAtomic(dir / "m/teachme.json", j.dump());
  EXPECT_EQ(ErrorOf([&] { LoadTeachMeModels(dir / "m"); }), dir / "m/teachme.json" + ": line 1: phase: must be in [2, 3], got 7");
  WriteFileAtomic(dir / "m/teachme.json", manifest);

  fs::rename(dir / "m/nao_vae.pt", dir / "m/nao_vae.pt.away");
  EXPECT_EQ(ErrorOf([&] { LoadTeachMeModels(dir / "m"); }).rfind(dir / "m/nao_vae.pt: ", 0), 0u)
      << ErrorOf([&] { LoadTeachMeModels(dir / "m"); });
  fs::rename(dir / "m/nao_vae.pt.away", dir / "m/nao_vae.pt");

  // a policy of another shape: 4-D states against the skeleton's 5-D latent
  GaussianPolicySpec other = MappingPolicySpec();
  other.state_dim = 4;
  SaveModel(dir / "m/policy", GaussianPolicy(other, 1));
  EXPECT_EQ(ErrorOf([&] { LoadTeachMeModels(dir / "m"); }),
            dir / "m/policy.json" + ": state_dim: the policy takes 4-D states but the skeleton VAE's latent is 5-D");
  // weights that do not fit their own architecture file
  SaveModel(dir / "m/policy", GaussianPolicy(MappingPolicySpec(), 1));
  fs::copy_file(dir / "m/skeleton_vae.pt", dir / "m/policy.pt", fs::copy_options::overwrite_existing);
  EXPECT_EQ(ErrorOf([&] { LoadTeachMeModels(dir / "m"); }).rfind(dir / "m/policy.pt: ", 0), 0u);
}

}  // namespace
}  // namespace tb
