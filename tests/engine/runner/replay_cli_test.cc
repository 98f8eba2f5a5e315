// `teachbench replay` / `replay-one` through the real executable: exit codes,
// the bundled examples, a sweep in worker processes and a killed run.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/recording/recording.h"
#include "engine/runner/runner.h"
#include "tests/common/exec.h"
#include "tests/engine/runner/test_util.h"

namespace tb {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

using RunResult = testing_util::ExecResult;

RunResult Exec(const std::string& args, const std::string& cwd = ".") {
  return testing_util::Exec("cd " + cwd + " && " + std::string(TB_TEACHBENCH_EXE) + " " + args);
}

TEST(ReplayCliTest, BundledJointReplayWorksFromTheRepoRoot) {
  TempDir tmp;
  // from the repo root, as the README shows it
  RunResult r = Exec("replay assets/scripts/joint_replay.json --out " + tmp / "out", TB_SOURCE_DIR);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("run"));
  EXPECT_THAT(r.out, HasSubstr("joint_replay-0"));
  EXPECT_THAT(r.out, HasSubstr("10000"));
  Recording rec = Recording::Open(tmp / "out/joint_replay-0");
  EXPECT_TRUE(rec.isComplete());
  EXPECT_EQ(rec.data("time").rows(), 10000);
  EXPECT_TRUE(fs::exists(tmp / "out/joint_replay-0/summary.json"));
  EXPECT_TRUE(fs::exists(tmp / "out/joint_replay-0/export/csv/time.csv"));
}

// Found by hostile-input testing: a replay into an --out that already held the run replaced the
// folder silently, deleting a user's file inside it
TEST(ReplayCliTest, AnExistingRunIsRefusedUnlessOverwrite) {
  TempDir tmp;
  const std::string p = WriteText(tmp / "wave.json", ScriptText(WaveDriver(), 0.05));
  ASSERT_EQ(Exec("replay " + p + " --quiet --out " + tmp / "out").code, 0);
  WriteText(tmp / "out/wave-0/my_notes.txt", "mine");
  RunResult r = Exec("replay " + p + " --quiet --out " + tmp / "out");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(tmp / "out/wave-0: exists (an earlier run); pass --overwrite"));
  EXPECT_TRUE(fs::exists(tmp / "out/wave-0/my_notes.txt"));
  r = Exec("replay " + p + " --quiet --overwrite --out " + tmp / "out");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(Recording::Open(tmp / "out/wave-0").isComplete());
}

// Two scripts of one file name in different folders write one run folder
// (OUT/<name>-<index>): given to one replay, the plan is refused before anything runs.
TEST(ReplayCliTest, TwoScriptsOfOneNameInOneReplayAreRefused) {
  TempDir tmp;
  fs::create_directories(tmp / "a");
  fs::create_directories(tmp / "b");
  const std::string a = WriteText(tmp / "a/run.json", ScriptText(WaveDriver(), 0.05));
  const std::string b = WriteText(tmp / "b/run.json", ScriptText(WaveDriver(), 0.1));
  RunResult r = Exec("replay " + a + " " + b + " --quiet --out " + tmp / "out");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr(tmp / "out/run-0: both " + a + " and " + b + " would write this run folder"));
  EXPECT_FALSE(fs::exists(tmp / "out"));
  r = Exec("replay " + a + " " + b + " --quiet --overwrite --index 1 --out " + tmp / "out");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(fs::exists(tmp / "out"));
}

