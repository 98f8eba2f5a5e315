// The "dmp_bed_bathing" replay driver: a script runs the bed bathing workflow headless and
// gives the same metrics as `dmp run` with the same options, ends when the
// last motion finishes, records the reward stream and the motion markers, and
// refuses bad keys with the script's file and key.
#include "engine/workflows/bed_bathing/task.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/recording/recording.h"
#include "engine/runner/runner.h"
#include "tests/common/temp_dir.h"

namespace tb {
namespace {

std::string Script(const TempDir& tmp, const std::string& driver_extra, const std::string& scene = "bed_bathing") {
  const std::string path = tmp / "wipe.json";
  std::ofstream(path) << R"({"version": 1, "scene": ")" << scene << R"(", "timestep": 0.001,
    "driver": {"type": "dmp_bed_bathing")" << driver_extra << R"(},
    "record": ["time", "joint_positions", "contact_forces", "markers"], "record_every_steps": 10})";
  return path;
}

TEST(BedBathingDriver, ScriptRunMatchesDmpRunAndEndsWithTheLastMotion) {
  RegisterBedBathingReplayDriver();
  TempDir tmp;
  const std::vector<ReplayScript> runs = LoadReplayScript(Script(tmp, R"(, "tau": 1.5, "force_limit_N": 12)", "bed_bathing_flexed"));
  ASSERT_EQ(runs.size(), 1u);
  const ReplayResult r = RunReplay(runs[0], tmp / "out");
  EXPECT_EQ(r.status, "ok");

  BedBathingRunOptions o;
  o.scene = "bed_bathing_flexed";
  o.tau_scale = 1.5;
  o.force_limit_N = 12;
  const BedBathingRunResult direct = RunBedBathing(o);
  const nlohmann::json d = nlohmann::json::parse(r.driver_summary);
  ASSERT_EQ(d["motions"].size(), 4u);
  ASSERT_EQ(direct.motions.size(), 4u);
  for (size_t m = 0; m < 4; ++m) {
    EXPECT_EQ(d["motions"][m]["name"], direct.motions[m].name);
    EXPECT_DOUBLE_EQ(d["motions"][m]["max_force_N"].get<double>(), direct.motions[m].max_force_N);
    EXPECT_DOUBLE_EQ(d["motions"][m]["cumulative_reward"].get<double>(), direct.motions[m].cumulative_reward);
  }
  EXPECT_EQ(d["phase"], "done");
  EXPECT_EQ(d["markers_wiped"].get<int>(), direct.markers_wiped);
  // ended by the task when the last motion finished, on the same physics
  // step as the direct run (counts of simulated steps, not clock time): the
  // script leaves the length to the task (no duration_s, no second estimate)
  EXPECT_EQ(r.steps, direct.physics_steps);
  EXPECT_EQ(runs[0].duration_s, 0.0);

  const Recording rec = Recording::Open(r.dir);
  EXPECT_TRUE(rec.isComplete());
  int task_steps = 0;
  for (const MotionMetrics& m : direct.motions) task_steps += m.task_steps;
  EXPECT_EQ(rec.data("reward").rows(), task_steps);
  EXPECT_GE(rec.findStream("bed_bathing"), 0);
  int motion_markers = 0;
  for (const Marker& m : rec.markers()) motion_markers += m.text.rfind("motion ", 0) == 0;
  EXPECT_EQ(motion_markers, 8);
  // summary.json carries the metrics, and a worker's summary parses back with them
  const ReplayResult back = ReplayResultFromJson(ReplayResultToJson(r));
  EXPECT_EQ(nlohmann::json::parse(back.driver_summary), d);
}

TEST(BedBathingDriver, BadKeysNameTheScriptAndKey) {
  RegisterBedBathingReplayDriver();
  TempDir tmp;
  auto error = [&](const std::string& extra) {
    try {
      LoadReplayScript(Script(tmp, extra));
    } catch (const UserError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error(R"(, "tau": -1)").find("driver.tau"), std::string::npos);
  EXPECT_NE(error(R"(, "forcing": "fourier")").find("driver.forcing"), std::string::npos);
  EXPECT_NE(error(R"(, "bases": 2.5)").find("driver.bases"), std::string::npos);
  EXPECT_NE(error(R"(, "zones": "missing.json")").find("driver.zones"), std::string::npos);
  EXPECT_NE(error(R"(, "taux": 2)").find("driver.taux"), std::string::npos);
  EXPECT_NE(error(R"(, "force_limit_N": 0)").find("driver.force_limit_N"), std::string::npos);
  EXPECT_NE(error(R"(, "physics": "warp")").find("driver.physics"), std::string::npos);
  EXPECT_NE(error(R"(, "physics": 2)").find("driver.physics"), std::string::npos);
  EXPECT_EQ(error(R"(, "physics": "preview")"), "");
}

}  // namespace
}  // namespace tb
