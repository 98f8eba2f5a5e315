// The Slurm array and collect scripts (run here through bash with a stand-in
// teachbench), sbatch's job id and collecting a sweep's folder.
#include "engine/runner/slurm.h"

#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/engine/runner/test_util.h"

namespace tb {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

// Runs `bash -c CMD`; returns the exit status.
int Bash(const std::string& cmd) {
  int status = std::system(("bash -c " + ShellQuote(cmd)).c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A stand-in teachbench that writes its arguments, one a line, to $FAKE_ARGS and exits 3.
std::string FakeExe(const TempDir& tmp) {
  std::string p = WriteText(tmp / "fake teachbench", "#!/bin/sh\nprintf '%s\\n' \"$@\" > \"$FAKE_ARGS\"\nexit 3\n");
  ::chmod(p.c_str(), 0755);
  return p;
}

SlurmOptions Options(const TempDir& tmp) {
  SlurmOptions o;
  o.exe = FakeExe(tmp);
  o.workdir = tmp.path();
  o.out = "out";
  return o;
}

std::vector<SweepRun> FourPoints(const std::string& script) {
  std::vector<SweepRun> v;
  for (int i = 0; i < 4; ++i) v.push_back({"sweep-" + std::to_string(i), script, i});
  return v;
}

TEST(SlurmTest, ShellQuoteSurvivesBash) {
  const std::string nasty = "it's a \"file\" $HOME `x` \\ ; rm -rf";
  EXPECT_EQ(ShellQuote("a'b"), "'a'\\''b'");
  TempDir tmp;
  EXPECT_EQ(Bash("printf %s " + ShellQuote(nasty) + " > " + ShellQuote(tmp / "q")), 0);
  EXPECT_EQ(ReadText(tmp / "q"), nasty);
}

TEST(SlurmTest, ArrayScriptHasOneTaskPerRunAndRunsReplayOne) {
  TempDir tmp;
  SlurmOptions o = Options(tmp);
  const std::string script = tmp / "it's a sweep.json";
  const std::string text = SlurmArrayScript(FourPoints(script), o);
  EXPECT_EQ(text.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_THAT(text, HasSubstr("\n#SBATCH --array=0-3\n"));
  EXPECT_THAT(text, HasSubstr("\n#SBATCH --job-name=tb-it_s_a_sweep\n"));
  EXPECT_THAT(text, HasSubstr("\n#SBATCH --chdir=" + tmp.path() + "\n"));
  EXPECT_THAT(text, HasSubstr("\n#SBATCH --output=" + tmp / "out/slurm/logs/task-%a.out\n"));
  EXPECT_THAT(text, Not(HasSubstr("--partition")));
  EXPECT_THAT(text, Not(HasSubstr("--time")));

  // run task 2 as Slurm would: the environment variable picks the run
  fs::create_directories(tmp / "out/slurm/logs");
  const std::string file = WriteText(tmp / "replay.sbatch", text);
  EXPECT_EQ(Bash("cd " + ShellQuote(tmp.path()) + " && SLURM_ARRAY_TASK_ID=2 FAKE_ARGS=" + ShellQuote(tmp / "args") +
                 " bash " + ShellQuote(file)),
            3);
  EXPECT_EQ(ReadText(tmp / "args"), "replay-one\n" + script + "\n--index\n2\n--out\nout\n--quiet\n");
  EXPECT_EQ(ReadText(tmp / "out/slurm/logs/task-2.exit"), "3\n");
}

TEST(SlurmTest, SeveralScriptsMapTasksToScriptAndSweepPoint) {
  TempDir tmp;
  SlurmOptions o = Options(tmp);
  o.partition = "gpu,cpu";
  o.time = "1:30:00";
  o.max_running = 2;
  o.extra_args = {"--render", "--camera", "iso"};
  std::vector<SweepRun> runs = {{"a-0", "a.json", 0}, {"a-1", "a.json", 1}, {"b-0", "dir/b.json", 0}};
  const std::string text = SlurmArrayScript(runs, o);
  EXPECT_THAT(text, HasSubstr("\n#SBATCH --array=0-2%2\n"));
  EXPECT_THAT(text, HasSubstr("\n#SBATCH --partition=gpu,cpu\n"));
  EXPECT_THAT(text, HasSubstr("\n#SBATCH --time=1:30:00\n"));
  fs::create_directories(tmp / "out/slurm/logs");
  const std::string file = WriteText(tmp / "replay.sbatch", text);
  EXPECT_EQ(Bash("SLURM_ARRAY_TASK_ID=2 FAKE_ARGS=" + ShellQuote(tmp / "args") + " bash " + ShellQuote(file)), 3);
  EXPECT_EQ(ReadText(tmp / "args"),
            "replay-one\ndir/b.json\n--index\n0\n--out\nout\n--quiet\n--render\n--camera\niso\n");
  EXPECT_EQ(Bash("SLURM_ARRAY_TASK_ID=1 FAKE_ARGS=" + ShellQuote(tmp / "args") + " bash " + ShellQuote(file)), 3);
  EXPECT_EQ(ReadText(tmp / "args"), "replay-one\na.json\n--index\n1\n--out\nout\n--quiet\n--render\n--camera\niso\n");
}

TEST(SlurmTest, CollectScriptRunsReplayCollect) {
  TempDir tmp;
  SlurmOptions o = Options(tmp);
  const std::string text = SlurmCollectScript(FourPoints("s.json"), o);
  EXPECT_THAT(text, HasSubstr("\n#SBATCH --job-name=tb-s-collect\n"));
  EXPECT_THAT(text, HasSubstr("\n#SBATCH --output=" + tmp / "out/slurm/collect.out\n"));
  const std::string file = WriteText(tmp / "collect.sbatch", text);
  EXPECT_EQ(Bash("FAKE_ARGS=" + ShellQuote(tmp / "args") + " bash " + ShellQuote(file)), 3);
  EXPECT_EQ(ReadText(tmp / "args"), "replay-collect\nout\n");
}

TEST(SlurmTest, OptionsSbatchWouldMisreadAreRefused) {
  TempDir tmp;
  SlurmOptions o = Options(tmp);
  EXPECT_NO_THROW(CheckSlurmOptions(o));
  for (const char* t : {"30", "30:00", "1:00:00", "2-0", "2-12:00", "2-12:00:00", "UNLIMITED"}) {
    o.time = t;
    EXPECT_NO_THROW(CheckSlurmOptions(o)) << t;
  }
  for (const char* t : {"1 hour", "1h", "-5", "1:2:3:4", "1:00\n#SBATCH --x"}) {
    o.time = t;
    try {
      CheckSlurmOptions(o);
      ADD_FAILURE() << t;
    } catch (const UserError& e) {
      EXPECT_THAT(e.what(), HasSubstr("--time: "));
    }
  }
  o.time = "";
  o.partition = "a b";
  EXPECT_THROW(CheckSlurmOptions(o), UserError);
  o.partition = "";
  o.out = "my out";
  try {
    CheckSlurmOptions(o);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--out: 'my out' holds whitespace"));
  }
  o.out = "out%a";
  EXPECT_THROW(CheckSlurmOptions(o), UserError);
}

TEST(SlurmTest, SbatchParsableJobId) {
  EXPECT_EQ(ParseSbatchJobId("123\n"), "123");
  EXPECT_EQ(ParseSbatchJobId("45;cluster\n"), "45");
  EXPECT_EQ(ParseSbatchJobId("sbatch: warning: something\n77\n"), "77");
  EXPECT_THROW(ParseSbatchJobId(""), std::runtime_error);
  EXPECT_THROW(ParseSbatchJobId("sbatch: error: Batch job submission failed\n"), std::runtime_error);
}

TEST(SlurmTest, PlanRoundTripAndBadPlans) {
  std::vector<SweepRun> runs = {{"a-0", "a.json", 0}, {"b-3", "b.json", 3}};
  std::vector<SweepRun> back = SweepPlanFromJson(SweepPlanToJson(runs), "runs.json");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].run, "b-3");
  EXPECT_EQ(back[1].script, "b.json");
  EXPECT_EQ(back[1].sweep_index, 3);
  EXPECT_THROW(SweepPlanFromJson("[]", "runs.json"), UserError);
  EXPECT_THROW(SweepPlanFromJson("{\"format\": \"teachbench-sweep-plan\", \"version\": 1, \"runs\": [{}]}", "r"),
               UserError);
}

// A run folder as replay-one leaves it (only the summary matters here).
void WriteRun(const TempDir& tmp, const std::string& run, int index, const std::string& status = "ok") {
  ReplayResult r;
  r.run = run;
  r.dir = "out/" + run;
  r.script = "s.json";
  r.sweep_index = index;
  r.steps = 100 + index;
  r.status = RunOutcomeFromText(status);
  fs::create_directories(tmp / ("out/" + run));
  WriteText(tmp / ("out/" + run + "/summary.json"), ReplayResultToJson(r) + "\n");
}

TEST(SlurmTest, CollectReadsThePlanSummariesExitCodesAndLogs) {
  TempDir tmp;
  fs::create_directories(tmp / "out/slurm/logs");
  WriteText(tmp / "out/slurm/runs.json", SweepPlanToJson(FourPoints("s.json")));
  WriteRun(tmp, "sweep-0", 0);
  WriteText(tmp / "out/slurm/logs/task-0.exit", "0\n");
  // task 1: bad input found when the run started
  WriteText(tmp / "out/slurm/logs/task-1.out", "[....] 0/1\rteachbench: error: s.json: driver.robot: no robot 'nao'\n");
  WriteText(tmp / "out/slurm/logs/task-1.exit", "2\n");
  // task 2: killed at its time limit (no exit status written)
  WriteText(tmp / "out/slurm/logs/task-2.out",
            "slurmstepd: error: *** JOB 7 ON n1 CANCELLED AT 2024-01-01T00:00:00 DUE TO TIME LIMIT ***\n");
  // task 3: never ran
  SweepSummary s = CollectSweep(tmp / "out");
  ASSERT_EQ(s.runs.size(), 4u);
  EXPECT_TRUE(s.runs[0].has_result);
  EXPECT_EQ(s.runs[0].result.steps, 100);
  EXPECT_EQ(s.runs[0].exit_code, 0);
  EXPECT_FALSE(s.runs[1].has_result);
  EXPECT_EQ(s.runs[1].exit_code, 2);
  EXPECT_EQ(s.runs[1].error, "teachbench: error: s.json: driver.robot: no robot 'nao'");
  EXPECT_EQ(s.runs[2].exit_code, -1);
  EXPECT_THAT(s.runs[2].error, HasSubstr("DUE TO TIME LIMIT ***"));
  EXPECT_THAT(s.runs[2].error, HasSubstr("without an exit status"));
  EXPECT_THAT(s.runs[3].error, HasSubstr("the array task did not run"));
  EXPECT_EQ(s.exitCode(), 2);
  EXPECT_EQ(s.okCount(), 1);
}

TEST(SlurmTest, CollectWithoutPlanFindsTheRunFoldersInOrder) {
  TempDir tmp;
  WriteRun(tmp, "s-1", 1, "physics diverged");
  WriteRun(tmp, "s-0", 0);
  fs::create_directories(tmp / "out/unrelated");
  SweepSummary s = CollectSweep(tmp / "out");
  ASSERT_EQ(s.runs.size(), 2u);
  EXPECT_EQ(s.runs[0].planned.run, "s-0");
  EXPECT_EQ(s.runs[1].planned.run, "s-1");
  EXPECT_EQ(s.runs[1].exit_code, 1);
  EXPECT_EQ(s.exitCode(), 1);
  EXPECT_THROW(CollectSweep(tmp / "out/unrelated"), UserError);
  EXPECT_THROW(CollectSweep(tmp / "missing"), UserError);
}

}  // namespace
}  // namespace tb
