// Workflow C (engine/workflows/ami): the fast estimator of seed 000's factors on
// a generated subject (171 samples; target under 5 ms, against the paper's 2-5
// minutes of DDPG training). Baseline in the same run: a naive 2-D grid search
// over (alpha, w') evaluating sum |phi - F_m| directly, alpha every 0.01 and w'
// on the estimator's coarse grid (it is also less exact). And one Mamdani
// inference of the bundled fuzzy rules (2 inputs, 7 rules, 2 x 1000 cells).
#include <cmath>

#include <benchmark/benchmark.h>

#include "engine/workflows/ami/estimator.h"
#include "engine/workflows/ami/fuzzy.h"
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

}  // namespace
