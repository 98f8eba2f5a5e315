// NTU skeleton reading, calibration, generation and the L_p2 reward. Ratios:
// the reader against a bare strtod pass over the same text (what a
// simple reader would do), L_p2 against one forward-kinematics pass on the NAO model
// (what the reward cannot avoid).
#include <cstdlib>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "engine/model/kinematics.h"
#include "engine/model/urdf_loader.h"
#include "engine/skeleton/calibration.h"
#include "engine/skeleton/generator.h"
#include "engine/skeleton/ntu_skeleton.h"
#include "engine/workflows/teachme/rewards.h"

namespace {

const tb::RobotModel& Nao() {
  static const tb::RobotModel m = tb::LoadUrdf(std::string(TB_ASSETS_DIR) + "/robots/nao/nao_upper.urdf");
  return m;
}

// 300 frames (10 s) of waving with the default noise and a passer-by
const tb::GeneratedClip& Clip() {
  static const tb::GeneratedClip clip = [] {
    tb::SkeletonGeneratorOptions o;
    o.frames = 300;
    o.seed = 2;  // a clip with a second body
    return tb::GenerateSkeletonClip(Nao(), o);
  }();
  return clip;
}

const std::string& ClipText() {
  static const std::string text = tb::FormatNtuSkeleton(Clip().clip);
  return text;
}

void BM_StrtodBaseline(benchmark::State& state) {
  const std::string& text = ClipText();
  for (auto _ : state) {
    const char* p = text.c_str();
    char* end = nullptr;
    double sum = 0;
    while (true) {
      double v = std::strtod(p, &end);
      if (end == p) break;
      sum += v;
      p = end;
    }
    benchmark::DoNotOptimize(sum);
  }
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(text.size()));
}
BENCHMARK(BM_StrtodBaseline);

void BM_ParseNtuSkeleton(benchmark::State& state) {
  const std::string& text = ClipText();
  for (auto _ : state) {
    tb::NtuClip clip = tb::ParseNtuSkeleton(text, "bench.skeleton");
    benchmark::DoNotOptimize(clip.frames.data());
  }
  state.SetBytesProcessed(int64_t(state.iterations()) * int64_t(text.size()));
  state.counters["frames/s"] = benchmark::Counter(double(state.iterations()) * double(Clip().clip.frames.size()),
                                                  benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ParseNtuSkeleton);

void BM_ExtractAndCalibrate(benchmark::State& state) {
  for (auto _ : state) {
    tb::CalibratedClip c = tb::CalibrateClip(tb::ExtractMainBody(Clip().clip));
    benchmark::DoNotOptimize(c.frames.data());
  }
  state.counters["frames/s"] = benchmark::Counter(double(state.iterations()) * double(Clip().clip.frames.size()),
                                                  benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ExtractAndCalibrate);

void BM_NaoForwardKinematicsBaseline(benchmark::State& state) {
  const tb::RobotModel& m = Nao();
  std::vector<Eigen::Isometry3d> poses(m.links.size());
  Eigen::VectorXd q = Eigen::VectorXd::Constant(m.numDofs(), 0.2);
  for (auto _ : state) {
    q[0] += 1e-9;
    tb::forwardKinematics(m, q, poses);
    benchmark::DoNotOptimize(poses.data());
  }
}
BENCHMARK(BM_NaoForwardKinematicsBaseline);

void BM_Lp2Evaluate(benchmark::State& state) {
  tb::Lp2Reward reward(Nao());
  tb::CalibratedClip cal = tb::CalibrateClip(tb::ExtractMainBody(Clip().clip));
  const Eigen::MatrixXd& teacher = Clip().teacher;
  Eigen::VectorXd q(tb::kNaoArmJointCount);
  size_t i = 0;
  double sum = 0;
  for (auto _ : state) {
    const tb::SkeletonFrame& f = cal.frames[i];
    q = teacher.row(f.frame).transpose();
    sum += reward.evaluate(f.joints, q).L_p2;
    if (++i == cal.frames.size()) i = 0;
  }
  benchmark::DoNotOptimize(sum);
  state.counters["evals/s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Lp2Evaluate);

void BM_GenerateClip(benchmark::State& state) {
  tb::SkeletonGeneratorOptions o;
  o.frames = 300;
  for (auto _ : state) {
    tb::GeneratedClip g = tb::GenerateSkeletonClip(Nao(), o);
    benchmark::DoNotOptimize(g.clip.frames.data());
  }
  state.counters["frames/s"] =
      benchmark::Counter(double(state.iterations()) * double(o.frames), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_GenerateClip);

}  // namespace
