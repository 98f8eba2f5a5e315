// `teachbench replay --slurm`, `replay-collect` and OUT/summary.json through the
// real executable. The cluster test runs a 4-point sweep on a real single-node
// Slurm cluster (scripts/slurm_local.sh: munged, slurmctld and slurmd on this
// host) and checks its recordings are byte-identical to a local --jobs 2 run.
// It uses a running cluster, or starts one (root only) and stops it after;
// without root or the packages it skips, unless TB_REQUIRE_SLURM=1 (CI).
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/recording/recording.h"
#include "engine/runner/slurm.h"
#include "engine/runner/sweep_summary.h"
#include "tests/engine/runner/test_util.h"

namespace tb {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct RunResult {
  int code;
  std::string out;  // stdout
  std::string err;  // stderr
};

// `ENV EXE ARGS` in a shell (ENV: "NAME=value ..." or empty).
RunResult Exec(const std::string& args, const std::string& tmp, const std::string& env = "") {
  const std::string err_file = tmp + "/stderr.txt";
  std::string cmd = env + (env.empty() ? "" : " ") + std::string(TB_TEACHBENCH_EXE) + " " + args + " 2>" + err_file;
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, ReadText(err_file)};
}

// `bash scripts/slurm_local.sh VERB`: exit status and stdout.
std::pair<int, std::string> SlurmLocal(const std::string& verb, const std::string& err_file) {
  const std::string cmd = "bash " + std::string(TB_SOURCE_DIR) + "/scripts/slurm_local.sh " + verb + " 2>" + err_file;
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  int status = pclose(p);
  while (!out.empty() && out.back() == '\n') out.pop_back();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// The table without its RTF column (wall-clock), one row per line.
std::string TableWithoutRtf(const std::string& table) {
  std::istringstream in(table);
  std::string line, out;
  while (std::getline(in, line)) {
    std::istringstream cols(line);
    std::string c;
    int i = 0;
    while (cols >> c)
      if (i++ != 3) out += c + " ";
    out += "\n";
  }
  return out;
}

// The stream files of a run folder (name -> bytes): what must be byte-identical.
std::map<std::string, std::string> StreamFiles(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".bin" || name == "markers.jsonl") files[name] = ReadText(e.path().string());
  }
  return files;
}

std::string SweepScript(const TempDir& tmp, int points) {
  std::string scales;
  for (int i = 0; i < points; ++i) scales += (i ? ", " : "") + std::to_string(1.0 + 0.5 * i);
  return WriteText(tmp / "sweep.json",
                   ScriptText(WaveDriver(), 1.0, ", \"sweep\": {\"driver.time_scale\": [" + scales + "]}"));
}

TEST(ReplaySlurmTest, SlurmWithoutSbatchIsOneLineAndExit2) {
  TempDir tmp;
  const std::string p = SweepScript(tmp, 2);
  RunResult r = Exec("replay " + p + " --out " + tmp / "out --slurm", tmp.path(), "PATH=" + tmp / "empty");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "teachbench: error: --slurm: sbatch not found on PATH; run this on a Slurm login node, or drop --slurm to "
            "run here\n");
  EXPECT_FALSE(fs::exists(tmp / "out"));
  // options that only mean something with --slurm
  r = Exec("replay " + p + " --out " + tmp / "out --partition debug", tmp.path());
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--partition: needs --slurm"));
}

TEST(ReplaySlurmTest, LocalSweepWritesOutSummaryJsonAndCollectPrintsTheSameTable) {
  TempDir tmp;
  const std::string p = SweepScript(tmp, 3);
  RunResult local = Exec("replay " + p + " --out " + tmp / "out --jobs 2 --quiet", tmp.path());
  ASSERT_EQ(local.code, 0) << local.err;
  SweepSummary s = SweepSummaryFromJson(ReadFile(tmp / "out/summary.json"), "summary.json");
  EXPECT_EQ(s.out, tmp / "out");
  ASSERT_EQ(s.runs.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(s.runs[size_t(i)].has_result);
    EXPECT_EQ(s.runs[size_t(i)].planned.run, "sweep-" + std::to_string(i));
    EXPECT_EQ(s.runs[size_t(i)].result.steps, 1000);  // 1 s at 1 ms
    EXPECT_TRUE(s.runs[size_t(i)].result.status.ok()) << s.runs[size_t(i)].result.status.text();
  }
  EXPECT_EQ(FormatReplayTable(s), local.out);

  // replay-collect finds the runs without a plan and prints the same table
  fs::remove(tmp / "out/summary.json");
  RunResult collect = Exec("replay-collect " + tmp / "out", tmp.path());
  ASSERT_EQ(collect.code, 0) << collect.err;
  EXPECT_EQ(collect.out, local.out);
  EXPECT_TRUE(fs::exists(tmp / "out/summary.json"));

  // a run that is missing afterwards is reported, exit 1
  fs::create_directories(tmp / "out/slurm");
  WriteText(tmp / "out/slurm/runs.json",
            SweepPlanToJson({{"sweep-0", p, 0}, {"sweep-1", p, 1}, {"sweep-2", p, 2}, {"sweep-3", p, 3}}));
  collect = Exec("replay-collect " + tmp / "out", tmp.path());
  EXPECT_EQ(collect.code, 1);
  EXPECT_THAT(collect.out, HasSubstr("sweep-3: failed (exit -1): no summary.json and no log"));
  EXPECT_THAT(collect.err, HasSubstr("teachbench: error: sweep-3: failed"));
}

