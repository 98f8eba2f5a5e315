// Replay scripts: parsing, sweep expansion and the one-line errors for bad input.
#include "engine/runner/script.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/runner/runner.h"
#include "tests/common/line_of.h"
#include "tests/engine/runner/test_util.h"

namespace tb {
namespace {

using ::testing::HasSubstr;

std::string ErrorOf(const std::string& path) {
  try {
    LoadReplayScript(path);
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error for " << path;
  return "";
}

TEST(ScriptTest, BundledJointReplayLoads) {
  std::vector<ReplayScript> runs = LoadReplayScript(std::string(TB_ASSETS_DIR) + "/scripts/joint_replay.json");
  ASSERT_EQ(runs.size(), 1u);
  const ReplayScript& s = runs[0];
  EXPECT_EQ(s.name, "joint_replay");
  EXPECT_EQ(s.runName(), "joint_replay-0");
  EXPECT_EQ(s.driver_type, "joint_trajectory");
  EXPECT_DOUBLE_EQ(s.duration_s, 10.0);
  EXPECT_DOUBLE_EQ(s.timestep, 0.001);
  EXPECT_THAT(s.scene_path, HasSubstr("bed_bathing.json"));
  ASSERT_EQ(s.exports.size(), 1u);
  EXPECT_EQ(s.exports[0].format, ExportFormat::kCsv);
}

TEST(ScriptTest, SweepExpandsToOneRunPerValueWithTheValueApplied) {
  std::vector<ReplayScript> runs = LoadReplayScript(std::string(TB_ASSETS_DIR) + "/scripts/sweep_time_scale.json");
  ASSERT_EQ(runs.size(), 3u);
  const double scales[] = {1.5, 2, 3};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(runs[size_t(i)].sweep_index, i);
    EXPECT_EQ(runs[size_t(i)].runName(), "sweep_time_scale-" + std::to_string(i));
    ASSERT_EQ(runs[size_t(i)].sweep_values.size(), 1u);
    EXPECT_EQ(runs[size_t(i)].sweep_values[0].first, "driver.time_scale");
    // no duration_s: the trajectory's length (10.010 s, last CSV row) times the scale
    EXPECT_NEAR(runs[size_t(i)].duration_s, 10.010 * scales[i], 1e-9);
    EXPECT_DOUBLE_EQ(runs[size_t(i)].makeTask()->duration(), 10.010 * scales[i]);
  }
}

TEST(ScriptTest, SweepIsTheCartesianProductLastKeyFastest) {
  TempDir tmp;
  std::string p = WriteText(tmp / "grid.json",
                            ScriptText(WaveDriver(), 1.0, ", \"sweep\": {\"driver.time_scale\": [1, 2], \"seed\": [5, 6, 7]}"));
  std::vector<ReplayScript> runs = LoadReplayScript(p);
  ASSERT_EQ(runs.size(), 6u);
  EXPECT_EQ(runs[0].seed, 5u);
  EXPECT_EQ(runs[1].seed, 6u);
  EXPECT_EQ(runs[2].seed, 7u);
  EXPECT_EQ(runs[3].seed, 5u);
  EXPECT_EQ(runs[3].sweep_values[0].second, "2");
}

// "stepper" (issue 24): auto when absent, one of the three names, else a clear error.
TEST(ScriptTest, StepperIsReadAndAnUnknownOneIsRefused) {
  TempDir tmp;
  std::string p = WriteText(tmp / "s.json", ScriptText(WaveDriver(), 1.0));
  EXPECT_EQ(LoadReplayScript(p).at(0).stepper, Stepper::kAuto);
  p = WriteText(tmp / "o.json", ScriptText(WaveDriver(), 1.0, ", \"stepper\": \"ode\""));
  EXPECT_EQ(LoadReplayScript(p).at(0).stepper, Stepper::kOde);
  p = WriteText(tmp / "b.json", ScriptText(WaveDriver(), 1.0, ", \"stepper\": \"featherstone\""));
  EXPECT_THAT(ErrorOf(p), HasSubstr("stepper: unknown stepper 'featherstone' (expected auto, joint_space or ode)"));
}

TEST(ScriptTest, UnknownKeyNamesFileKeyAndKnownKeys) {
  TempDir tmp;
  std::string p = WriteText(tmp / "s.json", ScriptText(WaveDriver(), 1.0, ", \"durations\": 3"));
  EXPECT_EQ(ErrorOf(p), p + ": line 1: durations: unknown key; did you mean 'duration_s'? known keys here: format, "
                            "version, description, scene, seed, duration_s, timestep, stepper, driver, record, "
                            "record_every_steps, links, contact_pairs, export, sweep");
  p = WriteText(tmp / "d.json", ScriptText(WaveDriver(BundledCsv(), ", \"speed\": 2"), 1.0));
  EXPECT_THAT(ErrorOf(p), HasSubstr(p + ": line 1: driver.speed: unknown key; known keys here: "));
}

TEST(ScriptTest, WrongTypesNameTheKey) {
  TempDir tmp;
  // (the seed is replaced, not given twice: a duplicate key is an error of its own)
  std::string text = ScriptText(WaveDriver(), 1.0);
  text.replace(text.find("\"seed\": 0"), 9, "\"seed\": \"one\"");
  std::string p = WriteText(tmp / "s.json", text);
  EXPECT_EQ(ErrorOf(p), p + ": line 1: seed: expected a non-negative integer, got string \"one\"");
  p = WriteText(tmp / "dup.json", ScriptText(WaveDriver(), 1.0, ", \"seed\": \"one\""));
  EXPECT_THAT(ErrorOf(p), HasSubstr(p + ": line 1, column "));
  EXPECT_THAT(ErrorOf(p), HasSubstr(": seed: duplicate key (first given on line 1); keep one of them"));
  p = WriteText(tmp / "t.json", ScriptText(WaveDriver(BundledCsv(), ", \"time_scale\": \"2\""), 1.0));
  EXPECT_EQ(ErrorOf(p), p + ": line 1: driver.time_scale: expected a number, got string \"2\"");
  p = WriteText(tmp / "i.json", ScriptText("{\"type\": \"joint_trajectory\", \"robot\": \"sawyer\", \"csv\": \"" +
                                               BundledCsv() + "\", \"interpolate\": 1}", 1.0));
  EXPECT_THAT(ErrorOf(p), HasSubstr(": driver.interpolate: expected true or false, got number 1"));
  p = WriteText(tmp / "r.json", ScriptText(WaveDriver(), 1.0, ", \"record\": [\"joint_positions\", \"torques\"]"));
  EXPECT_THAT(ErrorOf(p), HasSubstr(p + ": line 1: record[1]: unknown stream 'torques'; use one of time, joint_positions"));
  p = WriteText(tmp / "v.json", "{\"version\": 2}");
  EXPECT_EQ(ErrorOf(p), p + ": line 1: version: this file is version 2, newer than this teachbench reads (1); update "
                            "teachbench or save the file from the newer version in the older format");
  p = WriteText(tmp / "j.json", "{\"version\": 1,\n \"scene\": \"bed_bathing\",,\n}");
  EXPECT_EQ(ErrorOf(p), p + ": line 2, column 25: invalid JSON: unexpected ','; expected string literal; check commas, "
                            "quotes and brackets");
}

TEST(ScriptTest, MissingFilesNameWhatWasLookedFor) {
  TempDir tmp;
  EXPECT_EQ(ErrorOf(tmp / "none.json"), tmp / "none.json" + ": script file not found; give the path of a replay "
                                                            "script such as assets/scripts/joint_replay.json");
  std::string p = WriteText(tmp / "c.json", ScriptText(WaveDriver("no_such.csv"), 1.0));
  EXPECT_EQ(ErrorOf(p), p + ": line 1: driver.csv: file not found: " + tmp / "no_such.csv" +
                            " (relative paths start at the folder of c.json)");
  p = WriteText(tmp / "sc.json", "{\"version\": 1, \"scene\": \"no_scene\", \"driver\": " + WaveDriver() + "}");
  EXPECT_THAT(ErrorOf(p), HasSubstr(p + ": line 1: scene: scene 'no_scene' not found"));
}

TEST(ScriptTest, BadCsvNamesCsvLineAndColumn) {
  TempDir tmp;
  WriteText(tmp / "cols.csv", "t,right_j0,right_j1\n0,0.1,0.2\n0.022,0.1\n");
  std::string p = WriteText(tmp / "a.json", ScriptText(WaveDriver("cols.csv"), 1.0));
  EXPECT_EQ(ErrorOf(p), tmp / "cols.csv" + ": line 3: expected 3 columns, got 2 (fix the trajectory CSV named by " +
                            p + ": line 1: driver.csv)");
  WriteText(tmp / "nan.csv", "t,right_j0\n0,0.1\n0.022,abc\n");
  p = WriteText(tmp / "b.json", ScriptText(WaveDriver("nan.csv"), 1.0));
  EXPECT_THAT(ErrorOf(p), HasSubstr(tmp / "nan.csv" + ": line 3, column 2 ('right_j0'): not a number"));
  WriteText(tmp / "time.csv", "t,right_j0\n0,0.1\n0,0.2\n");
  p = WriteText(tmp / "c.json", ScriptText(WaveDriver("time.csv"), 1.0));
  EXPECT_EQ(ErrorOf(p), tmp / "time.csv" + ": line 3: t must increase strictly from row to row");
  WriteText(tmp / "not.csv", "x,right_j0\n0,0.1\n");
  p = WriteText(tmp / "d.json", ScriptText(WaveDriver("not.csv"), 1.0));
  EXPECT_EQ(ErrorOf(p), tmp / "not.csv" + ": line 1: the first column must be \"t\" (time in s), then one column per joint");
}

TEST(ScriptTest, BadSweepAndDriver) {
  TempDir tmp;
  std::string p = WriteText(tmp / "s.json", ScriptText(WaveDriver(), 1.0, ", \"sweep\": {\"driver.time_scale\": []}"));
  EXPECT_EQ(ErrorOf(p), p + ": line 1: sweep.driver.time_scale: expected a non-empty array of values, got array []");
  p = WriteText(tmp / "n.json", ScriptText(WaveDriver(), 1.0, ", \"sweep\": {\"driver.time_scale\": [1, -2]}"));
  EXPECT_EQ(ErrorOf(p), p + ": line 1: driver.time_scale: must be in (0, 1000], e.g. 2 plays twice as slow "
                            "(sweep point 1: driver.time_scale = -2)");
  p = WriteText(tmp / "k.json", ScriptText(WaveDriver(), 1.0, ", \"sweep\": {\"robot.name\": [1]}"));
  EXPECT_THAT(ErrorOf(p), HasSubstr(p + ": line 1: sweep.robot.name: 'robot' is not in the script"));
  p = WriteText(tmp / "t.json", ScriptText("{\"type\": \"teleport\"}", 1.0));
  EXPECT_EQ(ErrorOf(p), p + ": line 1: driver.type: unknown driver 'teleport'; use one of joint_trajectory");
}

TEST(ScriptTest, BadValuesNameTheirLineAlsoFromASweep) {
  TempDir tmp;
  const std::string head = "{\n  \"version\": 1,\n  \"scene\": \"bed_bathing\",\n  \"duration_s\": 1,\n";
  const std::string driver = "  \"driver\": {\n    \"type\": \"joint_trajectory\",\n    \"robot\": \"sawyer\",\n"
                             "    \"csv\": \"" + BundledCsv() + "\",\n";
  // line 9: the bad value in the driver block
  std::string p = WriteText(tmp / "a.json", head + driver + "    \"time_scale\": \"slow\"\n  }\n}\n");
  EXPECT_EQ(ErrorOf(p), p + ": line 9: driver.time_scale: expected a number, got string \"slow\"");
  // a swept value is named at its line in the sweep list (line 14)
  p = WriteText(tmp / "b.json", head + driver + "    \"time_scale\": 1\n  },\n  \"sweep\": {\n    \"driver.time_scale\": [\n"
                                               "      2,\n      -1\n    ]\n  }\n}\n");
  EXPECT_EQ(ErrorOf(p), p + ": line 14: driver.time_scale: must be in (0, 1000], e.g. 2 plays twice as slow "
                            "(sweep point 1: driver.time_scale = -1)");
  // the driver block is read again for each run: its lines stay
  std::vector<ReplayScript> runs = LoadReplayScript(WriteText(tmp / "c.json", head + driver + "    \"time_scale\": 1\n  }\n}\n"));
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].driver.line(), 5);
  EXPECT_EQ(runs[0].driver.get("csv").line(), 8);
  EXPECT_EQ(runs[0].driver_json.find('\n'), std::string::npos);  // recorded as compact JSON
}

