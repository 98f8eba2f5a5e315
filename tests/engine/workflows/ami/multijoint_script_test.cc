// The bundled replay script of the multi-joint loop (assets/scripts/ami_multijoint.json)
// through the real runner: its sweep is the bundled fist-bump persons (the
// generator's own output), and a run's recorded cycles are the bundled rule
// base's inference, compounded within the bounds.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <regex>
#include <set>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/recording/recording.h"
#include "engine/runner/runner.h"
#include "engine/runner/script.h"
#include "engine/workflows/ami/fist_bump.h"
#include "engine/workflows/ami/fuzzy.h"
#include "engine/workflows/ami/joint_recording.h"
#include "engine/workflows/ami/multijoint_task.h"
#include "tests/common/temp_dir.h"
#include "tests/engine/learning/torch_skip.h"

namespace tb {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kScript = std::string(TB_ASSETS_DIR) + "/scripts/ami_multijoint.json";
const std::string kPersons = std::string(TB_ASSETS_DIR) + "/ami/fist_bump/";

// assets/ami/fist_bump holds files exactly as `teachbench ami fist-bump --out DIR` writes them.
TEST(AmiMultiJointScript, TheBundledPersonsAreTheGeneratorsOutput) {
  TempDir tmp;
  int n = 0;
  for (const auto& e : fs::directory_iterator(kPersons)) {
    const std::string name = e.path().filename().string();
    std::smatch m;
    ASSERT_TRUE(std::regex_match(name, m, std::regex(R"(subject_(\d\d)_(slow|normal|fast)\.csv)"))) << name;
    const int number = std::stoi(m[1]);
    ASSERT_GE(number, 1);
    ASSERT_LE(number, kFistBumpSubjects);
    const FistBumpSpeed speed = m[2] == "slow" ? FistBumpSpeed::kSlow : m[2] == "fast" ? FistBumpSpeed::kFast : FistBumpSpeed::kNormal;
    const std::string mine = tmp / name;
    SaveJointRecording(mine, GenerateFistBump(FistBumpSubjects(1)[size_t(number - 1)], speed));
    EXPECT_TRUE(ReadFile(mine) == ReadFile(e.path().string()))
        << name << " differs: rerun teachbench ami fist-bump --out DIR and copy it";
    ++n;
  }
  EXPECT_EQ(n, 9);
}

// The sweep: three test subjects, each at each speed, every file bundled.
TEST(AmiMultiJointScript, TheSweepIsEachClassOfThreeTestSubjects) {
  RegisterAmiMultiJointDriver();
  const std::vector<ReplayScript> runs = LoadReplayScript(kScript);
  ASSERT_EQ(runs.size(), 9u);
  std::set<std::string> persons;
  std::map<std::string, int> classes;
  for (const ReplayScript& s : runs) {
    ASSERT_EQ(s.sweep_values.size(), 1u);
    EXPECT_EQ(s.sweep_values[0].first, "driver.person");
    const std::string person = json::parse(s.sweep_values[0].second).get<std::string>();
    persons.insert(person);
    const std::string file = (fs::path(kScript).parent_path() / person).lexically_normal().string();
    EXPECT_TRUE(fs::is_regular_file(file)) << file;
    for (const char* c : {"_slow.csv", "_normal.csv", "_fast.csv"})
      if (person.size() > std::strlen(c) && person.compare(person.size() - std::strlen(c), std::string::npos, c) == 0)
        ++classes[c];
  }
  EXPECT_EQ(persons.size(), 9u);
  EXPECT_EQ(classes["_slow.csv"], 3);
  EXPECT_EQ(classes["_normal.csv"], 3);
  EXPECT_EQ(classes["_fast.csv"], 3);
}

// One sweep point through RunReplay: the cycles recorded in the ami_segments
// stream are the summary's; each step's factors are the bundled rules'
// inference at the recorded inputs (the engine on its own here), compounded
// and held within [0.5, 1.6]; a new reference per step.
TEST(AmiMultiJointScript, ASweepPointRecordsTheRulesFactorsWithinTheBounds) {
  TB_SKIP_WITHOUT_TORCH();
  RegisterAmiMultiJointDriver();
  const std::vector<ReplayScript> runs = LoadReplayScript(kScript);
  const auto it = std::find_if(runs.begin(), runs.end(), [](const ReplayScript& s) {
    return s.sweep_values.at(0).second.find("subject_12_normal.csv") != std::string::npos;
  });
  ASSERT_NE(it, runs.end());
  TempDir tmp;
  const ReplayResult r = RunReplay(*it, tmp.path());
  ASSERT_TRUE(r.status.ok()) << r.status.text();
  EXPECT_FALSE(r.diverged);
  const json s = json::parse(r.driver_summary);
  const json& segs = s["segments"];
  ASSERT_GE(segs.size(), 3u);  // 300 samples of a 60-sample bump
  const Recording rec = Recording::Open(r.dir);
  EXPECT_TRUE(rec.isComplete());
  const StreamData& stream = rec.data("ami_segments");
  ASSERT_EQ(stream.rows(), int64_t(segs.size()));
  const FuzzyEngine rules = FuzzyEngine::Load(std::string(TB_ASSETS_DIR) + "/ami/fuzzy_rules.json");
  double amp = 1.0, freq = 1.0;
  int stepped = 0;
  for (size_t i = 0; i < segs.size(); ++i) {
    const json& g = segs[i];
    const Eigen::Index row = Eigen::Index(i);
    EXPECT_DOUBLE_EQ(stream(row, 3), g["cost"].get<double>());
    EXPECT_DOUBLE_EQ(stream(row, 8), g["amplitude_total"].get<double>());
    EXPECT_GT(g["cost"].get<double>(), 0.0);
    EXPECT_GE(g["length"].get<int>(), 30);  // a whole bump, not a fragment
    const std::vector<double> out = rules.infer({g["fuzzy_cost"].get<double>(), g["range_ratio"].get<double>()});
    EXPECT_NEAR(g["amplitude"].get<double>(), out[0], 1e-12) << i;  // patience 1: every cycle steps
    EXPECT_NEAR(g["frequency"].get<double>(), out[1], 1e-12) << i;
    amp = std::clamp(amp * out[0], 0.5, 1.6);
    freq = std::clamp(freq * out[1], 0.5, 1.6);
    EXPECT_NEAR(g["amplitude_total"].get<double>(), amp, 1e-12) << i;
    EXPECT_NEAR(g["frequency_total"].get<double>(), freq, 1e-12) << i;
    for (const char* k : {"amplitude_total", "frequency_total"}) {
      EXPECT_GE(g[k].get<double>(), 0.5) << k;
      EXPECT_LE(g[k].get<double>(), 1.6) << k;
    }
    stepped += g["stepped"].get<bool>();
  }
  EXPECT_GE(stepped, 2);
  // a new reference starts when the robot's cycle ends (a later step may replace a pending one)
  EXPECT_GE(s["references"].get<int>(), 2);
  EXPECT_LE(s["references"].get<int>() - 1, stepped);
  EXPECT_EQ(rec.data("ami_references").rows(), int64_t(s["references"].get<int>() - 1));
}

}  // namespace
}  // namespace tb
