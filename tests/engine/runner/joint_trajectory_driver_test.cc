// The joint-trajectory driver: zero-order hold of 22 ms samples, time scale,
// tracking error near 0 for a constant trajectory and bounded for the wave.
#include "engine/runner/joint_trajectory_driver.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/core/csv.h"
#include "engine/core/error.h"
#include "engine/recording/recording.h"
#include "engine/runner/runner.h"
#include "tests/engine/runner/test_util.h"

namespace tb {
namespace {

ReplayScript LoadOne(const std::string& path) {
  std::vector<ReplayScript> v = LoadReplayScript(path);
  EXPECT_EQ(v.size(), 1u);
  return v.at(0);
}

TEST(JointTrajectoryDriverTest, ConstantTrajectoryHasNearZeroTrackingError) {
  TempDir tmp;
  // the scene's initial pose held for 2 s
  WriteText(tmp / "const.csv",
            "t,right_j0,right_j1,right_j2,right_j3,right_j4,right_j5,right_j6\n"
            "0,-0.4698,-0.728,0.7895,1.7044,-0.7323,0.9152,-2.3446\n"
            "2,-0.4698,-0.728,0.7895,1.7044,-0.7323,0.9152,-2.3446\n");
  ReplayScript s = LoadOne(WriteText(tmp / "const.json", ScriptText(WaveDriver("const.csv"), 1.0)));
  ReplayResult r = RunReplay(s, tmp / "out");
  EXPECT_FALSE(r.diverged);
  EXPECT_EQ(r.steps, 1000);
  // gravity compensation + PD hold: well under a milliradian
  EXPECT_LT(r.rms_tracking_error, 1e-3);
  EXPECT_LT(r.max_tracking_error, 2e-3);
}

TEST(JointTrajectoryDriverTest, TargetsAreTheCsvSampleHeldFor22ms) {
  TempDir tmp;
  ReplayScript s = LoadOne(WriteText(tmp / "wave.json", ScriptText(WaveDriver(), 1.0)));
  RunReplay(s, tmp / "out");
  Recording rec = Recording::Open(tmp / "out/wave-0");
  CsvTable csv = ReadCsv(BundledCsv());
  const StreamData& t = rec.data("time");
  const StreamData& target = rec.data("joint_targets.sawyer");
  ASSERT_EQ(target.rows(), 1000);
  for (Eigen::Index i = 0; i < t.rows(); ++i) {
    // the step ending at t started at t - 1 ms; the sample sent last is row k
    const double start = t(i, 0) - 0.001;
    const int k = int(std::floor(start / 0.022 + 1e-6));
    for (int j = 0; j < 7; ++j) ASSERT_NEAR(target(i, j), csv.data(k, j + 1), 1e-9) << "row " << i << " joint " << j;
  }
}

TEST(JointTrajectoryDriverTest, WaveIsTrackedWithBoundedErrorAndStaysClearOfThePerson) {
  TempDir tmp;
  ReplayScript s = LoadOne(WriteText(tmp / "wave.json", ScriptText(WaveDriver(), 10.0,
                                                                  ", \"record_every_steps\": 5")));
  ReplayResult zoh = RunReplay(s, tmp / "out");
  EXPECT_FALSE(zoh.diverged);
  // fastest joint: j6, 0.5 rad at 0.5 Hz -> 1.57 rad/s; one 22 ms hold is 0.035 rad
  // of target jump, the servo lags a few holds at most
  EXPECT_LT(zoh.rms_tracking_error, 0.05);
  EXPECT_LT(zoh.max_tracking_error, 0.15);
  Recording rec = Recording::Open(tmp / "out/wave-0");
  const StreamData& c = rec.data("contact_forces");
  const StreamInfo& ci = rec.stream(rec.findStream("contact_forces"));
  for (size_t col = 0; col < ci.columns.size(); ++col) {
    const std::string& name = ci.columns[col];
    if (name == "tool-person.normal" || name == "robot-person.normal") {
      EXPECT_EQ(c.col(Eigen::Index(col)).maxCoeff(), 0.0) << name;
    }
  }
  // interpolating between samples follows the motion more closely than holding them
  ReplayScript si = LoadOne(WriteText(tmp / "wave_i.json", ScriptText(WaveDriver(BundledCsv(), "").replace(
      WaveDriver().find("false"), 5, "true"), 10.0, ", \"record_every_steps\": 5")));
  ReplayResult interp = RunReplay(si, tmp / "out");
  EXPECT_LT(interp.rms_tracking_error, zoh.rms_tracking_error);
}

TEST(JointTrajectoryDriverTest, TimeScaleStretchesTheTrajectory) {
  TempDir tmp;
  ReplayScript s = LoadOne(WriteText(tmp / "slow.json", ScriptText(WaveDriver(BundledCsv(), ", \"time_scale\": 2"), 1.0)));
  auto driver = s.makeTask();
  Simulation sim(LoadScene(s.scene_path));
  driver->attach(sim);
  auto* jt = dynamic_cast<JointTrajectoryDriver*>(driver.get());
  ASSERT_NE(jt, nullptr);
  CsvTable csv = ReadCsv(BundledCsv());
  Eigen::VectorXd q;
  // CSV row 100 (t = 2.2 s) plays at 4.4 s; halfway between rows 100 and 101 at 4.422 s
  jt->evaluate(4.4, &q);
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(q[j], csv.data(100, j + 1), 1e-9);
  jt->evaluate(4.422, &q);
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(q[j], 0.5 * (csv.data(100, j + 1) + csv.data(101, j + 1)), 1e-9);
  EXPECT_NEAR(driver->duration(), 2 * 10.010, 1e-9);
}

TEST(JointTrajectoryDriverTest, PositionalColumnsAndUnknownRobot) {
  TempDir tmp;
  WriteText(tmp / "pos.csv", "t,a,b,c,d,e,f,g\n0,0,0,0,0,0,0,0.5\n1,0,0,0,0,0,0,0.5\n");
  ReplayScript s = LoadOne(WriteText(tmp / "pos.json", ScriptText(WaveDriver("pos.csv"), 0.1)));
  Simulation sim(LoadScene(s.scene_path));
  auto d = s.makeTask();
  d->attach(sim);
  EXPECT_NEAR(sim.world().q(0)[6], 0.5, 1e-12);  // teleported to row 0
  WriteText(tmp / "few.csv", "t,a,b\n0,0,0\n");
  ReplayScript f = LoadOne(WriteText(tmp / "few.json", ScriptText(WaveDriver("few.csv"), 0.1)));
  try {
    f.makeTask()->attach(sim);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()),
              tmp / "few.csv" + ": line 1: columns after t must be joint names of 'sawyer' or exactly 7 values (one per "
                                "dof); got 2 columns; use the header t,right_j0,right_j1,right_j2,right_j3,right_j4,"
                                "right_j5,right_j6");
  }
  std::string drv = WaveDriver();
  drv.replace(drv.find("\"sawyer\""), 8, "\"baxter\"");
  ReplayScript b = LoadOne(WriteText(tmp / "b.json", ScriptText(drv, 0.1)));
  try {
    b.makeTask()->attach(sim);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()), tmp / "b.json" + ": driver.robot: no robot 'baxter' in the scene (robots: sawyer)");
  }
}

