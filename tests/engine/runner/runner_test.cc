// RunReplay: byte-identical streams on every run, a complete run folder only
// at the end, and exports that an independent reader (h5py) agrees with.
#include "engine/runner/runner.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/core/csv.h"
#include "engine/core/error.h"
#include "engine/recording/recording.h"
#include "engine/runner/run_claim.h"
#include "tests/common/exec.h"
#include "tests/engine/runner/test_util.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

// The bundled joint_replay script shortened to 3 s (same scene, CSV, streams).
std::string ShortJointReplay(const TempDir& tmp, const std::string& extra_export = "") {
  std::string text = ReadText(std::string(TB_ASSETS_DIR) + "/scripts/joint_replay.json");
  text.replace(text.find("\"duration_s\": 10.0"), 18, "\"duration_s\": 3.0");
  text.replace(text.find("../trajectories/sawyer_wave.csv"), 31, BundledCsv());
  if (!extra_export.empty()) text.replace(text.find("\"export\": ["), 11, "\"export\": [" + extra_export + ", ");
  return WriteText(tmp / "joint_replay.json", text);
}

TEST(ReplayRunnerTest, SameScriptGivesByteIdenticalStreamsThreeTimes) {
  TempDir tmp;
  ReplayScript s = LoadReplayScript(ShortJointReplay(tmp)).at(0);
  std::vector<std::map<std::string, uint64_t>> hashes;
  std::vector<std::string> state;
  for (int run = 0; run < 3; ++run) {
    std::string out = tmp / ("out" + std::to_string(run));
    ReplayResult r = RunReplay(s, out);
    state.push_back(r.state_hash);
    std::map<std::string, uint64_t> h;
    for (const auto& e : fs::directory_iterator(out + "/joint_replay-0"))
      if (e.path().extension() == ".bin" || e.path().extension() == ".jsonl")
        h[e.path().filename().string()] = HashFile(e.path().string());
    hashes.push_back(h);
  }
  ASSERT_EQ(hashes[0].size(), 8u);  // time, 4 per-robot streams, link poses, contacts, markers
  EXPECT_EQ(hashes[0], hashes[1]);
  EXPECT_EQ(hashes[0], hashes[2]);
  EXPECT_EQ(state[0], state[1]);
  EXPECT_EQ(state[0], state[2]);
}

// A run folder is claimed by one process at a time ("<dir>.lock", flocked,
// holds its pid; run_claim_test.cc has the races against a second process):
// while a claim is held, another run into it is refused at once and nothing
// of the holder's is touched; a lock its process left behind is taken over;
// the claim is released when the run is committed.
TEST(ReplayRunnerTest, TwoWritersCannotBothWriteOneRun) {
  TempDir tmp;
  ReplayScript s = LoadReplayScript(ShortJointReplay(tmp)).at(0);
  const std::string dir = ReplayRunDir(s, tmp / "out");
  fs::create_directories(tmp / "out");
  {
    RunFolderClaim holder(dir);
    try {
      RunReplay(s, tmp / "out");
      FAIL() << "the second writer was not refused";
    } catch (const UserError& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr("another teachbench (pid " + std::to_string(::getpid()) +
                                                 ") is writing this run"));
    }
    EXPECT_FALSE(fs::exists(dir));
    EXPECT_TRUE(fs::exists(dir + ".lock"));  // the holder's claim stays
  }
  WriteText(dir + ".lock", RunLockText(999999999, "localhost"));  // left by a process that is gone
  const ReplayResult r = RunReplay(s, tmp / "out");
  EXPECT_TRUE(r.status.ok()) << r.status.text();
  EXPECT_FALSE(fs::exists(dir + ".lock"));
}

// Should anything that does not claim the folder (another program, an older
// teachbench) put a run there while this one ran, that run is kept and this
// one fails, with or without --overwrite (the commit used to remove it).
TEST(ReplayRunnerTest, ARunWrittenMeanwhileIsNeverReplaced) {
  TempDir tmp;
  ReplayScript s = LoadReplayScript(ShortJointReplay(tmp)).at(0);
  const std::string dir = ReplayRunDir(s, tmp / "out");
  for (bool overwrite : {false, true}) {
    SCOPED_TRACE(overwrite ? "--overwrite" : "no --overwrite");
    fs::remove_all(tmp / "out");
    ReplayRunOptions o;
    o.overwrite = overwrite;
    o.before_commit = [&] {  // the other process commits its run now
      fs::create_directories(dir);
      WriteText(dir + "/summary.json", "{\"theirs\": true}\n");
    };
    try {
      RunReplay(s, tmp / "out", o);
      FAIL() << "the run written meanwhile was replaced";
    } catch (const UserError& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr(dir + ": another process wrote this run while this one ran"));
    }
    EXPECT_EQ(ReadText(dir + "/summary.json"), "{\"theirs\": true}\n");
    for (const auto& e : fs::directory_iterator(tmp / "out"))
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
    EXPECT_FALSE(fs::exists(dir + ".lock"));
  }
}

