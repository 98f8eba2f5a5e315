#include "engine/workflows/ami/fist_bump.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"
#include "engine/motion/sodtw.h"
#include "engine/workflows/ami/draws.h"
#include "engine/workflows/ami/multijoint.h"
#include "engine/workflows/ami/people.h"

namespace tb {

namespace {

constexpr double kPi = 3.14159265358979323846;

// One joint's fist bump: a0 + s [cos(theta + p1) + r cos(2 theta + p2)], s
// chosen so that the range is `range` (rad).
FourierSeries Joint(double w, double a0, double range, double r, double p1, double p2) {
  FourierSeries f;
  f.w = w;
  f.a0 = a0;
  f.a = Eigen::Vector2d(std::cos(p1), r * std::cos(p2));
  f.b = Eigen::Vector2d(-std::sin(p1), -r * std::sin(p2));
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < 3600; ++i) {
    const double v = f.bracket(2.0 * kPi * i / 3600.0);
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  const double s = range / (hi - lo);
  f.a *= s;
  f.b *= s;
  return f;
}

}  // namespace

const char* FistBumpSpeedName(FistBumpSpeed s) {
  switch (s) {
    case FistBumpSpeed::kSlow: return "slow";
    case FistBumpSpeed::kNormal: return "normal";
    case FistBumpSpeed::kFast: return "fast";
  }
  return "normal";
}

FistBumpSpeed ParseFistBumpSpeed(const std::string& name, const std::string& place) {
  if (name == "slow") return FistBumpSpeed::kSlow;
  if (name == "normal") return FistBumpSpeed::kNormal;
  if (name == "fast") return FistBumpSpeed::kFast;
  ThrowUserError(place, "", "expected slow, normal or fast, got '" + name + "'");
}

int FistBumpCycleSamples(FistBumpSpeed s) {
  switch (s) {
    case FistBumpSpeed::kSlow: return 90;
    case FistBumpSpeed::kNormal: return kFistBumpCycle;
    case FistBumpSpeed::kFast: return 45;
  }
  return kFistBumpCycle;
}

FourierMotion FistBumpReference(FistBumpSpeed speed, int samples) {
  const double w = 2.0 * kPi / FistBumpCycleSamples(speed);
  FourierMotion m;
  m.sample_period_s = kAmiSamplePeriod;
  m.samples = samples;
  // Starts with the arm down and the elbow flexed (phase 0 = the cycle's start):
  // alpha rises (the arm lifts forward) while gamma falls (the elbow extends
  // into the bump), the elbow a little behind the shoulder; the punch is
  // quicker than the return (the second harmonics).
  m.joints.push_back({"shoulder_alpha", Joint(w, 0.55, 0.80, 0.12, kPi, 0.5 * kPi)});
  m.joints.push_back({"shoulder_beta", Joint(w, 0.20, 0.05, 0.10, kPi, 0.0)});
  m.joints.push_back({"elbow_theta", Joint(w, 0.05, 0.13, 0.20, kPi + 0.3, 0.0)});
  m.joints.push_back({"elbow_gamma", Joint(w, 1.00, 0.85, 0.15, 0.4, 0.5 * kPi + 0.8)});
  return m;
}

std::vector<FistBumpSubject> FistBumpSubjects(unsigned long long seed) {
  AmiDraws d(seed * 7919ULL + 17ULL);
  std::vector<FistBumpSubject> out;
  for (int k = 1; k <= kFistBumpSubjects; ++k) {
    FistBumpSubject s;
    s.number = k;
    s.train = k <= kFistBumpTrainSubjects;
    s.amplitude = d.uniform(0.9, 1.1);
    for (int j = 0; j < 4; ++j) s.offset[j] = 0.02 * d.normal();
    s.noise_rad = d.uniform(0.01, 0.025);
    s.tremor_rad = d.uniform(0.003, 0.01);
    s.tremor_hz = d.uniform(8.0, 12.0);
    // slow: they rush and wander; normal: close; fast: a little behind
    s.speed_ratio[0] = 1.0 + d.uniform(0.08, 0.2);
    s.speed_ratio[1] = 1.0 + 0.03 * d.normal();
    s.speed_ratio[2] = 1.0 - d.uniform(0.0, 0.06);
    s.speed_wander[0] = d.uniform(0.06, 0.1);
    s.speed_wander[1] = d.uniform(0.01, 0.02);
    s.speed_wander[2] = d.uniform(0.01, 0.02);
    s.amplitude_wander[0] = d.uniform(0.08, 0.14);
    s.amplitude_wander[1] = d.uniform(0.04, 0.06);
    s.amplitude_wander[2] = d.uniform(0.03, 0.05);
    s.lag_rad[0] = d.uniform(0.2, 0.5);
    s.lag_rad[1] = d.uniform(0.1, 0.3);
    s.lag_rad[2] = d.uniform(0.1, 0.3);
    s.seed = seed * 1000003ULL + 500ULL + static_cast<unsigned long long>(k);
    out.push_back(s);
  }
  return out;
}

JointRecording GenerateFistBump(const FistBumpSubject& s, FistBumpSpeed speed, double amplitude_factor,
                                double frequency_factor, int n) {
  const int m = static_cast<int>(speed);
  const FourierMotion ref = FistBumpReference(speed, n);
  AmiDraws d(s.seed * 3ULL + static_cast<unsigned long long>(m));
  const std::vector<double> ww = d.wander(n, 25.0), wa = d.wander(n, 25.0);
  const double w = ref.joints[0].series.w * s.speed_ratio[m] * frequency_factor;
  const double tremor_w = 2.0 * kPi * s.tremor_hz * kAmiSamplePeriod;
  const double tremor_phase = d.uniform(0.0, 2.0 * kPi);
  JointRecording rec;
  rec.source = "fist_bump_" + std::to_string(s.number) + "_" + FistBumpSpeedName(speed);
  rec.joints = kZenoArmJoints;
  rec.angles.resize(n, 4);
  double theta = 0.0;
  for (int i = 0; i < n; ++i) {
    const size_t u = static_cast<size_t>(i);
    const double scale = s.amplitude * amplitude_factor * (1.0 + s.amplitude_wander[m] * wa[u]);
    const double tremor = s.tremor_rad * std::sin(tremor_w * i + tremor_phase);
    for (int j = 0; j < 4; ++j) {
      const FourierSeries& f = ref.joints[static_cast<size_t>(j)].series;
      rec.angles(i, j) = f.a0 + s.offset[j] + scale * f.bracket(theta - s.lag_rad[m]) + tremor + s.noise_rad * d.normal();
    }
    theta += w * std::max(0.2, 1.0 + s.speed_wander[m] * ww[u]);
  }
  return rec;
}

Eigen::MatrixXd ResampleMotion(const Eigen::Ref<const Eigen::MatrixXd>& x, double f, double a, int samples) {
  if (!(f > 0.0) || !std::isfinite(f) || !std::isfinite(a) || samples < 1)
    ThrowUserError("resample", "", "needs a frequency factor > 0, a finite amplitude factor and >= 1 sample");
  const double last = (samples - 1) * f;
  if (last > static_cast<double>(x.rows() - 1))
    ThrowUserError("resample", "", std::to_string(samples) + " samples at " + std::to_string(f) + "x speed need " +
                                       std::to_string(static_cast<long>(std::ceil(last)) + 1) + " samples, got " +
                                       std::to_string(x.rows()));
  const Eigen::RowVectorXd mean = x.colwise().mean();
  Eigen::MatrixXd out(samples, x.cols());
  for (int i = 0; i < samples; ++i) {
    const double t = i * f;
    const Eigen::Index k = std::min<Eigen::Index>(static_cast<Eigen::Index>(t), x.rows() - 2);
    const double u = t - static_cast<double>(k);
    out.row(i) = mean + a * ((1.0 - u) * x.row(k) + u * x.row(k + 1) - mean);
  }
  return out;
}

std::vector<MotionVariation> TableThreeVariations() {
  return {{"slower", 1.0, 0.8},
          {"faster", 1.0, 1.25},
          {"lower_range", 0.8, 1.0},
          {"higher_range", 1.2, 1.0},
          {"higher_range_slower", 1.2, 0.8}};
}

std::vector<MotionVariation> TrainingVariations() {
  std::vector<MotionVariation> out;
  for (double f : {0.8, 1.0, 1.25})
    for (double a : {0.8, 1.0, 1.2}) {
      char name[48];
      std::snprintf(name, sizeof name, "a%.2f_f%.2f", a, f);
      out.push_back({name, a, f});
    }
  return out;
}

Eigen::VectorXd FistBumpWeights() { return RangeWeights(FistBumpReference(FistBumpSpeed::kNormal, 180).sample(), 0.1); }

std::vector<FistBumpModeCost> FistBumpTableTwo(unsigned long long seed) {
  static const double kPaper[3][2] = {{70.07, 6.18}, {32.46, 3.21}, {19.21, 1.40}};  // slow, normal, fast
  const std::vector<FistBumpSubject> subjects = FistBumpSubjects(seed);
  std::vector<FistBumpModeCost> out;
  for (int m = 0; m < 3; ++m) {
    FistBumpModeCost c;
    c.speed = static_cast<FistBumpSpeed>(m);
    c.paper_mean = kPaper[m][0];
    c.paper_std = kPaper[m][1];
    const Eigen::MatrixXd ref = FistBumpReference(c.speed, kFistBumpSamples).sample();
    const Eigen::VectorXd kappa = RangeWeights(ref, 0.1);
    for (const FistBumpSubject& s : subjects) {
      const JointRecording r = GenerateFistBump(s, c.speed, 1.0, 1.0, kFistBumpSamples);
      c.costs.push_back(MultiJointSodtw(ref, r.angles, kappa, r.source).cost);
    }
    double sum = 0.0, sq = 0.0;
    for (double v : c.costs) sum += v;
    c.mean = sum / static_cast<double>(c.costs.size());
    for (double v : c.costs) sq += (v - c.mean) * (v - c.mean);
    c.std = std::sqrt(sq / static_cast<double>(c.costs.size()));
    out.push_back(c);
  }
  return out;
}

}  // namespace tb
