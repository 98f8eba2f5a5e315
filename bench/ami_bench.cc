// The AMI workflow (engine/workflows/ami): the fast estimator of Taghavi et al.'s factors on
// a generated subject (171 samples; target under 5 ms, against the paper's 2-5
// minutes of DDPG training). Baseline in the same run: a naive 2-D grid search
// over (alpha, w') evaluating sum |phi - F_m| directly, alpha every 0.01 and w'
// on the estimator's coarse grid (it is also less exact). And one Mamdani
// inference of the bundled fuzzy rules (2 inputs, 7 rules, 2 x 1000 cells).
// One DDPG training episode (Taghavi et al., n.d., Tables 1-2: 170 steps, an update each),
// as a ratio against the fast estimator's whole answer timed in the same run,
// and 3000 episodes (Figs. 3 and 6) against the paper's 2-5 minutes.
#include <chrono>
#include <cmath>

#include <benchmark/benchmark.h>

#include "engine/learning/backend.h"
#include "engine/workflows/ami/ddpg_estimator.h"

#include "engine/workflows/ami/estimator.h"
#include "engine/workflows/ami/fist_bump.h"
#include "engine/workflows/ami/fuzzy.h"
#include "engine/workflows/ami/gru_generator.h"
#include "engine/workflows/ami/multijoint.h"
#include "engine/workflows/ami/people.h"

namespace {

using namespace tb;

struct Case {
  FourierSeries elbow;
  Eigen::VectorXd person;
};

Case MakeCase(int subject) {
  const FourierMotion def = DefaultHammering();
  const SubjectSpec spec = GeneratedSubjectSpecs()[static_cast<size_t>(subject)];
  Case c;
  c.elbow = def.joints[3].series;
  c.person = GenerateSubject(def, spec).angles.col(3);
  return c;
}

void BM_FastEstimator(benchmark::State& state) {
  const Case c = MakeCase(static_cast<int>(state.range(0)));
  FastEstimator est;
  for (auto _ : state) benchmark::DoNotOptimize(est.estimate(c.elbow, c.person, SafeRange{}).w);
  state.counters["loss_evaluations"] = est.evaluations();
}
// subjects: 1 = slow_02, 11 = fast_01, 17 = weighted_01
BENCHMARK(BM_FastEstimator)->Arg(1)->Arg(11)->Arg(17)->Unit(benchmark::kMillisecond);

void BM_NaiveGridSearch2D(benchmark::State& state) {
  const Case c = MakeCase(static_cast<int>(state.range(0)));
  const SafeRange r;
  const int n = static_cast<int>(c.person.size());
  const double step = M_PI / (4.0 * n);
  for (auto _ : state) {
    double best = 1e300, best_a = 0, best_w = 0;
    for (double w = r.w_min; w <= r.w_max; w += step)
      for (double a = r.alpha_min; a <= r.alpha_max + 1e-12; a += 0.01) {
        const double l = AbsImitationLoss(c.elbow, c.person, a, w);
        if (l < best) {
          best = l;
          best_a = a;
          best_w = w;
        }
      }
    benchmark::DoNotOptimize(best_a + best_w);
  }
}
BENCHMARK(BM_NaiveGridSearch2D)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_DdpgEpisode(benchmark::State& state) {
  if (!TorchAvailable()) {
    state.SkipWithError(NoTorchMessage());
    return;
  }
  const Case c = MakeCase(static_cast<int>(state.range(0)));
  // the baseline, in this run: the fast estimator's whole answer
  FastEstimator fast;
  const int kFast = 50;
  const auto f0 = std::chrono::steady_clock::now();
  for (int k = 0; k < kFast; ++k) benchmark::DoNotOptimize(fast.estimate(c.elbow, c.person, SafeRange{}).w);
  const double fast_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - f0).count() / kFast;
  DdpgFactorLearner learner(c.elbow, c.person, SafeRange{}, DdpgLearnerOptions{}, 1);
  learner.trainEpisode();  // past the warm-up: every step updates
  int episodes = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) {
    benchmark::DoNotOptimize(learner.trainEpisode().reward);
    ++episodes;
  }
  const double episode_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / episodes;
  state.counters["fast_estimates_per_episode"] = episode_s / fast_s;
  state.counters["s_for_3000_episodes"] = 3000 * episode_s;  // Taghavi et al., n.d.: 2-5 minutes
}
// subjects: 1 = slow_02, 11 = fast_01
BENCHMARK(BM_DdpgEpisode)->Arg(11)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(20);

