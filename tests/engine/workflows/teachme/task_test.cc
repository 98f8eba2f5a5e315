// The TeachMe Task in the nao_teaching scene through the one runner: it gives
// the same update table as the teaching loop without a simulation (bit for
// bit, although its updates run on a worker thread while the frames go on),
// records one row per taught frame, the robot follows the teacher's frames,
// and bad driver keys name the script and key.
#include "engine/workflows/teachme/task.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/recording/recording.h"
#include "engine/workflows/workflows.h"
#include "tests/common/temp_dir.h"
#include "tests/engine/workflows/teachme/teachme_test_util.h"

namespace tb {
namespace {

TeachMeTeachConfig SmallConfig(const std::string& models) {
  TeachMeTeachConfig c;
  c.models_dir = models;
  c.frames = 40;
  c.update_every = 16;
  c.eval_frames = 100;
  c.frame_period_s = 0.2;
  c.seed = 2;
  return c;
}

TEST(TeachMeTask, ScriptRunEqualsTheLoopWithoutSimulation) {
  TB_SKIP_WITHOUT_TORCH_TEACHME();
  TempDir tmp;
  SaveTeachMeModels(SmallModels(), tmp / "models", false);
  TeachMeTeachConfig c = SmallConfig(tmp / "models");
  c.models_out = tmp / "taught";
  const ReplayScript script = TeachMeTeachRunScript(c);
  EXPECT_EQ(script.driver_type, "teachme_teach");
  const ReplayResult r = RunScript(script, tmp / "run");
  ASSERT_TRUE(r.status.ok()) << r.status.text();
  EXPECT_NEAR(r.sim_time_s, 40 * 0.2, 0.01);

  TeachMeTeachConfig d = SmallConfig(tmp / "models");
  TeachMeTeachSetup setup = MakeTeachMeTeachSetup(d);
  const TeachMeTeachResult direct = RunTeachMeTeachDirect(setup);
  const nlohmann::json task = nlohmann::json::parse(r.driver_summary);
  EXPECT_EQ(task["updates"], nlohmann::json::parse(TeachUpdatesToJson(direct.updates))["updates"]);
  ASSERT_EQ(task["updates"].size(), 4u);  // 0, 16, 32, 40
  EXPECT_EQ(task["updates"][3]["taught"], 40);
  // the models the task wrote are the direct loop's
  const TeachMeModels saved = LoadTeachMeModels(tmp / "taught");
  const Eigen::MatrixXd x = setup.frames->features.topRows(5);
  EXPECT_EQ(saved.predict(x), direct.models->predict(x));
  EXPECT_EQ(saved.manifest.phase, 3);
  EXPECT_EQ(saved.manifest.frames_taught, 40);

  const Recording rec = Recording::Open(r.dir);
  EXPECT_TRUE(rec.isComplete());
  const StreamData& s = rec.data("teachme");
  ASSERT_EQ(s.rows(), 40);
  ASSERT_EQ(s.cols(), kTeachMeStreamColumns);
  for (int i = 0; i < 40; ++i) {
    EXPECT_EQ(s(i, 1), i);
    EXPECT_NEAR(s(i, 0), 0.2 * i, 0.0011);
    EXPECT_GE(s(i, 3), 0.0);
    EXPECT_LE(s(i, 3), 1.0);
  }
  // the robot reaches each frame's teacher pose before the next frame: joint
  // positions just before frame i+1 starts against frame i's pose
  const StreamData& q = rec.data("joint_positions.nao");
  const StreamData& t = rec.data("time");
  const SkeletonFrameSet& f = *setup.frames;
  const StreamInfo& qi = rec.stream(rec.findStream("joint_positions.nao"));
  std::array<int, kNaoArmJointCount> col{};
  for (int j = 0; j < kNaoArmJointCount; ++j) {
    col[size_t(j)] = int(std::find(qi.columns.begin(), qi.columns.end(), kNaoArmJointNames[size_t(j)]) - qi.columns.begin());
    ASSERT_LT(col[size_t(j)], int(qi.columns.size())) << kNaoArmJointNames[size_t(j)];
  }
  int checked = 0;
  for (int i = 5; i < 40; i += 7) {
    int row = -1;
    for (int k = 0; k < t.rows(); ++k)
      if (t(k, 0) < 0.2 * (i + 1) - 0.005) row = k;
    ASSERT_GE(row, 0);
    double worst = 0.0;
    for (int j = 0; j < kNaoArmJointCount; ++j) worst = std::max(worst, std::abs(q(row, col[size_t(j)]) - f.teacher(i, j)));
    EXPECT_LT(worst, 0.05) << "frame " << i;
    ++checked;
  }
  EXPECT_EQ(checked, 5);
  int applied = 0;
  for (const Marker& m : rec.markers()) applied += m.text.rfind("policy update ", 0) == 0 && m.text.find("applied") != std::string::npos;
  EXPECT_EQ(applied, 2);  // the updates at 16 and 32; the last one after the last frame
}

std::string ScriptFile(const TempDir& tmp, const std::string& extra) {
  const std::string path = tmp / "teach.json";
  std::ofstream(path) << R"({"version": 1, "scene": "nao_teaching", "timestep": 0.001,
    "driver": {"type": "teachme_teach")" << extra << R"(}, "record": ["time", "markers"]})";
  return path;
}

TEST(TeachMeTask, BadKeysNameTheScriptAndKey) {
  TB_SKIP_WITHOUT_TORCH_TEACHME();
  RegisterWorkflows();
  TempDir tmp;
  SaveTeachMeModels(SmallModels(), tmp / "models", false);
  auto error = [&](const std::string& extra) {
    try {
      LoadReplayScript(ScriptFile(tmp, extra));
    } catch (const UserError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string file = tmp / "teach.json";
  EXPECT_EQ(error(""), file + ": line 2: driver.models: missing; add \"models\": \"...\"");
  EXPECT_NE(error(R"(, "models": "models", "frames": 0)").find(": driver.frames: "), std::string::npos);
  EXPECT_NE(error(R"(, "models": "models", "teacher": "person")").find(": driver.teacher: "), std::string::npos);
  EXPECT_NE(error(R"(, "models": "models", "update_every": 6.5)").find(": driver.update_every: "), std::string::npos);
  EXPECT_NE(error(R"(, "models": "models", "motions": "dancing")").find(": driver.motions: "), std::string::npos);
  EXPECT_NE(error(R"(, "models": "nowhere")").find(": driver.models: no such model folder"), std::string::npos);
  EXPECT_NE(error(R"(, "models": "models", "framez": 3)").find("driver.framez"), std::string::npos);
  // a model folder of a newer version: the manifest's file and key
  nlohmann::json m = nlohmann::json::parse(ReadFile(tmp / "models/teachme.json"));
  m["version"] = 5;
  WriteFileAtomic(tmp / "models/teachme.json", m.dump());
  EXPECT_NE(error(R"(, "models": "models")").find(tmp / "models/teachme.json: line 1: version: "), std::string::npos);
}

}  // namespace
}  // namespace tb
