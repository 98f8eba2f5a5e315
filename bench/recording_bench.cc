// Recording overhead and export throughput.
//
// BM_FillArrayBaseline copies the same per-step rows as BM_RecordAllStreams
// into a preallocated array (no I/O); the ratio of their times per step is the
// cost of recording. Rows are a 7-DOF arm's full set of streams: time (1),
// joint positions, velocities and targets (7 each), 8 link poses (56), 4
// contact group pairs (24) and a 10-column workflow stream: 112 float64 per step.
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <benchmark/benchmark.h>

#include "engine/recording/export.h"
#include "engine/recording/recording_writer.h"

namespace tb {
namespace {

struct StreamSpec {
  const char* name;
  StreamKind kind;
  int columns;
};

constexpr StreamSpec kStreams[] = {
    {"time", StreamKind::kTime, 1},
    {"q", StreamKind::kJointPositions, 7},
    {"qd", StreamKind::kJointVelocities, 7},
    {"q_target", StreamKind::kJointTargets, 7},
    {"link_poses", StreamKind::kLinkPoses, 56},
    {"contact", StreamKind::kContactForces, 24},
    {"workflow", StreamKind::kCustom, 10},
};
constexpr int kColumnsPerStep = 1 + 7 + 7 + 7 + 56 + 24 + 10;

std::string BenchDir(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("tb_recording_bench_" + name + "_" + std::to_string(::getpid())))
      .string();
}

std::vector<int> AddStreams(RecordingWriter& w) {
  std::vector<int> ids;
  for (const StreamSpec& s : kStreams) {
    std::vector<std::string> cols, units;
    for (int c = 0; c < s.columns; ++c) {
      cols.push_back("c" + std::to_string(c));
      units.push_back("");
    }
    ids.push_back(w.addStream(s.name, s.kind, cols, units, 1000));
  }
  return ids;
}

// The simulated state of one step: values change every step so nothing is
// optimised away.
void FillStep(int64_t step, double* values) {
  values[0] = 1e-3 * static_cast<double>(step);
  for (int i = 1; i < kColumnsPerStep; ++i) values[i] = values[0] + i;
}

void BM_FillArrayBaseline(benchmark::State& state) {
  const int64_t ring_steps = 1 << 14;  // 14 MB, larger than the caches like real output
  std::vector<double> out(static_cast<size_t>(ring_steps) * kColumnsPerStep);
  double values[kColumnsPerStep];
  int64_t step = 0;
  for (auto _ : state) {
    FillStep(step, values);
    double* dst = out.data() + (step % ring_steps) * kColumnsPerStep;
    const double* src = values;
    for (const StreamSpec& s : kStreams) {
      std::memcpy(dst, src, sizeof(double) * s.columns);
      dst += s.columns;
      src += s.columns;
    }
    benchmark::DoNotOptimize(out.data());
    ++step;
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * kColumnsPerStep * 8);
}
BENCHMARK(BM_FillArrayBaseline)->UseRealTime();

// Arg 0: no sync, 1: fdatasync at every automatic flush (every 0.5 s of sim time).
void BM_RecordAllStreams(benchmark::State& state) {
  std::string dir = BenchDir("append");
  std::filesystem::remove_all(dir);
  RecordingWriterOptions opt;
  opt.sync_to_disk = state.range(0) != 0;
  opt.flush_every_sim_s = 0.5;
  RecordingWriter w;
  w.create(dir, RecordingInfo{}, opt);
  std::vector<int> ids = AddStreams(w);
  w.start();
  double values[kColumnsPerStep];
  int64_t step = 0;
  for (auto _ : state) {
    FillStep(step, values);
    const double* src = values;
    for (size_t i = 0; i < ids.size(); ++i) {
      w.append(ids[i], src);
      src += kStreams[i].columns;
    }
    ++step;
  }
  w.close();  // after the timed loop: not counted
  std::filesystem::remove_all(dir);
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * kColumnsPerStep * 8);
}
// Real time: the writer thread's work shows up as contention, not as CPU time
// of the simulation thread.
BENCHMARK(BM_RecordAllStreams)->Arg(0)->Arg(1)->UseRealTime();

