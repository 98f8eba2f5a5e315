// OUT/summary.json of a sweep and the table `replay` prints.
#include "engine/runner/sweep_summary.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/engine/runner/test_util.h"

namespace tb {
namespace {

using ::testing::HasSubstr;

ReplayResult Result(const std::string& run, int index, const std::string& dir) {
  ReplayResult r;
  r.run = run;
  r.dir = dir;
  r.script = "assets/scripts/sweep_time_scale.json";
  r.sweep_index = index;
  r.sweep = "driver.time_scale = 1.5";
  r.steps = 15015;
  r.sim_time_s = 15.015;
  r.wall_time_s = 0.2312;
  r.real_time_factor = 64.94;
  r.rms_tracking_error = 3.728e-3;
  r.tracking_recorded = true;
  r.max_tracking_error = 0.01;
  r.status = {};
  r.state_hash = "00000000deadbeef";
  return r;
}

SweepEntry Ok(const ReplayResult& r) { return {{r.run, r.script, r.sweep_index}, true, r, 0, ""}; }
SweepEntry Failed(const std::string& run, int index, int code, const std::string& error) {
  return {{run, "assets/scripts/sweep_time_scale.json", index}, false, {}, code, error};
}

// Two scripts of one file name (a/run.json, b/run.json) write one folder
// OUT/run-0: the second run would replace the first's, so the plan is refused.
TEST(SweepSummaryTest, TwoRunsIntoOneFolderAreRefused) {
  EXPECT_NO_THROW(CheckDistinctRunFolders({{"run-0", "a/run.json", 0}, {"run-1", "a/run.json", 1},
                                           {"walk-0", "b/walk.json", 0}},
                                          "out"));
  try {
    CheckDistinctRunFolders({{"run-0", "a/run.json", 0}, {"walk-0", "b/walk.json", 0}, {"run-0", "b/run.json", 0}},
                            "out");
    FAIL() << "not refused";
  } catch (const UserError& e) {
    EXPECT_STREQ(e.what(), "out/run-0: both a/run.json and b/run.json would write this run folder; rename one of "
                           "the scripts or give each its own --out");
  }
  try {
    CheckDistinctRunFolders({{"run-0", "a/run.json", 0}, {"run-0", "a/run.json", 0}}, "out");
    FAIL() << "not refused";
  } catch (const UserError& e) {
    EXPECT_STREQ(e.what(), "out/run-0: a/run.json is given twice; give each script once");
  }
}

TEST(SweepSummaryTest, TableMatchesTheDocumentedLayout) {
  SweepSummary s;
  s.out = "out/all";
  s.runs.push_back(Ok(Result("sweep_time_scale-0", 0, "out/all/sweep_time_scale-0")));
  // the two lines as docs/replay.md shows them
  EXPECT_EQ(FormatReplayTable(s),
            "run                 duration_s     steps       RTF     rms_err_rad  output\n"
            "sweep_time_scale-0      15.015     15015     64.94       3.728e-03  out/all/sweep_time_scale-0\n");
}

TEST(SweepSummaryTest, FailedRunsFollowTheTableAndSetTheExitCode) {
  SweepSummary s;
  s.runs.push_back(Ok(Result("a-0", 0, "o/a-0")));
  EXPECT_EQ(s.exitCode(), 0);
  ReplayResult diverged = Result("a-1", 1, "o/a-1");
  diverged.diverged = true;
  diverged.status = {RunStatus::kDiverged, "physics diverged"};
  s.runs.push_back(Ok(diverged));
  EXPECT_EQ(s.exitCode(), 1);
  s.runs.push_back(Failed("a-2", 2, 2, "teachbench: error: a.json: driver.robot: no robot 'nao'"));
  EXPECT_EQ(s.exitCode(), 2);
  EXPECT_EQ(s.okCount(), 1);
  const std::string t = FormatReplayTable(s);
  EXPECT_THAT(t, HasSubstr("o/a-1  (diverged)\n"));
  // a run that did not record the tracking error shows no number for it
  SweepSummary untracked;
  ReplayResult u = Result("a-0", 0, "o/a-0");
  u.tracking_recorded = false;
  untracked.runs.push_back(Ok(u));
  EXPECT_THAT(FormatReplayTable(untracked), HasSubstr("  not recorded  o/a-0\n"));
  EXPECT_THAT(t, HasSubstr("\na-2: failed (exit 2): teachbench: error: a.json: driver.robot: no robot 'nao'\n"));
  // a crash (exit 139) without bad input is exit 1
  SweepSummary crash;
  crash.runs.push_back(Failed("a-0", 0, 139, ""));
  EXPECT_EQ(crash.exitCode(), 1);
}

TEST(SweepSummaryTest, JsonRoundTripKeepsEveryEntry) {
  SweepSummary s;
  s.out = "out/x";
  ReplayResult r = Result("a-0", 0, "out/x/a-0");
  r.driver_summary = "{\"reward\":1.5}";
  s.runs.push_back(Ok(r));
  s.runs.push_back(Failed("a-1", 1, 1, "killed"));
  const std::string text = SweepSummaryToJson(s);
  EXPECT_THAT(text, HasSubstr("\"format\": \"teachbench-sweep-summary\""));
  EXPECT_THAT(text, HasSubstr("\"version\": 1"));
  EXPECT_THAT(text, HasSubstr("\"count\": 2"));
  EXPECT_THAT(text, HasSubstr("\"failed\": 1"));
  SweepSummary back = SweepSummaryFromJson(text, "summary.json");
  EXPECT_EQ(back.out, "out/x");
  ASSERT_EQ(back.runs.size(), 2u);
  EXPECT_TRUE(back.runs[0].has_result);
  EXPECT_EQ(back.runs[0].result.steps, 15015);
  EXPECT_EQ(back.runs[0].result.state_hash, "00000000deadbeef");
  EXPECT_EQ(back.runs[0].result.driver_summary, "{\"reward\":1.5}");
  EXPECT_FALSE(back.runs[1].has_result);
  EXPECT_EQ(back.runs[1].planned.run, "a-1");
  EXPECT_EQ(back.runs[1].exit_code, 1);
  EXPECT_EQ(back.runs[1].error, "killed");
  EXPECT_EQ(FormatReplayTable(back), FormatReplayTable(s));
}

TEST(SweepSummaryTest, BadSummariesAreUserErrorsNamingTheFile) {
  EXPECT_THROW(SweepSummaryFromJson("{", "s.json"), UserError);
  try {
    SweepSummaryFromJson("{\"format\": \"teachbench-sweep-summary\", \"version\": 9, \"runs\": []}", "s.json");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("s.json: version: newer"));
  }
  try {
    SweepSummaryFromJson("{\"format\": \"teachbench-sweep-summary\", \"version\": 1, \"runs\": [{\"run\": 3}]}",
                         "s.json");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("s.json: runs[0]: not a sweep entry"));
  }
}

TEST(SweepSummaryTest, WritesOutSummaryJson) {
  TempDir tmp;
  SweepSummary s;
  s.out = tmp / "sweep";
  s.runs.push_back(Ok(Result("a-0", 0, "x")));
  WriteSweepSummary(s);
  EXPECT_EQ(SweepSummaryPath(s.out), tmp / "sweep/summary.json");
  EXPECT_EQ(ReadText(tmp / "sweep/summary.json"), SweepSummaryToJson(s));
}

}  // namespace
}  // namespace tb
