// `teachbench teachme pretrain|teach|finetune|evaluate` through the real
// executable on small budgets: the model folder, the update table's shape (the
// first entry at 0 frames), the same table with and without the simulation,
// progress lines when stderr is not a terminal, and bad input as one line
// naming the file and line or key, exit 2.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "tests/common/exec.h"
#include "tests/common/temp_dir.h"

namespace tb {
namespace {

namespace fs = std::filesystem;
using test::Exec;
using test::ExecResult;

const std::string kExe = TB_TEACHBENCH_EXE;

ExecResult Teachbench(const std::string& args) { return Exec(kExe + " " + args); }

// One small pretrain shared by the tests of this program (a few seconds).
class TeachMeCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string((fs::temp_directory_path() / ("tb_teachme_cli_" + std::to_string(::getpid()))).string());
    fs::remove_all(*dir_);
    fs::create_directories(*dir_);
    pretrain_ = new ExecResult(Teachbench("teachme pretrain --out " + models() + " --frames 4096 --seed 3 --eval-frames 50 --json"));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete pretrain_;
  }
  static std::string models() { return *dir_ + "/models"; }
  static std::string path(const std::string& child) { return *dir_ + "/" + child; }
  static std::string* dir_;
  static ExecResult* pretrain_;
};
std::string* TeachMeCli::dir_ = nullptr;
ExecResult* TeachMeCli::pretrain_ = nullptr;

void ExpectOneLineError(const ExecResult& r, const std::string& starts_with) {
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("teachbench: error: " + starts_with, 0), 0u) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST_F(TeachMeCli, PretrainWritesAModelFolderAndReportsAsItGoes) {
  ASSERT_EQ(pretrain_->code, 0) << pretrain_->err;
  const nlohmann::json j = nlohmann::json::parse(pretrain_->out);
  EXPECT_EQ(j["frames"], 4096);
  EXPECT_EQ(j["phase2"]["frames"], 4096);
  EXPECT_EQ(j["phase2"]["ppo"]["batch"], 2048);
  EXPECT_EQ(j["phase1"]["nao_vae"]["batch"], 128);
  const nlohmann::json m = nlohmann::json::parse(ReadFile(models() + "/teachme.json"));
  EXPECT_EQ(m["version"], 1);
  EXPECT_EQ(m["phase"], 2);
  EXPECT_EQ(m["frames_taught"], 0);
  EXPECT_EQ(m["seeds"]["pretrain"], 3);
  EXPECT_EQ(m["metrics"]["frames"], 100);  // the held-out evaluation after phase 2
  EXPECT_EQ(j["evaluation"], m["metrics"]);
  EXPECT_EQ(m["networks"]["skeleton_vae"]["architecture"]["encoder_hidden"], nlohmann::json::array({200, 100, 50}));
  EXPECT_EQ(m["networks"]["nao_vae"]["architecture"]["decoder_hidden"], nlohmann::json::array({50, 100, 200}));
  for (const char* f : {"skeleton_vae.pt", "nao_vae.pt", "policy.pt", "policy.json"})
    EXPECT_TRUE(fs::is_regular_file(models() + "/" + f)) << f;
  // stderr is not a terminal here: one line per stage and the loss/reward lines, no bar
  EXPECT_NE(pretrain_->err.find("[skeleton_vae]\n"), std::string::npos) << pretrain_->err;
  EXPECT_NE(pretrain_->err.find("[phase2]\n"), std::string::npos);
  EXPECT_NE(pretrain_->err.find("phase 1 NAO VAE: epoch 1/"), std::string::npos);
  EXPECT_NE(pretrain_->err.find("phase 2: 2048/4096 frames  L_p2 sampled "), std::string::npos);
  EXPECT_EQ(pretrain_->err.find('\r'), std::string::npos);
  // an existing folder is refused
  ExpectOneLineError(Teachbench("teachme pretrain --out " + models() + " --frames 2048"),
                     models() + ": already exists; pass --overwrite to replace it");
}

TEST_F(TeachMeCli, TeachPrintsTheUpdateTableWithAndWithoutTheSimulation) {
  ASSERT_EQ(pretrain_->code, 0) << pretrain_->err;
  const std::string args = "teachme teach --models " + models() +
                           " --teacher generated --frames 48 --update-every 16 --eval-frames 40 --json";
  const ExecResult r = Teachbench(args + " --out " + path("taught"));
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["updates"].size(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(j["updates"][i]["taught"], 16 * i);
    for (const char* k : {"L_p2", "L_p3", "teacher_error_rad", "wrist_yaw_error_rad"})
      EXPECT_TRUE(j["updates"][i][k].is_number()) << k;
  }
  const nlohmann::json m = nlohmann::json::parse(ReadFile(path("taught/teachme.json")));
  EXPECT_EQ(m["phase"], 3);
  EXPECT_EQ(m["frames_taught"], 48);
  EXPECT_EQ(m["phase3_updates"], 3);

  // the same session in the nao_teaching scene, recorded
  const ExecResult rec = Teachbench(args + " --frame-period 0.05 --record " + path("run"));
  ASSERT_EQ(rec.code, 0) << rec.err;
  const nlohmann::json k = nlohmann::json::parse(rec.out);
  EXPECT_EQ(k["updates"], j["updates"]);
  EXPECT_TRUE(fs::is_regular_file(path("run/meta.json")));

  // the teacher must be the scripted one
  ExpectOneLineError(Teachbench("teachme teach --models " + models() + " --teacher person --frames 8"),
                     "teachbench teachme teach: --teacher: expected \"generated\"");
  ExpectOneLineError(Teachbench(args + " --out " + path("taught")),
                     path("taught") + ": already exists; pass --overwrite to replace it");
}

