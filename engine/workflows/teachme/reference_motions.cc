#include "engine/workflows/teachme/reference_motions.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "engine/core/error.h"

namespace tb {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kLimitMargin = 0.01;  // rad

using Arm = Eigen::Matrix<double, 5, 1>;  // pitch, roll, elbow yaw, elbow roll, wrist yaw (right-arm signs)

// The left arm mirrors the roll and yaw signs of the right.
Arm Mirror(const Arm& r) {
  Arm l;
  l << r[0], -r[1], -r[2], -r[3], -r[4];
  return l;
}

class Draws {
 public:
  explicit Draws(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return double(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  double normal() {  // Box-Muller, the same numbers on every platform
    const double u1 = std::max(uniform(), 1e-300), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
  }

 private:
  std::mt19937_64 engine_;
};

// Parameter ranges of one pattern (right-arm signs), rad. They cover the
// generator's teacher poses (SubjectStyleFor) with about 0.1 rad to spare.
struct PatternRanges {
  double pitch[2], roll[2], elbow_yaw[2], elbow_roll[2];
  double amplitude[2];   // elbow roll swing (waving) or tremor (saluting)
  double wrist_swing[2];
  bool right, left;
};

PatternRanges Ranges(NaoReferencePattern p) {
  switch (p) {
    case NaoReferencePattern::kWaveRight:
      return {{-0.6, 0.2}, {-1.3, -0.6}, {1.15, 1.9}, {0.8, 1.1}, {0.2, 0.5}, {0.0, 0.3}, true, false};
    case NaoReferencePattern::kWaveLeft:
      return {{-0.6, 0.2}, {-1.3, -0.6}, {1.15, 1.9}, {0.8, 1.1}, {0.2, 0.5}, {0.0, 0.3}, false, true};
    case NaoReferencePattern::kWaveBoth:
      return {{-0.6, 0.2}, {-1.3, -0.6}, {1.15, 1.9}, {0.8, 1.1}, {0.2, 0.5}, {0.0, 0.3}, true, true};
    case NaoReferencePattern::kWaveRightHigh:
      return {{-1.0, -0.4}, {-0.9, -0.4}, {1.2, 1.9}, {0.7, 1.1}, {0.2, 0.5}, {0.0, 0.3}, true, false};
    case NaoReferencePattern::kSaluteRight:
      return {{-1.0, -0.5}, {-0.95, -0.45}, {0.15, 0.7}, {1.35, 1.54}, {0.0, 0.03}, {0.0, 0.0}, true, false};
    case NaoReferencePattern::kSaluteForward:
      return {{-1.3, -0.85}, {-0.6, -0.2}, {0.3, 0.9}, {1.3, 1.54}, {0.0, 0.03}, {0.0, 0.0}, true, false};
  }
  return {};
}

// The moving arm's wrist yaw centre: wide, see the header.
constexpr double kWristLow = -0.5, kWristHigh = 1.6;

double Smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

void CheckOptions(const NaoReferenceOptions& o) {
  if (o.waving_frames < 1) ThrowUserError("--nao-waving-frames", "", "expected at least 1 frame");
  if (o.saluting_frames < 1) ThrowUserError("--nao-saluting-frames", "", "expected at least 1 frame");
  if (o.frames_per_repetition < 1) ThrowUserError("frames_per_repetition", "", "expected at least 1");
  if (!(o.noise_rad >= 0.0 && o.noise_rad < 1.0)) ThrowUserError("--nao-noise", "", "expected 0 <= noise < 1 rad");
  if (!(o.ramp_fraction >= 0.0 && o.ramp_fraction <= 1.0)) ThrowUserError("ramp_fraction", "", "expected 0..1");
}

}  // namespace

const char* NaoReferencePatternName(NaoReferencePattern p) {
  switch (p) {
    case NaoReferencePattern::kWaveRight: return "wave_right";
    case NaoReferencePattern::kWaveLeft: return "wave_left";
    case NaoReferencePattern::kWaveBoth: return "wave_both";
    case NaoReferencePattern::kWaveRightHigh: return "wave_right_high";
    case NaoReferencePattern::kSaluteRight: return "salute_right";
    case NaoReferencePattern::kSaluteForward: return "salute_forward";
  }
  return "?";
}

NaoReferenceSet GenerateNaoReferenceMotions(const NaoArmKinematics& nao, const NaoReferenceOptions& o) {
  CheckOptions(o);
  Draws d(o.seed * 0x9E3779B97F4A7C15ull + 0x7EAC4u);
  NaoReferenceSet out;
  const int total = o.waving_frames + o.saluting_frames;
  out.poses.resize(total, kNaoArmJointCount);
  out.pattern.reserve(size_t(total));
  int row = 0, repetition = 0;
  auto emit = [&](bool waving, int frames) {
    const int patterns = waving ? 4 : 2;
    const int first = waving ? 0 : 4;
    for (int done = 0; done < frames; ++repetition) {
      const auto p = NaoReferencePattern(first + repetition % patterns);
      const PatternRanges r = Ranges(p);
      // one repetition: a rest pose, the motion's pose, its swing
      Arm rest;
      rest << d.uniform(1.3, 1.6), d.uniform(-0.25, 0.0), d.uniform(0.9, 1.5), d.uniform(0.1, 0.45),
          d.uniform(-0.3, 0.3);
      Arm rest_left = Mirror(rest);
      rest_left[0] += d.uniform(-0.08, 0.08);
      Arm pose;
      pose << d.uniform(r.pitch[0], r.pitch[1]), d.uniform(r.roll[0], r.roll[1]),
          d.uniform(r.elbow_yaw[0], r.elbow_yaw[1]), d.uniform(r.elbow_roll[0], r.elbow_roll[1]),
          d.uniform(kWristLow, kWristHigh);
      const double amplitude = d.uniform(r.amplitude[0], r.amplitude[1]);
      const double wrist_swing = d.uniform(r.wrist_swing[0], r.wrist_swing[1]);
      // both arms of kWaveBoth wave together, the left one mirrored
      const int n = std::min(o.frames_per_repetition, frames - done);
      for (int k = 0; k < n; ++k, ++done, ++row) {
        const double s = d.uniform() < o.ramp_fraction ? Smoothstep(d.uniform()) : 1.0;
        const double w = d.uniform(0.0, 2.0 * kPi);
        Arm m = pose;
        m[3] += amplitude * std::sin(w);
        m[4] += wrist_swing * std::sin(w);
        const Arm right = r.right ? Arm(rest + s * (m - rest)) : rest;
        const Arm left = r.left ? Arm(rest_left + s * (Mirror(m) - rest_left)) : rest_left;
        for (int j = 0; j < 5; ++j) {
          out.poses(row, j) = left[j];
          out.poses(row, 5 + j) = right[j];
        }
        for (int j = 0; j < kNaoArmJointCount; ++j) {
          const double q = out.poses(row, j) + o.noise_rad * d.normal();
          out.poses(row, j) = std::clamp(q, nao.lower()[j] + kLimitMargin, nao.upper()[j] - kLimitMargin);
        }
        out.pattern.push_back(p);
        (waving ? out.waving_rows : out.saluting_rows).push_back(row);
      }
    }
  };
  emit(true, o.waving_frames);
  emit(false, o.saluting_frames);
  return out;
}

}  // namespace tb