TEST(ScriptTest, RegisteredDriverTypesAreAccepted) {
  struct Idle : Task {
    void attach(Simulation&) override {}
    void control(Simulation&, double) override {}
  };
  RegisterReplayDriver("idle_test", [](const ScriptBlock& b) {
    b.number("gain", 1.0);
    return std::unique_ptr<Task>(new Idle);
  });
  TempDir tmp;
  std::string p = WriteText(tmp / "s.json", ScriptText("{\"type\": \"idle_test\", \"gain\": 2}", 0.5));
  EXPECT_EQ(LoadReplayScript(p).size(), 1u);
  p = WriteText(tmp / "n.json", "{\"version\": 1, \"scene\": \"bed_bathing\", \"driver\": {\"type\": \"idle_test\"}}");
  EXPECT_EQ(ErrorOf(p), p + ": line 1: duration_s: missing and the driver has no natural length; add \"duration_s\": <seconds>");
}

// A scene name longer than a file name may be made std::filesystem throw
// filesystem_error ("File name too long") out of the parser (found by fuzz_script).
TEST(ScriptTest, ASceneNameTooLongForAFileIsNotFound) {
  const std::string name(5000, 'a');
  try {
    ParseReplayScript("{\"version\": 1, \"scene\": \"" + name + "\"}", std::string(TB_ASSETS_DIR) + "/scripts/long.json");
    ADD_FAILURE() << "no error";
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("long.json: line 1: scene: scene '" + name.substr(0, 10)));
    EXPECT_THAT(e.what(), HasSubstr("not found"));
  }
}