TEST_F(TeachMeCli, FinetuneOnATaughtCsvAndEvaluate) {
  ASSERT_EQ(pretrain_->code, 0) << pretrain_->err;
  fs::create_directories(path("data/clips"));
  ASSERT_EQ(Teachbench("skeleton generate --motion saluting --frames 60 --subject 301 --clean --out " +
                       path("data/clips/s.skeleton") + " --teacher " + path("data/teacher.csv"))
                .code,
            0);
  // TAUGHT.csv from the teacher poses, the clip relative to the CSV
  std::istringstream teacher(ReadFile(path("data/teacher.csv")));
  std::string line, out = "clip,frame,LShoulderPitch,LShoulderRoll,LElbowYaw,LElbowRoll,LWristYaw,RShoulderPitch,"
                          "RShoulderRoll,RElbowYaw,RElbowRoll,RWristYaw\n";
  std::getline(teacher, line);
  int rows = 0;
  while (std::getline(teacher, line))
    if (!line.empty() && rows++ < 40) out += "clips/s.skeleton," + line + "\n";
  WriteFileAtomic(path("data/taught.csv"), out);
  const ExecResult r = Teachbench("teachme finetune --models " + models() + " --taught " + path("data/taught.csv") +
                                  " --out " + path("tuned") + " --update-every 16 --eval-frames 30 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames_taught"], 40);
  ASSERT_EQ(j["updates"].size(), 4u);  // 0, 16, 32, 40
  EXPECT_EQ(j["updates"][3]["taught"], 40);
  EXPECT_EQ(j["updates"][3]["update"]["frames"], 8);

  const ExecResult e = Teachbench("teachme evaluate --models " + path("tuned") + " --eval-frames 50 --json");
  ASSERT_EQ(e.code, 0) << e.err;
  const nlohmann::json ej = nlohmann::json::parse(e.out);
  EXPECT_EQ(ej["phase"], 3);
  EXPECT_EQ(ej["frames_taught"], 40);
  EXPECT_EQ(ej["evaluation"]["frames"], 100);
  EXPECT_TRUE(ej["evaluation"]["per_class"]["waving"]["teacher_error_rad"].is_number());
  const ExecResult c = Teachbench("teachme evaluate --models " + models() + " --clips " +
                                  path("data/clips/s.skeleton") + " --json");
  ASSERT_EQ(c.code, 0) << c.err;
  EXPECT_EQ(nlohmann::json::parse(c.out)["clips"][0]["frames"], 60);

  // a row naming a frame past the clip's end: the CSV and its line
  WriteFileAtomic(path("data/bad.csv"), out + "clips/s.skeleton,99,0,0,0,0,0,0,0,0,0,0\n");
  ExpectOneLineError(Teachbench("teachme finetune --models " + models() + " --taught " + path("data/bad.csv") +
                                " --out " + path("tuned2")),
                     path("data/bad.csv") + ": line 42: frame 99 is past the end of clips/s.skeleton");
  EXPECT_FALSE(fs::exists(path("tuned2")));
}

TEST_F(TeachMeCli, BrokenModelsAndSkeletonsNameTheFileAndPlace) {
  ASSERT_EQ(pretrain_->code, 0) << pretrain_->err;
  const std::string broken = path("broken");
  fs::copy(models(), broken, fs::copy_options::recursive);
  // a missing network file
  fs::remove(broken + "/policy.pt");
  ExpectOneLineError(Teachbench("teachme evaluate --models " + broken + " --eval-frames 5"), broken + "/policy.pt: ");
  fs::copy_file(models() + "/policy.pt", broken + "/policy.pt");
  // a policy whose shapes do not fit its architecture file
  fs::copy_file(models() + "/nao_vae.pt", broken + "/policy.pt", fs::copy_options::overwrite_existing);
  ExpectOneLineError(Teachbench("teachme evaluate --models " + broken + " --eval-frames 5"), broken + "/policy.pt: ");
  fs::copy_file(models() + "/policy.pt", broken + "/policy.pt", fs::copy_options::overwrite_existing);
  // a policy architecture that does not fit the skeleton latent
  nlohmann::json p = nlohmann::json::parse(ReadFile(models() + "/policy.json"));
  p["state_dim"] = 4;
  WriteFileAtomic(broken + "/policy.json", p.dump());
  ExpectOneLineError(Teachbench("teachme evaluate --models " + broken + " --eval-frames 5"), broken + "/policy.");
  fs::copy_file(models() + "/policy.json", broken + "/policy.json", fs::copy_options::overwrite_existing);
  // a manifest of a newer version
  nlohmann::json m = nlohmann::json::parse(ReadFile(models() + "/teachme.json"));
  m["version"] = 2;
  WriteFileAtomic(broken + "/teachme.json", m.dump());
  ExpectOneLineError(Teachbench("teachme teach --models " + broken + " --teacher generated --frames 8 --json"),
                     broken + "/teachme.json: line 1: version: this file is version 2, newer than this teachbench");
  // a truncated skeleton
  WriteFileAtomic(path("cut.skeleton"), "2\n1\n72057594037928000 0 1 2 1 2 0 0.1 0.1 2\n25\n0.1 0.2 3.0\n");
  ExpectOneLineError(Teachbench("teachme evaluate --models " + models() + " --clips " + path("cut.skeleton")),
                     path("cut.skeleton") + ": line ");
}

}  // namespace
}  // namespace tb