void BM_FuzzyInference(benchmark::State& state) {
  const FuzzyEngine e = FuzzyEngine::Load(std::string(TB_ASSETS_DIR) + "/ami/fuzzy_rules.json");
  double in[2] = {25.8, 1.0}, out[2];
  for (auto _ : state) {
    e.infer(in, out);
    benchmark::DoNotOptimize(out[0] + out[1]);
    in[0] = in[0] > 60 ? 10 : in[0] + 0.5;
  }
}
BENCHMARK(BM_FuzzyInference);

// ---- Multi-Joint AMI's multi-joint loop ---------------------------------------------------
// Baseline: sampling the 4-joint Fourier reference for 180 samples (what the
// GRU's reference replaces). The GRU generator's 180 samples (the CLI's
// default: 5 GRU layers of 32, 5 dense layers; and the GruSpec default of 64),
// one training epoch on the 270 training sequences, the multi-joint SODTW of a
// 180-sample recording and the GRU input vector (3 Fourier fits' worth).

void BM_FourierReference180Baseline(benchmark::State& state) {
  const FourierMotion m = FistBumpReference(FistBumpSpeed::kNormal, 180);
  for (auto _ : state) benchmark::DoNotOptimize(m.sample());
}
BENCHMARK(BM_FourierReference180Baseline)->Unit(benchmark::kMicrosecond);

AmiGruGenerator MakeGenerator(int hidden) {
  AmiGruTrainOptions o;
  o.epochs = 0;
  o.gru_hidden = o.dense_hidden = hidden;
  static const AmiGruDataset d = FistBumpTrainingSet({1});
  return AmiGruTraining(d, o).generator();
}

void BM_AmiGruGenerate180(benchmark::State& state) {
  if (!TorchAvailable()) {
    state.SkipWithError("built without libtorch");
    return;
  }
  UseOneTorchThread();
  const AmiGruGenerator g = MakeGenerator(int(state.range(0)));
  const Eigen::VectorXd f = g.features(FistBumpReference(FistBumpSpeed::kNormal, 180).sample(), "bench");
  for (auto _ : state) benchmark::DoNotOptimize(g.generate(f, 180));
}
BENCHMARK(BM_AmiGruGenerate180)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

void BM_AmiGruTrainingEpoch(benchmark::State& state) {
  if (!TorchAvailable()) {
    state.SkipWithError("built without libtorch");
    return;
  }
  UseOneTorchThread();
  const AmiGruDataset d = FistBumpTrainingSet();
  AmiGruTrainOptions o;
  AmiGruTraining t(d, o);
  for (auto _ : state) benchmark::DoNotOptimize(t.epoch());
}
BENCHMARK(BM_AmiGruTrainingEpoch)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_MultiJointSodtw180(benchmark::State& state) {
  const Eigen::MatrixXd ref = FistBumpReference(FistBumpSpeed::kNormal, 180).sample();
  const Eigen::MatrixXd person = GenerateFistBump(FistBumpSubjects()[11], FistBumpSpeed::kNormal, 1, 1, 180).angles;
  const Eigen::VectorXd k = FistBumpWeights();
  for (auto _ : state) benchmark::DoNotOptimize(MultiJointSodtw(ref, person, k, "bench").cost);
}
BENCHMARK(BM_MultiJointSodtw180)->Unit(benchmark::kMicrosecond);

void BM_GruInputFeatures(benchmark::State& state) {
  const Eigen::MatrixXd person = GenerateFistBump(FistBumpSubjects()[11], FistBumpSpeed::kNormal, 1, 1, 180).angles;
  for (auto _ : state) benchmark::DoNotOptimize(GruInputFeatures(person, 3, "bench"));
}
BENCHMARK(BM_GruInputFeatures)->Unit(benchmark::kMicrosecond);

}  // namespace
