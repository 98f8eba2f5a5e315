// One runner, one recorder: `teachbench dmp run --out` (RunBedBathing, a
// built-in script) and a replay script with the same driver settings and the
// bundled script's record block write the same stream files, byte for byte;
// only meta.json (times, origin) and summary.json (wall time) differ.
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/runner/runner.h"
#include "engine/workflows/bed_bathing/task.h"
#include "tests/common/temp_dir.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

// Every file of a run folder but meta.json and summary.json, by name.
std::set<std::string> StreamFiles(const std::string& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != "meta.json" && e.path().filename() != "summary.json")
      names.insert(e.path().filename().string());
  return names;
}

TEST(SameRecording, DmpRunAndAOneRunScriptWriteTheSameStreamFiles) {
  RegisterBedBathingReplayDriver();
  TempDir tmp;
  BedBathingRunOptions o;
  o.scene = "bed_bathing_flexed";
  o.tau_scale = 1.5;
  o.zones_path = std::string(TB_ASSETS_DIR) + "/zones/elbow_10cm.json";
  o.recording_dir = tmp / "dmp_run";
  const BedBathingResult direct = RunBedBathing(o);
  ASSERT_TRUE(direct.outcome.ok()) << direct.outcome.text();

  // the bundled workflow-B script's layout, one point, the same driver settings
  const std::string script = tmp / "wipe.json";
  std::ofstream(script) << R"({"version": 1, "scene": "bed_bathing_flexed", "timestep": 0.001,
    "driver": {"type": "dmp_bed_bathing", "tau": 1.5, "zones": ")" << o.zones_path << R"("},
    "record": ["time", "joint_positions", "joint_targets", "link_poses", "contact_forces", "markers"],
    "record_every_steps": 10, "links": ["sawyer/tool_cloth"],
    "contact_pairs": [["tool", "person"], ["robot", "person"]]})";
  const std::vector<ReplayScript> runs = LoadReplayScript(script);
  ASSERT_EQ(runs.size(), 1u);
  const ReplayResult r = RunReplay(runs[0], tmp / "replay");
  ASSERT_TRUE(r.status.ok()) << r.status.text();

  const std::set<std::string> a = StreamFiles(o.recording_dir), b = StreamFiles(r.dir);
  EXPECT_EQ(a, b);
  EXPECT_TRUE(a.count("bed_bathing.bin") && a.count("reward.bin") && a.count("markers.jsonl") &&
              a.count("joint_positions.sawyer.bin") && a.count("link_poses.bin") && a.count("contact_forces.bin"));
  for (const std::string& f : a) EXPECT_EQ(ReadFile(o.recording_dir + "/" + f), ReadFile(r.dir + "/" + f)) << f;
  // meta.json says who started each
  EXPECT_NE(ReadFile(o.recording_dir + "/meta.json").find("\"origin\": \"dmp run\""), std::string::npos);
  EXPECT_NE(ReadFile(r.dir + "/meta.json").find("\"origin\": \"replay\""), std::string::npos);
}

}  // namespace
}  // namespace tb
