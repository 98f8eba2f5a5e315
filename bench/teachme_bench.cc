// TeachMe timings (TeachMe, n.d.). Baseline, measured in the same run: a plain Eigen
// forward pass of the 2x64 tanh actor (5 -> 64 -> 64 -> 5, float) on 64 states;
// every benchmark reports "x_baseline" (its time over the baseline's).
//   - a phase-3 update: 64 taught frames, 16 sampled actions each, 2 PPO epochs,
//     lr 1e-3; target < 50 ms (the paper's teacher took 1.2 s per frame, so the
//     teacher never waits); with the evaluation after it (5k frames per class),
//     as the teaching session's worker runs it;
//   - phase 2: one batch of 2048 one-step episodes (sample z_r, psi_r decode, FK
//     and L_p2 per frame, PPO 10 epochs); counter frames_per_s;
//   - the whole pretrain (phases 1 and 2, 500k phase-2 frames), once; target
//     < 5 min on a 2-core machine against the paper's 5 h. Skip it with
//     --benchmark_filter=-BM_Pretrain.
#include <chrono>

#include <benchmark/benchmark.h>

#include "engine/model/urdf_loader.h"
#include "engine/workflows/teachme/evaluation.h"
#include "engine/workflows/teachme/phases.h"
#include "engine/workflows/teachme/teaching.h"

namespace {

using namespace tb;

// Seconds per baseline pass, timed once: the Eigen actor forward on 64 states.
double BaselineSeconds() {
  static const double seconds = [] {
    const Eigen::MatrixXf w0 = Eigen::MatrixXf::Random(64, 5), w1 = Eigen::MatrixXf::Random(64, 64);
    const Eigen::MatrixXf w2 = Eigen::MatrixXf::Random(5, 64);
    const Eigen::VectorXf b0 = Eigen::VectorXf::Random(64), b1 = Eigen::VectorXf::Random(64);
    const Eigen::VectorXf b2 = Eigen::VectorXf::Random(5);
    const Eigen::MatrixXf x = Eigen::MatrixXf::Random(5, 64);
    Eigen::MatrixXf h0(64, 64), h1(64, 64), y(5, 64);
    double best = 1e9;
    for (int rep = 0; rep < 5; ++rep) {
      const auto t0 = std::chrono::steady_clock::now();
      constexpr int kPasses = 20000;
      for (int i = 0; i < kPasses; ++i) {
        h0.noalias() = w0 * x;
        h0 = (h0.colwise() + b0).array().tanh().matrix();
        h1.noalias() = w1 * h0;
        h1 = (h1.colwise() + b1).array().tanh().matrix();
        y.noalias() = w2 * h1;
        y.colwise() += b2;
        benchmark::DoNotOptimize(y.data());
      }
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / kPasses);
    }
    return best;
  }();
  return seconds;
}

void Ratio(benchmark::State& state, double seconds_per_iteration) {
  state.counters["x_baseline"] = seconds_per_iteration / BaselineSeconds();
}

const RobotModel& Nao() {
  static const RobotModel nao = LoadUrdf(NaoUrdfPath());
  return nao;
}

// Phases 1-2 on a small budget: weights that look like trained ones.
const TeachMeModels& Models() {
  static const TeachMeModels m = Pretrain(Nao(), PretrainOptionsForFrames(8192, 1));
  return m;
}