// A "links" entry the scene's robot does not have: it was found only when a
// run recorded link poses ("links: sawyer/tool_clth: no such robot link", no
// file, no line), and not at all when nothing was recorded.
TEST(ScriptTest, ALinkTheRobotDoesNotHaveIsRefusedNamingTheScriptLine) {
  TempDir tmp;
  auto error = [&](const std::string& name, const std::string& extra) {
    const std::string text = ScriptText(WaveDriver(), 0.01, extra);
    const std::string p = WriteText(tmp / name, text);
    try {
      RunScript(LoadReplayScript(p).at(0), "");  // no recording: checked all the same
    } catch (const UserError& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error("link.json", ",\n \"links\": [\"sawyer/right_hand\",\n \"sawyer/tool_clth\"]"),
            tmp / "link.json" + ": line 3: links[1]: robot 'sawyer' has no link 'tool_clth'; did you mean "
                                "'sawyer/tool_cloth'?");
  EXPECT_EQ(error("robot.json", ",\n \"links\": [\"sawyr/tool_cloth\"]"),
            tmp / "robot.json" + ": line 2: links[0]: no robot 'sawyr' in the scene (robots: sawyer); did you mean "
                                 "'sawyer/tool_cloth'?");
  EXPECT_THAT(error("far.json", ", \"links\": [\"sawyer/gripper\"]"),
              HasSubstr(": line 1: links[0]: robot 'sawyer' has no link 'gripper'; its links: "));
  EXPECT_THAT(error("bare.json", ", \"links\": [\"tool_cloth\"]"),
              HasSubstr(": line 1: links[0]: 'tool_cloth' is not \"robot/link\"; did you mean 'sawyer/tool_cloth'?"));
  EXPECT_THAT(error("group.json", ", \"contact_pairs\": [[\"tool\", \"persn\"]]"),
              HasSubstr(": line 1: contact_pairs[0]: unknown contact group 'persn'; did you mean 'person'? this scene has: "));
  EXPECT_EQ(error("ok.json", ", \"links\": [\"sawyer/tool_cloth\"], \"contact_pairs\": [[\"tool\", \"person\"]]"),
            "(no error)");
}

}  // namespace
}  // namespace tb