// Found by a hostile-input battery: two replays of different scripts with one
// file name into one --out both exited 0 and one run was gone (the second read
// the first's lock before its pid was in it and took it for stale). Here the
// first is held at that moment (tb_run_claim_helper pauses between creating
// the lock and writing the pid) while a real `teachbench replay` starts.
TEST(ReplayCliTest, ASecondReplayIntoARunBeingClaimedFailsAndTheFirstSurvives) {
  TempDir tmp;
  fs::create_directories(tmp / "a");
  fs::create_directories(tmp / "b");
  const std::string a = WriteText(tmp / "a/run.json", ScriptText(WaveDriver(), 0.05));
  const std::string b = WriteText(tmp / "b/run.json", ScriptText(WaveDriver(), 0.1));
  const std::string out = tmp / "out", paused = tmp / "paused", go = tmp / "go";
  fs::create_directories(out);
  const pid_t first = ::fork();
  ASSERT_GE(first, 0);
  if (first == 0) {
    ::execl(TB_RUN_CLAIM_HELPER, TB_RUN_CLAIM_HELPER, "--pause", paused.c_str(), go.c_str(), "replay", a.c_str(),
            out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  struct Release {  // lets the helper go on should the test end early
    std::string go;
    ~Release() { WriteText(go, "go"); }
  } release{go};
  for (int i = 0; i < 12000 && !fs::exists(paused); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(fs::exists(paused));
  RunResult second = Exec("replay " + b + " --quiet --out " + out);
  EXPECT_EQ(second.code, 2) << second.err;
  EXPECT_THAT(second.err, HasSubstr("teachbench: error: " + out + "/run-0: another teachbench is claiming this run"));
  WriteText(go, "go");
  int status = 0;
  ::waitpid(first, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  // the first's run, whole
  EXPECT_TRUE(Recording::Open(out + "/run-0").isComplete());
  EXPECT_EQ(ReplayResultFromJson(ReadText(out + "/run-0/summary.json")).script, a);
  EXPECT_EQ(Recording::Open(out + "/run-0").data("time").rows(), 50);
  // and after it, the second is refused as an existing run
  second = Exec("replay " + b + " --quiet --out " + out);
  EXPECT_EQ(second.code, 2) << second.err;
  EXPECT_THAT(second.err, HasSubstr(out + "/run-0: exists (an earlier run)"));
  EXPECT_EQ(ReplayResultFromJson(ReadText(out + "/run-0/summary.json")).script, a);
}

// The same two replays started together, unsynchronised, a few times: in any
// order exactly one exits 0, the other exits 2 naming the run, and the run in
// the folder is the one of the process that said it succeeded.
TEST(ReplayCliTest, TwoReplaysOfOneNameStartedTogetherNeverBothSucceed) {
  TempDir tmp;
  fs::create_directories(tmp / "a");
  fs::create_directories(tmp / "b");
  const std::string a = WriteText(tmp / "a/run.json", ScriptText(WaveDriver(), 0.05));
  const std::string b = WriteText(tmp / "b/run.json", ScriptText(WaveDriver(), 0.1));
  const std::string exe = TB_TEACHBENCH_EXE;
  for (int round = 0; round < 3; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    const std::string out = tmp / ("out" + std::to_string(round));
    const std::string cmd = "(" + exe + " replay " + a + " --quiet --out " + out + " >/dev/null 2>" + tmp / "a.err" +
                            "; echo $? >" + tmp / "a.rc) & (" + exe + " replay " + b + " --quiet --out " + out +
                            " >/dev/null 2>" + tmp / "b.err" + "; echo $? >" + tmp / "b.rc) & wait";
    ASSERT_EQ(testing_util::Exec(cmd).code, 0);
    const int ra = std::stoi(ReadText(tmp / "a.rc")), rb = std::stoi(ReadText(tmp / "b.rc"));
    ASSERT_TRUE((ra == 0 && rb == 2) || (ra == 2 && rb == 0))
        << "exit codes " << ra << " and " << rb << "\n" << ReadText(tmp / "a.err") << ReadText(tmp / "b.err");
    const std::string winner = ra == 0 ? a : b;
    const std::string loser_err = ReadText(tmp / (ra == 0 ? "b.err" : "a.err"));
    EXPECT_THAT(loser_err, HasSubstr("teachbench: error: " + out + "/run-0: ")) << loser_err;
    EXPECT_TRUE(Recording::Open(out + "/run-0").isComplete());
    EXPECT_EQ(ReplayResultFromJson(ReadText(out + "/run-0/summary.json")).script, winner);
    EXPECT_EQ(Recording::Open(out + "/run-0").data("time").rows(), ra == 0 ? 50 : 100);
    for (const auto& e : fs::directory_iterator(out))
      EXPECT_TRUE(e.path().filename() == "run-0" || e.path().filename() == "summary.json") << e.path();
  }
}

TEST(ReplayCliTest, BadInputIsExit2WithOneLineNamingTheFile) {
  TempDir tmp;
  std::string p = WriteText(tmp / "bad.json", ScriptText(WaveDriver(), 1.0, ", \"colour\": 1"));
  RunResult r = Exec("replay " + p + " --out " + tmp / "out");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("teachbench: error: " + p + ": line 1: colour: unknown key"));
  EXPECT_FALSE(fs::exists(tmp / "out"));
  r = Exec("replay " + tmp / "missing.json --out " + tmp / "out");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr(tmp / "missing.json: script file not found"));
  WriteText(tmp / "bad.csv", "t,right_j0\n0,1\n0.022,x\n");
  p = WriteText(tmp / "csv.json", ScriptText(WaveDriver("bad.csv"), 1.0));
  r = Exec("replay " + p + " --out " + tmp / "out");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr(tmp / "bad.csv: line 3, column 2 ('right_j0'): not a number"));
  p = WriteText(tmp / "ok.json", ScriptText(WaveDriver(), 0.01));
  r = Exec("replay " + p + " --out " + tmp / "out --index 3");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--index: 3 is out of range; the scripts have 1 runs, numbered 0..0"));
  r = Exec("replay " + p);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--out"));
  // a robot the scene does not have is found when the run starts: still exit 2
  std::string drv = WaveDriver();
  drv.replace(drv.find("\"sawyer\""), 8, "\"nao\"");
  p = WriteText(tmp / "robot.json", ScriptText(drv, 0.01));
  r = Exec("replay " + p + " --out " + tmp / "out");
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr(p + ": driver.robot: no robot 'nao' in the scene (robots: sawyer)"));
  EXPECT_FALSE(fs::exists(tmp / "out/robot-0"));
}

