// `teachbench dmp run --json` through the real executable: the metrics shape,
// a recording written with --out, and user errors as exit code 2.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/common/exec.h"

namespace {

namespace fs = std::filesystem;

using RunResult = tb::testing_util::ExecResult;

RunResult Exec(const std::string& args) {
  return tb::testing_util::Exec(std::string(TB_TEACHBENCH_EXE) + " " + args);
}

TEST(DmpRunCli, JsonHasFourMotionsWithTheThesisColumns) {
  const fs::path rec = fs::temp_directory_path() / ("tb_tasks_cli_rec_" + std::to_string(::getpid()));
  fs::remove_all(rec);
  RunResult r = Exec("dmp run --tau 1.5 --json --out " + rec.string());
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"motions", "arm", "tau", "physics", "physics_steps", "sim_time_s", "wall_time_s",
                          "markers_wiped", "markers_total", "max_force_between_motions_N", "stepper", "solver"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j.size(), 12u);
  EXPECT_EQ(j["physics"], "full");
  // issue 24: who stepped it, and every contact solve counted
  EXPECT_EQ(j["stepper"], "joint_space");
  EXPECT_GT(j["solver"]["solves"].get<double>(), 1000.0);
  EXPECT_LE(j["solver"]["unconverged"].get<double>(), j["solver"]["solves"].get<double>());
  EXPECT_TRUE(j["solver"]["worst_residual"].is_number());
  EXPECT_EQ(j["tau"].get<double>(), 1.5);
  // 1 ms steps: the step count is the simulated time in ms
  EXPECT_NEAR(j["physics_steps"].get<double>(), j["sim_time_s"].get<double>() * 1000.0, 0.5);
  EXPECT_GT(j["wall_time_s"].get<double>(), 0.0);
  ASSERT_TRUE(j["motions"].is_array());
  ASSERT_EQ(j["motions"].size(), 4u);
  const char* names[] = {"descending 1", "ascending 1", "descending 2", "ascending 2"};
  double previous_cumulative = 0;
  for (size_t i = 0; i < 4; ++i) {
    const auto& m = j["motions"][i];
    EXPECT_EQ(m.size(), 8u);
    EXPECT_EQ(m["name"], names[i]);
    for (const char* key : {"mean_force_N", "max_force_N", "mean_speed_cm_s", "reward", "cumulative_reward",
                            "wiped_percent", "zone_max_force_N"})
      ASSERT_TRUE(m[key].is_number()) << key;
    EXPECT_GE(m["max_force_N"].get<double>(), m["mean_force_N"].get<double>());
    EXPECT_NEAR(m["cumulative_reward"].get<double>(), previous_cumulative + m["reward"].get<double>(), 1e-6);
    previous_cumulative = m["cumulative_reward"].get<double>();
    EXPECT_GT(m["mean_speed_cm_s"].get<double>(), 1.0);
    EXPECT_EQ(m["zone_max_force_N"].get<double>(), 0.0);  // no zones given
  }
  EXPECT_TRUE(fs::exists(rec / "meta.json"));
  EXPECT_TRUE(fs::exists(rec / "markers.jsonl"));
  {
    // the recording says who stepped it and how the solves went
    std::FILE* f = std::fopen((rec / "meta.json").c_str(), "r");
    ASSERT_NE(f, nullptr);
    std::string meta;
    char buf[4096];
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) meta.append(buf, n);
    std::fclose(f);
    const nlohmann::json m = nlohmann::json::parse(meta);
    EXPECT_EQ(m["attributes"]["stepper"], "joint_space") << meta;
    EXPECT_NE(m["attributes"]["solver"].get<std::string>().find("\"solves\""), std::string::npos) << meta;
  }
  fs::remove_all(rec);
}

TEST(DmpRunCli, PreviewPhysicsRunsTheSameMotions) {
  RunResult r = Exec("dmp run --physics preview --json");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["physics"], "preview");
  ASSERT_EQ(j["motions"].size(), 4u);
  for (const auto& m : j["motions"]) EXPECT_GT(m["max_force_N"].get<double>(), 1.0) << m["name"];
  r = Exec("dmp run --physics fast");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--physics"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("full or preview"), std::string::npos) << r.err;
}

TEST(DmpRunCli, BadArmIsAUserError) {
  RunResult r = Exec("dmp run --arm bent");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--arm"), std::string::npos) << r.err;
  r = Exec("dmp run --zones /no/such/zones.json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/no/such/zones.json"), std::string::npos) << r.err;
}

// Found by hostile-input testing: these ran for minutes and grew without bound
// (bases 1e9, tau 1e308) or were ignored (NaN stiffness). The caps are the
// session and script files' own; each is refused before anything runs.
TEST(DmpRunCli, HugeAndNonFiniteNumbersAreExit2BeforeAnythingRuns) {
  const std::pair<const char*, const char*> cases[] = {
      {"dmp run --bases 1000000000", "--bases: must be a whole number from 1 to 1000"},
      {"dmp run --tau 1e308", "teachbench dmp run: --tau: must be in (0, 100]"},
      // the sweep's own option, not the run it makes (was "teachbench dmp run: --tau")
      {"dmp sweep --taus 1e308", "teachbench dmp sweep: --taus: must be in (0, 100]"},
      {"dmp sweep --taus 2,-1", "teachbench dmp sweep: --taus: must be in (0, 100]"},
      {"dmp sweep --arms straight,bent", "teachbench dmp sweep: --arms: expected straight or flexed, got 'bent'"},
      {"dmp run --skin-stiffness nan", "--skin-stiffness: must be a stiffness in [0, 1e9] N/m"},
  };
  for (const auto& [args, message] : cases) {
    RunResult r = Exec(args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << args << ": " << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << args << ": one line: " << r.err;
  }
}

}  // namespace
