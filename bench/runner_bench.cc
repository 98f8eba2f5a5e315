// Replay benchmarks. Compare within one run: recording:1 vs recording:0 steps/s
// is the recording overhead; workers:2 vs workers:1 wall time is the sweep speed-up.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <benchmark/benchmark.h>

#include "engine/recording/export.h"
#include "engine/runner/runner.h"
#include "engine/runner/sim_recorder.h"
#include "engine/runner/worker_pool.h"
#include "engine/scene/scene.h"

namespace tb {
namespace {

namespace fs = std::filesystem;

std::string BenchDir(const std::string& name) {
  std::string d = (fs::temp_directory_path() / ("tb_replay_bench_" + std::to_string(::getpid()) + "_" + name)).string();
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// bed_bathing stepped with the arm servoing to a target, optionally recording every stream every step.
void BM_StepBedBathing(benchmark::State& state) {
  const bool record = state.range(0) != 0;
  const std::string dir = BenchDir("step");
  Simulation sim(LoadScene(ResolveScenePath("bed_bathing")));
  Eigen::VectorXd target = sim.world().q(0);
  target[0] += 0.3;
  sim.world().setJointTargets(0, target);
  std::unique_ptr<SimRecorder> rec;
  if (record) {
    rec = std::make_unique<SimRecorder>(sim);
    SimRecorderOptions opt;
    opt.writer.sync_to_disk = false;
    rec->create(dir + "/rec", RecordingInfo(), opt);
    rec->start();
  }
  for (auto _ : state) sim.step();
  if (rec) rec->close();
  state.SetItemsProcessed(state.iterations());
  fs::remove_all(dir);
}
BENCHMARK(BM_StepBedBathing)->ArgName("recording")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

std::string AssetsPath(const std::string& rel) { return std::string(TB_ASSETS_DIR_BENCH) + "/" + rel; }

// A 10 s joint replay recording (all streams, every 1 ms step), made once.
const std::string& SampleRecording() {
  static std::string dir = [] {
    std::string out = BenchDir("export_src");
    ReplayScript s = LoadReplayScript(AssetsPath("scripts/joint_replay.json")).at(0);
    s.exports.clear();
    return RunReplay(s, out).dir;
  }();
  return dir;
}

int64_t BinBytes(const std::string& dir) {
  int64_t n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".bin") n += int64_t(fs::file_size(e.path()));
  return n;
}

void BM_Export(benchmark::State& state) {
  const ExportFormat format = ExportFormat(state.range(0));
  const std::string src = SampleRecording();
  const std::string out = BenchDir("export_out") + "/out";
  ExportOptions opt;
  opt.overwrite = true;
  for (auto _ : state) ExportRecordings(std::vector<std::string>{src}, format, out, opt);
  state.SetBytesProcessed(state.iterations() * BinBytes(src));
  state.SetLabel(ExportFormatName(format));
  fs::remove_all(fs::path(out).parent_path());
}
BENCHMARK(BM_Export)->ArgName("format")->Arg(int(ExportFormat::kCsv))->Arg(int(ExportFormat::kHdf5))
    ->Unit(benchmark::kMillisecond);

#ifdef TB_TEACHBENCH_EXE
// A 4-point sweep (30 s of simulated time per point) run by 1 or 2 worker processes.
void BM_SweepWorkers(benchmark::State& state) {
  const int workers = int(state.range(0));
  const std::string dir = BenchDir("sweep");
  const std::string script = dir + "/sweep4.json";
  std::ofstream(script) << "{\"version\": 1, \"scene\": \"bed_bathing\", \"duration_s\": 30, \"driver\": "
                           "{\"type\": \"joint_trajectory\", \"robot\": \"sawyer\", \"csv\": \""
                        << AssetsPath("trajectories/sawyer_wave.csv")
                        << "\"}, \"sweep\": {\"driver.time_scale\": [1, 1.5, 2, 3]}}";
  for (auto _ : state) {
    std::vector<WorkerJob> jobs;
    for (int i = 0; i < 4; ++i)
      jobs.push_back({{TB_TEACHBENCH_EXE, "replay-one", script, "--index", std::to_string(i), "--out", dir + "/out",
                       "--quiet"}});
    std::vector<WorkerOutcome> outs = RunWorkerProcesses(jobs, workers, nullptr, nullptr);
    for (const WorkerOutcome& o : outs)
      if (o.exit_code != 0) state.SkipWithError(o.err.c_str());
  }
  fs::remove_all(dir);
}
BENCHMARK(BM_SweepWorkers)->ArgName("workers")->Arg(1)->Arg(2)->Iterations(2)->UseRealTime()->Unit(benchmark::kMillisecond);
#endif

}  // namespace
}  // namespace tb