// --index -1 meant "no --index" (every run, and a summary.json over them) in
// replay, and sweep point 0 in replay-one; a negative index is refused like
// one past the end, and nothing runs.
TEST(ReplayCliTest, NegativeOrTooLargeIndexIsExit2) {
  TempDir tmp;
  const std::string p = WriteText(tmp / "ok.json", ScriptText(WaveDriver(), 0.01, ", \"sweep\": {\"driver.time_scale\": [1, 2]}"));
  for (const char* cmd : {"replay", "replay-one"})
    for (const char* index : {"-1", "2", "-2147483648"}) {
      SCOPED_TRACE(std::string(cmd) + " --index " + index);
      const RunResult r = Exec(std::string(cmd) + " " + p + " --quiet --out " + tmp / "out --index " + index);
      EXPECT_EQ(r.code, 2) << r.out << r.err;
      EXPECT_THAT(r.err, HasSubstr(std::string("teachbench: error: --index: ") + index + " is out of range; "));
      EXPECT_THAT(r.err, HasSubstr("numbered 0..1"));
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
      EXPECT_FALSE(fs::exists(tmp / "out")) << "a run started";
    }
  const RunResult ok = Exec("replay-one " + p + " --quiet --out " + tmp / "out --index 1");
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(fs::exists(tmp / "out/ok-1/summary.json"));
}

