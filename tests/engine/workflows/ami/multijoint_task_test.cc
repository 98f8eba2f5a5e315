#include "engine/workflows/ami/multijoint_task.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/scene/scene.h"
#include "engine/workflows/ami/fist_bump.h"
#include "engine/workflows/ami/fuzzy.h"
#include "engine/workflows/ami/gru_generator.h"
#include "engine/workflows/ami/people.h"
#include "tests/common/temp_dir.h"
#include "tests/engine/learning/torch_skip.h"

namespace tb {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A quickly trained small generator (its references are rough; the loop's
// mechanics do not depend on their quality) and a generated test subject.
struct Fixture {
  TempDir tmp;
  std::string model, person;
  Fixture() {
    AmiGruTrainOptions o;
    o.epochs = 2;
    o.batch = 27;
    o.gru_layers = 2;
    o.gru_hidden = 16;
    o.dense_hidden = 16;
    TrainAmiGru(FistBumpTrainingSet({1}), o).save(tmp / "gru");
    model = tmp / "gru";
    JointRecording p = GenerateFistBump(FistBumpSubjects()[11], FistBumpSpeed::kNormal, 1.0, 1.0, 300);
    person = tmp / "person.csv";
    SaveJointRecording(person, p);
  }
  AmiMultiJointRunOptions options(const std::string& out) const {
    AmiMultiJointRunOptions o;
    o.model = model;
    o.person_path = person;
    o.recording_dir = out;
    return o;
  }
};

std::set<std::string> StreamFiles(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != "meta.json" && e.path().filename() != "summary.json")
      names.insert(e.path().filename().string());
  return names;
}

// Each complete person cycle's factors are the rule base's inference at the
// recorded inputs (computed here with the engine on its own), and they compound
// step by step: a cost far under the class average (a huge class average)
// makes every step larger and slower until the bounds hold.
TEST(AmiMultiJoint, ALowCostRaisesTheDifficultyStepByStep) {
  TB_SKIP_WITHOUT_TORCH();
  Fixture f;
  AmiMultiJointRunOptions o = f.options(f.tmp / "easy");
  o.class_average = 1e6;  // every cost reads as very low
  const AmiMultiJointRunResult r = RunAmiMultiJoint(o);
  ASSERT_TRUE(r.status.ok()) << r.status.text();
  const json s = json::parse(r.summary_json);
  const FuzzyEngine rules = FuzzyEngine::Load(AssetsDir() + "/ami/fuzzy_rules.json");
  ASSERT_GE(s["segments"].size(), 3u);
  double amp = 1.0, freq = 1.0;
  for (const json& g : s["segments"]) {
    const std::vector<double> out = rules.infer({g["fuzzy_cost"].get<double>(), g["range_ratio"].get<double>()});
    EXPECT_NEAR(g["amplitude"].get<double>(), out[0], 1e-12);
    EXPECT_NEAR(g["frequency"].get<double>(), out[1], 1e-12);
    EXPECT_GT(out[0], 1.1);  // larger
    EXPECT_LT(out[1], 0.9);  // slower
    amp = std::clamp(amp * out[0], 0.5, 1.6);
    freq = std::clamp(freq * out[1], 0.5, 1.6);
    EXPECT_NEAR(g["amplitude_total"].get<double>(), amp, 1e-12);
    EXPECT_NEAR(g["frequency_total"].get<double>(), freq, 1e-12);
  }
  EXPECT_DOUBLE_EQ(s["final"]["amplitude"].get<double>(), 1.6);
  EXPECT_DOUBLE_EQ(s["final"]["frequency"].get<double>(), 0.5);
  EXPECT_GE(s["references"].get<int>(), 2);
  // slower: the last reference's cycle is longer than the first's 60-ish
  EXPECT_GT(s["reference_cycle_samples"].get<int>(), 90);
  const std::set<std::string> files = StreamFiles(r.dir);
  EXPECT_TRUE(files.count("ami_multijoint.bin") && files.count("ami_segments.bin") && files.count("ami_references.bin") &&
              files.count("joint_targets.zeno.bin") && files.count("markers.jsonl"));
  EXPECT_NE(ReadFile(r.dir + "/markers.jsonl").find("reference 2: amplitude x"), std::string::npos);
}

TEST(AmiMultiJoint, AHighCostMakesItEasierAndTheScriptRecordsTheSame) {
  TB_SKIP_WITHOUT_TORCH();
  Fixture f;
  AmiMultiJointRunOptions o = f.options(f.tmp / "direct");
  o.class_average = 1e-3;  // every cost reads as very high
  o.patience = 2;
  const AmiMultiJointRunResult direct = RunAmiMultiJoint(o);
  ASSERT_TRUE(direct.status.ok()) << direct.status.text();
  const json s = json::parse(direct.summary_json);
  int stepped = 0;
  for (const json& g : s["segments"]) stepped += g["stepped"].get<bool>();
  EXPECT_EQ(stepped, int(s["segments"].size()) / 2);  // one step per two cycles
  EXPECT_LT(s["final"]["amplitude"].get<double>(), 0.9);
  EXPECT_GT(s["final"]["frequency"].get<double>(), 1.1);
  // a replay script with the same driver block writes the same streams
  const ReplayScript script = AmiMultiJointRunScript(o);
  const ReplayResult r = RunReplay(script, f.tmp / "replay");
  ASSERT_TRUE(r.status.ok()) << r.status.text();
  const std::set<std::string> a = StreamFiles(direct.dir), b = StreamFiles(r.dir);
  EXPECT_EQ(a, b);
  for (const std::string& file : a) EXPECT_EQ(ReadFile(direct.dir + "/" + file), ReadFile(r.dir + "/" + file)) << file;
}

TEST(AmiMultiJoint, BadInputNamesTheFileAndKey) {
  TB_SKIP_WITHOUT_TORCH();
  Fixture f;
  RegisterAmiMultiJointDriver();
  auto expectError = [](const std::function<void()>& fn, const std::string& part) {
    try {
      fn();
      ADD_FAILURE() << "no error; expected " << part;
    } catch (const UserError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  auto script = [&](const std::string& extra) {
    const std::string path = f.tmp / "s.json";
    std::ofstream(path) << R"({"version": 1, "scene": "zeno_ami", "duration_s": 1, "driver": {"type": "ami_multijoint", "model": ")"
                        << f.model << R"(", "person": ")" << f.person << "\"" << extra << "}}";
    return path;
  };
  expectError([&] { LoadReplayScript(script(R"(, "patience": 0)")); }, "driver.patience");
  expectError([&] { LoadReplayScript(script(R"(, "amplitude_min": 2)")); }, "driver.amplitude_min");
  expectError([&] { LoadReplayScript(script(R"(, "speed": 2)")); }, "speed");
  const std::string bad = f.tmp / "bad.csv";
  std::ofstream(bad) << "t,shoulder_alpha\n0,1\n0.022,2\n";
  expectError(
      [&] {
        AmiMultiJointRunOptions o = f.options("");
        o.person_path = bad;
        RunAmiMultiJoint(o);
      },
      "bad.csv: line 1: no column 'shoulder_beta'");
  expectError(
      [&] {
        AmiMultiJointRunOptions o = f.options("");
        o.model = f.tmp / "nothing";
        RunAmiMultiJoint(o);
      },
      "nothing.generator.json");
  expectError(
      [&] {
        AmiMultiJointRunOptions o = f.options("");
        o.scene = "baxter_ami";
        RunAmiMultiJoint(o);
      },
      "has no joint 'shoulder_alpha'");
}

}  // namespace
}  // namespace tb