// A stand-in for one physics step of a 7-DOF arm (~20 us of dense math), so
// the overhead of recording is seen against the work it rides on.
double SyntheticPhysicsStep(Eigen::Matrix<double, 12, 12>& a, const Eigen::Matrix<double, 12, 12>& b) {
  for (int k = 0; k < 60; ++k) a = (a * b) * 0.5 + b;
  return a(0, 0);
}

// Steps per second of a simulation loop. Arg 0: no recording; 1: recording
// all streams; 2: recording with fdatasync at every automatic flush.
void BM_SimulationLoop(benchmark::State& state) {
  std::string dir = BenchDir("loop");
  std::filesystem::remove_all(dir);
  int mode = static_cast<int>(state.range(0));
  RecordingWriterOptions opt;
  opt.sync_to_disk = mode == 2;
  RecordingWriter w;
  std::vector<int> ids;
  if (mode > 0) {
    w.create(dir, RecordingInfo{}, opt);
    ids = AddStreams(w);
    w.start();
  }
  Eigen::Matrix<double, 12, 12> a = Eigen::Matrix<double, 12, 12>::Identity();
  Eigen::Matrix<double, 12, 12> b = Eigen::Matrix<double, 12, 12>::Constant(0.01);
  double values[kColumnsPerStep];
  int64_t step = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(SyntheticPhysicsStep(a, b));
    FillStep(step, values);
    if (mode > 0) {
      const double* src = values;
      for (size_t i = 0; i < ids.size(); ++i) {
        w.append(ids[i], src);
        src += kStreams[i].columns;
      }
    }
    ++step;
  }
  if (mode > 0) w.close();
  std::filesystem::remove_all(dir);
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_SimulationLoop)->Arg(0)->Arg(1)->Arg(2)->UseRealTime();

// A recording of `steps` steps of all streams, made once per export benchmark.
std::string MakeBenchRecording(int64_t steps, int64_t* bytes) {
  std::string dir = BenchDir("export_src");
  std::filesystem::remove_all(dir);
  RecordingWriterOptions opt;
  opt.sync_to_disk = false;
  RecordingWriter w;
  w.create(dir, RecordingInfo{}, opt);
  std::vector<int> ids = AddStreams(w);
  w.start();
  double values[kColumnsPerStep];
  for (int64_t step = 0; step < steps; ++step) {
    FillStep(step, values);
    for (int i = 0; i < kColumnsPerStep; ++i) values[i] = std::sin(values[i]);
    const double* src = values;
    for (size_t i = 0; i < ids.size(); ++i) {
      w.append(ids[i], src);
      src += kStreams[i].columns;
    }
  }
  w.close();
  *bytes = steps * kColumnsPerStep * 8;
  return dir;
}

// Bytes processed = float64 payload of the recording (MB/s of recorded data).
void BM_Export(benchmark::State& state) {
  ExportFormat format = static_cast<ExportFormat>(state.range(0));
  int64_t bytes = 0;
  std::string src = MakeBenchRecording(20000, &bytes);  // 20 s at 1 kHz, 18 MB
  std::string out = BenchDir("export_out");
  ExportOptions opt;
  opt.overwrite = true;
  Recording rec = Recording::Open(src);
  for (auto _ : state) {
    ExportRecordings({&rec}, format, out, opt);
  }
  state.SetBytesProcessed(state.iterations() * bytes);
  state.SetLabel(ExportFormatName(format));
  std::filesystem::remove_all(out);
  std::filesystem::remove_all(src);
}
BENCHMARK(BM_Export)
    ->Arg(static_cast<int>(ExportFormat::kCsv))
    ->Arg(static_cast<int>(ExportFormat::kHdf5))
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace tb
