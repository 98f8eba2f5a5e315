// The "dmp_bed_bathing" replay driver: a script runs the bed bathing workflow headless and
// gives the same metrics as `dmp run` with the same options, ends when the
// last motion finishes, records the reward stream and the motion markers, and
// refuses bad keys with the script's file and key.
#include "engine/workflows/bed_bathing/task.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/recording/recording.h"
#include "engine/runner/runner.h"
#include "engine/scene/scene.h"
#include "tests/common/line_of.h"
#include "tests/common/read_counter.h"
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
  EXPECT_TRUE(r.status.ok()) << r.status.text();

  BedBathingRunOptions o;
  o.scene = "bed_bathing_flexed";
  o.tau_scale = 1.5;
  o.force_limit_N = 12;
  const BedBathingResult direct = RunBedBathing(o);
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

// Copies of the bundled demo, pairs and zones, so a test can count their
// reads and delete them.
struct Inputs {
  explicit Inputs(const TempDir& tmp)
      : demo(tmp / "demo.csv"), pairs(tmp / "pairs.json"), zones(tmp / "zones.json") {
    std::filesystem::copy_file(BundledWipeDemoPath(), demo);
    std::filesystem::copy_file(BundledWipePairsPath(), pairs);
    std::filesystem::copy_file(std::string(TB_ASSETS_DIR) + "/zones/elbow_10cm.json", zones);
  }
  std::string demo, pairs, zones;
};

// Parameters take one trip: `dmp run` reads each file once (it read the
// demo, pairs and zones three times: the script's check, the run's task, the
// task's attach; the scene twice; and a session's pairs twice per load).
TEST(BedBathingRun, EachFileIsReadOncePerRun) {
  TempDir tmp;
  const Inputs in(tmp);
  BedBathingRunOptions o;
  o.tau_scale = 3.0;
  o.demo_path = in.demo;
  o.pairs_path = in.pairs;
  o.zones_path = in.zones;
  o.physics = BedBathingPhysics::kPreview;  // the reads are the same; the run is shorter
  o.recording_dir = tmp / "rec";
  {
    ReadCounter reads;
    ASSERT_TRUE(RunBedBathing(o).outcome.ok());
    for (const std::string& f : {in.demo, in.pairs, in.zones, ResolveScenePath("bed_bathing")})
      EXPECT_EQ(reads.of(f), 1) << f;
  }
  // a session: the session file, its demo and (the bundled demo's stroke times) the bundled pairs
  BedBathingSession s;
  s.demo_path = "";
  s.plan.tau_scale = 3.0;
  const WipePairsFile bundled = LoadWipePairs(BundledWipePairsPath());
  s.motions = bundled.straight;
  s.descending = bundled.descending;
  s.ascending = bundled.ascending;
  SaveBedBathingSession(tmp / "s.json", s);
  BedBathingRunOptions w;
  w.session_path = tmp / "s.json";
  w.scene.clear();  // the session's
  w.physics = BedBathingPhysics::kPreview;
  ReadCounter reads;
  ASSERT_TRUE(RunBedBathing(w).outcome.ok());
  for (const std::string& f :
       {tmp / "s.json", BundledWipeDemoPath(), BundledWipePairsPath(), ResolveScenePath("bed_bathing")})
    EXPECT_EQ(reads.of(f), 1) << f;
}

// The same from the other side: once its task is built, a run needs none of
// the files again (deleted, the run still writes its recording), from `dmp
// run`'s built-in script and from a replay script alike.
TEST(BedBathingRun, AFileDeletedAfterTheTaskIsBuiltIsNotNeeded) {
  RegisterBedBathingReplayDriver();
  TempDir tmp;
  {
    const Inputs in(tmp);
    BedBathingRunOptions o;
    o.tau_scale = 3.0;
    o.demo_path = in.demo;
    o.pairs_path = in.pairs;
    o.zones_path = in.zones;
    o.physics = BedBathingPhysics::kPreview;
    const ReplayScript script = BedBathingRunScript(o);
    for (const std::string& f : {in.demo, in.pairs, in.zones}) std::filesystem::remove(f);
    const ReplayResult r = RunScript(script, tmp / "cli");
    EXPECT_TRUE(r.status.ok()) << r.status.text();
    EXPECT_TRUE(Recording::Open(tmp / "cli").isComplete());
  }
  const Inputs in(tmp);
  const std::vector<ReplayScript> runs = LoadReplayScript(
      Script(tmp, R"(, "tau": 3, "physics": "preview", "demo": "demo.csv", "pairs": "pairs.json", "zones": "zones.json")"));
  ASSERT_EQ(runs.size(), 1u);
  for (const std::string& f : {in.demo, in.pairs, in.zones}) std::filesystem::remove(f);
  const ReplayResult r = RunScript(runs[0], tmp / "script");
  EXPECT_TRUE(r.status.ok()) << r.status.text();
}

// A value is named by where it came from: the script's key (with its line),
// the command's option; a file's error by the key or option that named it.
TEST(BedBathingRun, MessagesNameTheKeyOrOptionTheValueCameFrom) {
  RegisterBedBathingReplayDriver();
  TempDir tmp;
  const std::string script = Script(tmp, R"(, "tau": 1e308)");
  try {
    LoadReplayScript(script);
    ADD_FAILURE() << "tau 1e308 accepted";
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()), script + ": " + LineOf(ReadFile(script), "\"tau\"") +
                                         ": driver.tau: must be in (0, 100]: each DMP runs tau x its demonstrated "
                                         "duration, got 1e+308");
  }
  BedBathingRunOptions o;
  o.tau_scale = 1e308;
  try {
    RunBedBathing(o);
    ADD_FAILURE() << "tau 1e308 accepted";
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("teachbench dmp run: --tau: must be in (0, 100]", 0), 0u) << e.what();
  }
  o.tau_scale = 2;
  o.demo_path = tmp / "none.csv";
  try {
    RunBedBathing(o);
    ADD_FAILURE() << "a missing demo accepted";
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()), tmp / "none.csv" + ": cannot open: file does not exist or is not readable (named by "
                                                        "teachbench dmp run: --demo)");
  }
}

}  // namespace
}  // namespace tb