TEST(ReplayRunnerTest, RunFolderIsCompleteWithSummaryAndNoTmpLeft) {
  TempDir tmp;
  ReplayScript s = LoadReplayScript(ShortJointReplay(tmp)).at(0);
  ReplayResult r = RunReplay(s, tmp / "out");
  EXPECT_EQ(r.dir, tmp / "out/joint_replay-0");
  EXPECT_EQ(r.steps, 3000);
  EXPECT_NEAR(r.sim_time_s, 3.0, 1e-9);
  for (const auto& e : fs::directory_iterator(tmp / "out"))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  Recording rec = Recording::Open(r.dir);
  EXPECT_TRUE(rec.isComplete());
  EXPECT_FALSE(rec.truncated());
  EXPECT_EQ(rec.data("time").rows(), 3000);
  EXPECT_EQ(rec.info().attributes.at("run"), "joint_replay-0");
  ASSERT_EQ(rec.markers().size(), 2u);
  EXPECT_EQ(rec.markers()[1].text, "replay end");
  ReplayResult back = ReplayResultFromJson(ReadText(r.dir + "/summary.json"));
  EXPECT_EQ(back.steps, 3000);
  EXPECT_EQ(back.state_hash, r.state_hash);
  EXPECT_TRUE(fs::exists(r.dir + "/export/csv/joint_positions.sawyer.csv"));
  // a second run replaces the first
  ReplayResult again = RunReplay(s, tmp / "out");
  EXPECT_EQ(again.state_hash, r.state_hash);
  // a folder that is not a run is never replaced
  fs::create_directories(tmp / "busy/joint_replay-0");
  WriteText(tmp / "busy/joint_replay-0/notes.txt", "mine");
  EXPECT_THROW(RunReplay(s, tmp / "busy"), UserError);
  EXPECT_TRUE(fs::exists(tmp / "busy/joint_replay-0/notes.txt"));
}

TEST(ReplayRunnerTest, Hdf5ExportReadsBackInH5pyWithTheCsvTargets) {
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3";
  TempDir tmp;
  ReplayScript s =
      LoadReplayScript(ShortJointReplay(tmp, "{\"format\": \"hdf5\", \"path\": \"export/run.h5\"}")).at(0);
  ReplayResult r = RunReplay(s, tmp / "out");
  // independent check: h5py reads the file, numpy recomputes the held CSV sample per step
  std::string py = WriteText(tmp / "check.py", R"(
import sys, h5py, numpy as np
h5, csv = sys.argv[1], sys.argv[2]
traj = np.loadtxt(csv, delimiter=",", skiprows=1)
with h5py.File(h5, "r") as f:
    d = f["data"]
    assert int(d.attrs["total"]) == 3000, d.attrs["total"]
    demo = d["demo_0"]
    assert int(demo.attrs["num_samples"]) == 3000
    states, actions = demo["states"][()], demo["actions"][()]
    assert states.shape == (3000, 14), states.shape
    assert actions.shape == (3000, 7), actions.shape
    assert demo["rewards"].shape == (3000,) and demo["dones"][()][-1] == 1
    t = demo["obs/time"][()][:, 0]
    assert np.allclose(t, 0.001 * np.arange(1, 3001), atol=1e-12)
    k = np.floor((t - 0.001) / 0.022 + 1e-6).astype(int)
    err = np.abs(actions - traj[k, 1:]).max()
    assert err < 1e-9, err
    # the arm follows: measured positions within 0.15 rad of the targets
    assert np.abs(states[:, :7] - actions).max() < 0.15
    assert demo["obs/tracking_error.sawyer"].shape == (3000, 7)
print("ok")
)");
  std::string cmd = "/usr/bin/python3 " + py + " " + r.dir + "/export/run.h5 " + BundledCsv() + " 2>&1";
  const testing_util::ExecResult run = testing_util::Exec(cmd);
  EXPECT_EQ(run.code, 0) << run.out;
  EXPECT_EQ(run.out, "ok\n");
}

}  // namespace
}  // namespace tb