void BM_Baseline_EigenActorForward64(benchmark::State& state) {
  const Eigen::MatrixXf w0 = Eigen::MatrixXf::Random(64, 5), w1 = Eigen::MatrixXf::Random(64, 64);
  const Eigen::MatrixXf w2 = Eigen::MatrixXf::Random(5, 64);
  const Eigen::VectorXf b0 = Eigen::VectorXf::Random(64), b1 = Eigen::VectorXf::Random(64);
  const Eigen::VectorXf b2 = Eigen::VectorXf::Random(5);
  const Eigen::MatrixXf x = Eigen::MatrixXf::Random(5, 64);
  Eigen::MatrixXf h0(64, 64), h1(64, 64), y(5, 64);
  for (auto _ : state) {
    h0.noalias() = w0 * x;
    h0 = (h0.colwise() + b0).array().tanh().matrix();
    h1.noalias() = w1 * h0;
    h1 = (h1.colwise() + b1).array().tanh().matrix();
    y.noalias() = w2 * h1;
    y.colwise() += b2;
    benchmark::DoNotOptimize(y.data());
  }
  state.counters["baseline_us"] = BaselineSeconds() * 1e6;
}
BENCHMARK(BM_Baseline_EigenActorForward64)->Unit(benchmark::kMicrosecond);

void BM_Phase3Update(benchmark::State& state) {
  const TeachMeModels& m = Models();
  const SkeletonFrameSet frames = MakeTeachingFrames(Nao(), 64);
  const Eigen::MatrixXd z = m.encodeSkeletons(frames.features);
  const Phase3Trainer trainer(m.nao_vae, m.policy, Phase3Options{}, 1);
  double total = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    Phase3Trainer copy = trainer;  // the same update every iteration
    benchmark::DoNotOptimize(copy.update(z, frames.teacher));
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const double per = total / double(state.iterations());
  Ratio(state, per);
  state.counters["x_paper_frame_period"] = per / 1.2;  // the paper's teacher: 1.2 s per taught frame
}
BENCHMARK(BM_Phase3Update)->Unit(benchmark::kMillisecond);

// The worker's whole job in a teaching session: the update and the evaluation
// of the new policy on 5k held-out frames per class (the paper's Fig. 6 set).
void BM_Phase3UpdateAndEvaluation(benchmark::State& state) {
  const TeachMeModels& m = Models();
  const SkeletonFrameSet frames = MakeTeachingFrames(Nao(), 64);
  const Eigen::MatrixXd z = m.encodeSkeletons(frames.features);
  auto set = std::make_shared<const SkeletonFrameSet>(MakeEvaluationSet(Nao(), 5000));
  TeachMeEvaluator evaluator(Nao(), set, m.skeleton_vae);
  const Phase3Trainer trainer(m.nao_vae, m.policy, Phase3Options{}, 1);
  double total = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    Phase3Trainer copy = trainer;
    copy.update(z, frames.teacher);
    benchmark::DoNotOptimize(evaluator.evaluate(copy.policy(), copy.naoVae()));
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const double per = total / double(state.iterations());
  Ratio(state, per);
  state.counters["x_paper_frame_period"] = per / 1.2;
}
BENCHMARK(BM_Phase3UpdateAndEvaluation)->Unit(benchmark::kMillisecond);

void BM_Phase2Batch(benchmark::State& state) {
  const TeachMeModels& m = Models();
  GeneratedFrameSetOptions g;
  g.frames_per_class = 2048;
  const SkeletonFrameSet train = GenerateFrameSet(Nao(), g);
  Phase2Trainer trainer(Nao(), m.nao_vae, m.policy, m.encodeSkeletons(train.features), train.calibrated,
                        Phase2PpoOptions(), kPhase2Batch, 1);
  double total = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(trainer.step());
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const double per = total / double(state.iterations());
  Ratio(state, per);
  state.counters["frames_per_s"] = kPhase2Batch / per;
  // the paper: 0.04 s per phase-2 sample with V-REP
  state.counters["x_paper_speed"] = (kPhase2Batch / per) / (1.0 / 0.04);
}
BENCHMARK(BM_Phase2Batch)->Unit(benchmark::kMillisecond)->MinTime(5.0);

void BM_Pretrain500k(benchmark::State& state) {
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(Pretrain(Nao(), PretrainOptionsForFrames(500000, 1)));
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Ratio(state, s);
    state.counters["seconds"] = s;
    state.counters["x_paper_5h"] = s / (5 * 3600.0);
  }
}
BENCHMARK(BM_Pretrain500k)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