TEST(ReplayCliTest, SweepRunsThreePointsInTwoWorkersIntoThreeCompleteRecordings) {
  TempDir tmp;
  std::string p = WriteText(tmp / "sweep.json",
                            ScriptText(WaveDriver(), 0.5, ", \"record_every_steps\": 10, \"sweep\": "
                                                          "{\"driver.time_scale\": [1.5, 2, 3]}"));
  RunResult r = Exec("replay " + p + " --out " + tmp / "out --jobs 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.err, HasSubstr("3/3 runs 100%"));
  // stderr is a pipe here, not a terminal: one line per finished run, no redraws
  EXPECT_EQ(r.err.find('\r'), std::string::npos) << r.err;
  for (const char* line : {"] 1/3 runs ", "] 2/3 runs ", "] 3/3 runs 100%\n"}) EXPECT_THAT(r.err, HasSubstr(line));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 3) << r.err;
  for (int i = 0; i < 3; ++i) {
    std::string dir = tmp / ("out/sweep-" + std::to_string(i));
    EXPECT_THAT(r.out, HasSubstr(dir));
    Recording rec = Recording::Open(dir);
    EXPECT_TRUE(rec.isComplete());
    EXPECT_EQ(rec.data("time").rows(), 50);
    const double scales[] = {1.5, 2, 3};
    EXPECT_EQ(std::stod(rec.info().attributes.at("sweep.driver.time_scale")), scales[i]);
  }
  // one sweep point alone, as a Slurm array task would run it
  r = Exec("replay-one " + p + " --index 2 --out " + tmp / "one --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(HashFile(tmp / "one/sweep-2/joint_positions.sawyer.bin"),
            HashFile(tmp / "out/sweep-2/joint_positions.sawyer.bin"));
}

// On a terminal the bar redraws in place ("\r"), ending with one newline.
TEST(ReplayCliTest, ProgressBarRedrawsInPlaceOnATerminal) {
  if (testing_util::Exec("script -qec true /dev/null").code != 0) GTEST_SKIP() << "no util-linux script(1)";
  TempDir tmp;
  std::string p = WriteText(tmp / "one.json", ScriptText(WaveDriver(), 0.5));
  // script(1) gives the command a pseudo-terminal; its output is the terminal's
  RunResult r = testing_util::Exec("script -qec '" + std::string(TB_TEACHBENCH_EXE) + " replay " + p + " --out " +
                                   tmp / "out" + " 2>&1 >/dev/null' /dev/null");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_THAT(r.out, HasSubstr("\r["));
  EXPECT_THAT(r.out, HasSubstr("1/1 runs 100%"));
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;  // only the final one
}

TEST(ReplayCliTest, KilledReplayLeavesAReadableIncompleteRecordingOnly) {
  TempDir tmp;
  std::string p = WriteText(tmp / "long.json", ScriptText(WaveDriver(), 600.0));
  pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::string out = tmp / "out";
    ::execl(TB_TEACHBENCH_EXE, TB_TEACHBENCH_EXE, "replay-one", p.c_str(), "--out", out.c_str(), "--quiet",
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  const std::string tmp_dir = tmp / ("out/long-0.tmp-" + std::to_string(pid));
  // wait until a couple of automatic flushes (every 0.5 s of simulated time) reached the file
  const std::string time_bin = tmp_dir + "/time.bin";
  for (int i = 0; i < 600; ++i) {
    std::error_code ec;
    if (fs::exists(time_bin) && fs::file_size(time_bin, ec) > 32 + 8 * 1500) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_FALSE(fs::exists(tmp / "out/long-0"));  // nothing that looks finished
  Recording rec = Recording::Open(tmp_dir);
  EXPECT_FALSE(rec.isComplete());
  EXPECT_FALSE(fs::exists(tmp_dir + "/summary.json"));
  const StreamData& t = rec.data("time");
  ASSERT_GE(t.rows(), 1500);
  for (Eigen::Index i = 0; i < t.rows(); ++i) ASSERT_NEAR(t(i, 0), 0.001 * double(i + 1), 1e-9);
  EXPECT_GE(rec.data("joint_positions.sawyer").rows(), 1000);
}

}  // namespace
}  // namespace tb
