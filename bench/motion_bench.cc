// DMP learn (7-D pose, 1000 samples) and rollout (1000 steps) times. The 1-D
// rollout is the baseline: report the others as ratios against it.
#include <cmath>

#include <benchmark/benchmark.h>

#include "engine/motion/dmp.h"
#include "engine/motion/dmp_pose.h"

namespace {

using namespace tb;

constexpr int kSamples = 1000;

Trajectory PoseDemo() {
  Trajectory d;
  d.times = Eigen::VectorXd::LinSpaced(kSamples, 0.0, 10.0);
  d.positions.resize(kSamples, 7);
  for (int k = 0; k < kSamples; ++k) {
    const double u = k / (kSamples - 1.0);
    const double mj = u * u * u * (10 - 15 * u + 6 * u * u);
    const Eigen::Quaterniond q(Eigen::AngleAxisd(1.0 * mj, Eigen::Vector3d(0.3, 1, 0).normalized()));
    d.positions.row(k) << 0.5 * mj, 0.2 * std::sin(M_PI * u), 0.8 - 0.1 * mj, q.w(), q.x(), q.y(),
        q.z();
  }
  return d;
}

Trajectory Columns(const Trajectory& d, int first, int count) {
  return Trajectory{d.times, d.positions.middleCols(first, count)};
}

void BM_Learn1D(benchmark::State& state) {
  const Trajectory demo = Columns(PoseDemo(), 0, 1);
  DmpLearnOptions o;
  o.bases = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(LearnDmp(demo, o));
}
BENCHMARK(BM_Learn1D)->Arg(4)->Arg(30);

void BM_LearnPose(benchmark::State& state) {
  const Trajectory demo = PoseDemo();
  DmpLearnOptions o;
  o.forcing = state.range(0) == 0 ? ForcingMode::kGaussian : ForcingMode::kRosLinear;
  const OrientationMode m = state.range(1) == 0 ? OrientationMode::kQuaternion
                                                : OrientationMode::kComponents;
  for (auto _ : state) benchmark::DoNotOptimize(LearnPoseDmp(demo, o, m));
}
// args: forcing (0 gaussian, 1 ros), orientation (0 quaternion, 1 components)
BENCHMARK(BM_LearnPose)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1});

// Baseline: 1000 steps of a 1-D DMP with 4 Gaussian bases.
void BM_Rollout1D(benchmark::State& state) {
  const Dmp dmp = LearnDmp(Columns(PoseDemo(), 0, 1), DmpLearnOptions{});
  DmpState st = dmp.makeState();
  Eigen::MatrixXd out(kSamples, 1);
  for (auto _ : state) {
    dmp.reset(st);
    dmp.rollout(st, 0.01, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_Rollout1D);

void BM_Rollout7D(benchmark::State& state) {
  DmpLearnOptions o;
  o.forcing = state.range(0) == 0 ? ForcingMode::kGaussian : ForcingMode::kRosLinear;
  const Dmp dmp = LearnDmp(PoseDemo(), o);
  DmpState st = dmp.makeState();
  Eigen::MatrixXd out(kSamples, 7);
  for (auto _ : state) {
    dmp.reset(st);
    dmp.rollout(st, 0.01, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_Rollout7D)->Arg(0)->Arg(1);

void BM_RolloutPose(benchmark::State& state) {
  DmpLearnOptions o;
  o.forcing = state.range(0) == 0 ? ForcingMode::kGaussian : ForcingMode::kRosLinear;
  const OrientationMode m = state.range(1) == 0 ? OrientationMode::kQuaternion
                                                : OrientationMode::kComponents;
  const PoseDmp dmp = LearnPoseDmp(PoseDemo(), o, m);
  PoseDmpState st = dmp.makeState();
  Eigen::MatrixXd out(kSamples, 7);
  for (auto _ : state) {
    dmp.reset(st);
    dmp.rollout(st, 0.01, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * kSamples);
}
BENCHMARK(BM_RolloutPose)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1});

}  // namespace