class SlurmCluster {
 public:
  // Empty skip_reason: the cluster is up and SLURM_CONF points at it.
  explicit SlurmCluster(const std::string& tmp) : err_file_(tmp + "/slurm_local.txt") {
    auto [code, conf] = SlurmLocal("status", err_file_);
    if (code != 0) {
      std::tie(code, conf) = SlurmLocal("start", err_file_);
      if (code != 0) {
        skip_reason_ = "cannot start a local Slurm cluster (scripts/slurm_local.sh start, exit " +
                       std::to_string(code) + "): " + ReadText(err_file_);
        return;
      }
      started_ = true;
    } else {
      conf = SlurmLocal("conf", err_file_).second;
    }
    ::setenv("SLURM_CONF", conf.c_str(), 1);
  }
  ~SlurmCluster() {
    if (started_) SlurmLocal("stop", err_file_);
  }
  const std::string& skipReason() const { return skip_reason_; }

 private:
  std::string err_file_;
  std::string skip_reason_;
  bool started_ = false;
};

TEST(ReplaySlurmTest, FourPointSweepOnARealClusterMatchesALocalRunByteForByte) {
  TempDir tmp;
  SlurmCluster cluster(tmp.path());
  if (!cluster.skipReason().empty()) {
    const char* require = std::getenv("TB_REQUIRE_SLURM");
    if (require && std::string(require) == "1") FAIL() << cluster.skipReason();
    GTEST_SKIP() << cluster.skipReason();
  }
  const std::string p = SweepScript(tmp, 4);
  RunResult local = Exec("replay " + p + " --out " + tmp / "local --jobs 2 --quiet", tmp.path());
  ASSERT_EQ(local.code, 0) << local.err;
  RunResult slurm = Exec("replay " + p + " --out " + tmp / "slurm --slurm --wait --quiet", tmp.path());
  ASSERT_EQ(slurm.code, 0) << slurm.err << ReadText(tmp / "slurm/slurm/collect.out");
  EXPECT_THAT(slurm.err, HasSubstr("slurm: array job "));
  EXPECT_THAT(slurm.err, HasSubstr("(4 tasks)"));

  for (int i = 0; i < 4; ++i) {
    const std::string run = "sweep-" + std::to_string(i);
    std::map<std::string, std::string> a = StreamFiles(tmp / ("local/" + run));
    std::map<std::string, std::string> b = StreamFiles(tmp / ("slurm/" + run));
    EXPECT_GE(a.size(), 5u);  // time, joint positions/velocities/targets, tracking error, ...
    ASSERT_EQ(a.size(), b.size()) << run;
    for (const auto& [name, bytes] : a) {
      ASSERT_TRUE(b.count(name)) << run << "/" << name;
      EXPECT_TRUE(bytes == b[name]) << run << "/" << name << " differs";
    }
    EXPECT_TRUE(Recording::Open(tmp / ("slurm/" + run)).isComplete());
    EXPECT_EQ(ReadText(tmp / ("slurm/slurm/logs/task-" + std::to_string(i) + ".exit")), "0\n");
  }

  // one summary.json layout for both; the same table but for the wall-clock column
  SweepSummary a = SweepSummaryFromJson(ReadFile(tmp / "local/summary.json"), "local");
  SweepSummary b = SweepSummaryFromJson(ReadFile(tmp / "slurm/summary.json"), "slurm");
  ASSERT_EQ(a.runs.size(), 4u);
  ASSERT_EQ(b.runs.size(), 4u);
  for (size_t i = 0; i < 4; ++i) {
    ASSERT_TRUE(b.runs[i].has_result);
    EXPECT_EQ(b.runs[i].result.steps, a.runs[i].result.steps);
    EXPECT_EQ(b.runs[i].result.state_hash, a.runs[i].result.state_hash);
    EXPECT_EQ(b.runs[i].result.rms_tracking_error, a.runs[i].result.rms_tracking_error);
  }
  std::string expected = local.out;
  for (size_t pos; (pos = expected.find(tmp / "local/")) != std::string::npos;)
    expected.replace(pos, (tmp / "local/").size(), tmp / "slurm/");
  EXPECT_EQ(TableWithoutRtf(slurm.out), TableWithoutRtf(expected));
  EXPECT_EQ(TableWithoutRtf(ReadText(tmp / "slurm/slurm/collect.out")), TableWithoutRtf(expected));
  EXPECT_TRUE(fs::exists(tmp / "slurm/slurm/jobs.json"));

  // a second submission into the same folder is refused
  RunResult again = Exec("replay " + p + " --out " + tmp / "slurm --slurm", tmp.path());
  EXPECT_EQ(again.code, 2);
  EXPECT_THAT(again.err, HasSubstr("slurm: already holds a submitted sweep"));
}

}  // namespace
}  // namespace tb
