// DTW cells per second at N = 171 (three default hammering cycles) and N = 3000,
// and SODTW's per-sample update (M = 60, 4 joints; target under 5 us) against
// recomputing the open segment's batch DTW for every new sample.
// Baseline: a naive full-matrix DTW (a fresh (N+1) x (N+1) matrix per call,
// row by row) in the same run; report the others as ratios against it. The
// issue's reference point is dtaidistance's C core at ~190 Mcells/s.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "engine/motion/dtw.h"
#include "engine/motion/sodtw.h"

namespace {

using namespace tb;

Eigen::VectorXd RandomWalk(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> step(0.0, 0.05);
  Eigen::VectorXd x(n);
  double v = 0.0;
  for (int i = 0; i < n; ++i) x[i] = (v += step(rng));
  return x;
}

double NaiveDtw(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const int n = static_cast<int>(a.size()), m = static_cast<int>(b.size());
  std::vector<double> D((n + 1) * static_cast<size_t>(m + 1), std::numeric_limits<double>::infinity());
  D[0] = 0.0;
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= m; ++j)
      D[i * (m + 1) + j] = std::abs(a[i - 1] - b[j - 1]) +
                           std::min({D[(i - 1) * (m + 1) + j - 1], D[(i - 1) * (m + 1) + j], D[i * (m + 1) + j - 1]});
  return D[n * (m + 1) + m];
}

void SetCells(benchmark::State& state, int n) {
  state.counters["cells_per_s"] =
      benchmark::Counter(static_cast<double>(n) * n, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_DtwNaiveFullMatrix(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Eigen::VectorXd a = RandomWalk(n, 1), b = RandomWalk(n, 2);
  for (auto _ : state) benchmark::DoNotOptimize(NaiveDtw(a, b));
  SetCells(state, n);
}
BENCHMARK(BM_DtwNaiveFullMatrix)->Arg(171)->Arg(3000);

// The wavefront with the vector kernel (arg 1) or the scalar loop (arg 0).
void BM_Dtw(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Eigen::VectorXd a = RandomWalk(n, 1), b = RandomWalk(n, 2);
  DtwWorkspace ws;
  DtwOptions o;
  o.cost = state.range(2) ? DtwCost::kSquared : DtwCost::kAbs;
  DtwUseVectorKernel(state.range(1) != 0);
  for (auto _ : state) benchmark::DoNotOptimize(Dtw(a.data(), n, b.data(), n, o, ws));
  DtwUseVectorKernel(true);
  SetCells(state, n);
}
// args: N, vector kernel, squared cost
BENCHMARK(BM_Dtw)->Args({171, 1, 0})->Args({3000, 1, 0})->Args({171, 0, 0})->Args({3000, 0, 0})->Args({171, 1, 1})->Args({3000, 1, 1});

// With a Sakoe-Chiba window of 10 % of N: cells/s counted over the band only.
void BM_DtwWindow(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), w = n / 10;
  const Eigen::VectorXd a = RandomWalk(n, 1), b = RandomWalk(n, 2);
  DtwWorkspace ws;
  DtwOptions o;
  o.window = w;
  for (auto _ : state) benchmark::DoNotOptimize(Dtw(a.data(), n, b.data(), n, o, ws));
  const double band = static_cast<double>(n) * (2 * w + 1) - static_cast<double>(w) * (w + 1);
  state.counters["cells_per_s"] = benchmark::Counter(band, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_DtwWindow)->Arg(171)->Arg(3000);

// The full matrix kept for the path (no path copied out).
void BM_DtwWithPathMatrix(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Eigen::VectorXd a = RandomWalk(n, 1), b = RandomWalk(n, 2);
  DtwWorkspace ws;
  for (auto _ : state) benchmark::DoNotOptimize(DtwWithPath(a, b, DtwOptions{}, ws).cost);
  SetCells(state, n);
}
BENCHMARK(BM_DtwWithPathMatrix)->Arg(171)->Arg(3000);

// Four joints (Euclidean norm per sample).
void BM_Dtw4Dims(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Eigen::MatrixXd a(n, 4), b(n, 4);
  for (int k = 0; k < 4; ++k) {
    a.col(k) = RandomWalk(n, 10 + k);
    b.col(k) = RandomWalk(n, 20 + k);
  }
  DtwWorkspace ws;
  for (auto _ : state) benchmark::DoNotOptimize(Dtw(a, b, DtwOptions{}, ws));
  SetCells(state, n);
}
BENCHMARK(BM_Dtw4Dims)->Arg(171)->Arg(3000);

// SODTW: one person sample per iteration, reference cycle of M = 60, 4 joints.
Eigen::MatrixXd Cycle(int m, int joints) {
  Eigen::MatrixXd r(m, joints);
  for (int i = 0; i < m; ++i)
    for (int x = 0; x < joints; ++x) r(i, x) = 0.4 * std::cos(2 * M_PI * i / m + x);
  return r;
}

void BM_SodtwPush(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0)), joints = static_cast<int>(state.range(1));
  SodtwTracker t(Cycle(m, joints), Eigen::VectorXd::Constant(joints, 1.0 / joints), 0.0);
  t.setPersonPhase(2 * M_PI / m * 0.9, 0.0);
  std::vector<double> y(static_cast<size_t>(joints));
  long j = 0;
  for (auto _ : state) {
    for (int x = 0; x < joints; ++x) y[static_cast<size_t>(x)] = 0.4 * std::cos(0.094 * j + x);
    benchmark::DoNotOptimize(t.push(y.data()));
    ++j;
  }
}
BENCHMARK(BM_SodtwPush)->Args({60, 4})->Args({60, 1});

// Baseline: the batch DTW of a 30-sample open segment (a half cycle, the
// mean open length) against the 60-sample reference, all 4 joints.
void BM_SodtwBatchRecompute(benchmark::State& state) {
  const int m = 60, joints = 4, n = 30;
  const Eigen::MatrixXd ref = Cycle(m, joints), seg = Cycle(n, joints);
  DtwWorkspace ws;
  for (auto _ : state) {
    double s = 0.0;
    for (int x = 0; x < joints; ++x) s += Dtw(ref.col(x).data(), m, seg.col(x).data(), n, DtwOptions{}, ws);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_SodtwBatchRecompute);

}  // namespace