// A target the servo cannot reach (1e308, NaN, beyond the joint's limits) is
// an error naming the CSV line and column, not a replay that saturates the
// servo and reports "ok".
TEST(JointTrajectoryDriverTest, TargetsOutsideTheJointLimitsAreRefused) {
  TempDir tmp;
  WriteText(tmp / "far.csv", "t,right_j0\n0,0\n0.5,1e308\n");
  ReplayScript s = LoadOne(WriteText(tmp / "far.json", ScriptText(WaveDriver("far.csv"), 0.1)));
  Simulation sim(LoadScene(s.scene_path));
  try {
    s.makeTask()->attach(sim);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_THAT(std::string(e.what()), ::testing::StartsWith(tmp / "far.csv" + ": line 3, column right_j0: "));
    EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr("is outside joint right_j0's limits"));
  }
}

// A joint the robot does not have: before, a misspelt name among 7 columns
// made the whole table "positional" and it replayed silently, each column on
// the dof of its position; one column too many was ignored the same way.
TEST(JointTrajectoryDriverTest, AJointTheRobotDoesNotHaveIsRefused) {
  TempDir tmp;
  Simulation sim(LoadScene(LoadOne(WriteText(tmp / "ok.json", ScriptText(WaveDriver(), 0.1))).scene_path));
  auto error = [&](const std::string& name, const std::string& header) {
    WriteText(tmp / (name + ".csv"), header + "\n0,0,0,0,0,0,0,0\n1,0,0,0,0,0,0,0\n");
    ReplayScript s = LoadOne(WriteText(tmp / (name + ".json"), ScriptText(WaveDriver(name + ".csv"), 0.1)));
    try {
      s.makeTask()->attach(sim);
    } catch (const UserError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  // one misspelt name among the robot's joints (7 columns: it used to pass as positional)
  EXPECT_EQ(error("typo", "t,right_j0,right_j1,right_j2,rigth_j3,right_j4,right_j5,right_j6"),
            tmp / "typo.csv" + ": line 1, column 5 ('rigth_j3'): robot 'sawyer' has no joint 'rigth_j3'; did you mean "
                               "'right_j3'? (its joints without a column: right_j3)");
  // a joint of another robot beside sawyer's
  EXPECT_EQ(error("foreign", "t,right_j0,right_j1,right_j2,right_j3,right_j4,right_j5,left_e1"),
            tmp / "foreign.csv" + ": line 1, column 8 ('left_e1'): robot 'sawyer' has no joint 'left_e1' (its joints "
                                  "without a column: right_j6)");
  // every name misspelt the same way is still a misspelling, not positions
  EXPECT_THAT(error("all", "t,rightj0,rightj1,rightj2,rightj3,rightj4,rightj5,rightj6"),
              ::testing::HasSubstr("column 2 ('rightj0'): robot 'sawyer' has no joint 'rightj0'; did you mean 'right_j0'?"));
  // names that are no joint's at all are positional, as documented
  EXPECT_EQ(error("positional", "t,a,b,c,d,e,f,g"), "(no error)");
}

}  // namespace
}  // namespace tb
