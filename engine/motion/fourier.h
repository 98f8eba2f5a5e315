// A periodic joint sequence as a Fourier series over the sample index (Taghavi et al., n.d.,
// eq. (1)), its fit from samples, and the adapted motion of eq. (2) with a shape
// factor alpha and a speed factor w'. Angles in radians, frequencies in
// rad/sample; the sample index i starts at 0 at the first sample.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace tb {

// F(i) = a0 + sum_k a_k cos(k w i) + b_k sin(k w i), k = 1..K.
struct FourierSeries {
  double w = 0.0;        // fundamental frequency (rad/sample)
  double a0 = 0.0;       // mean (rad)
  Eigen::VectorXd a, b;  // harmonic coefficients, K each (rad)

  int harmonics() const { return static_cast<int>(a.size()); }
  double value(double i) const;
  // The bracket of eq. (2) at phase theta: sum_k a_k cos(k theta) + b_k sin(k theta).
  double bracket(double theta) const;
  // Eq. (2): a0 + alpha * [sum_k a_k cos(k w' i) + b_k sin(k w' i)].
  double adaptedValue(double i, double alpha, double w_prime) const;
  // Samples per fundamental cycle, round(2 pi / w) (the paper's "one cycle").
  int cycleSamples() const;
  // Phase of the fundamental at i = 0: a1 cos + b1 sin = A cos(w i + phase).
  double fundamentalPhase() const;
};

// out[i] = sum_k a_k cos(k w i) + b_k sin(k w i) for i = 0..out.size()-1 (the
// bracket of eq. (2) at frequency w; no a0, no alpha). Allocation-free: a
// rotation recurrence re-seeded every 64 samples (error ~1e-14 rad).
void SampleHarmonics(const FourierSeries& series, double w, Eigen::Ref<Eigen::VectorXd> out);
// F(0..n-1), and F_m(0..n-1) of eq. (2).
Eigen::VectorXd SampleFourier(const FourierSeries& series, int n);
Eigen::VectorXd SampleAdapted(const FourierSeries& series, double alpha, double w_prime, int n);

struct FourierFitOptions {
  int harmonics = 0;       // > 0: use exactly this many; 0: choose by the residual (BIC)
  int max_harmonics = 8;   // upper bound when choosing (also kept below Nyquist)
};

struct FourierFit {
  FourierSeries series;
  double rms_residual = 0.0;  // sqrt(mean squared residual) of the final fit (rad)
  double cycles = 0.0;        // fundamental cycles in the samples, n w / (2 pi)
};

// Fits eq. (1) to `x` (one joint, one value per sample). w: the DFT peak of the
// mean-removed samples (zero-padded FFT; a sub-harmonic holding >= 30 % of the
// peak magnitude is taken as the fundamental), refined by a golden-section
// search on the one-harmonic residual, then Gauss-Newton on all parameters
// (a0, a_k, b_k, w) jointly. a_k, b_k: linear least squares at the final w.
// Harmonics chosen, when not given, by the smallest Bayesian information
// criterion n ln(RSS/n) + (2K+2) ln n over K = 1..max (RSS floored at
// (1e-12 range)^2 n so round-off does not count as signal).
// Throws UserError "SOURCE: what" for empty, too short (< 8 samples), non-finite
// or constant input, or less than one cycle of the fundamental.
FourierFit FitFourier(const Eigen::Ref<const Eigen::VectorXd>& x, const FourierFitOptions& options,
                      const std::string& source);

// |X_k| for k = 0..P/2 of X_k = sum_i x_i exp(-2 pi j k i / P), the DFT of `x`
// zero-padded to P = `padded` points (even, >= x.size()): the spectrum whose
// peak is FitFourier's first w (P the power of two >= max(1024, 8 n)).
// By Eigen's FFT (unsupported/Eigen/FFT, kissfft).
Eigen::VectorXd PaddedDftMagnitude(const Eigen::Ref<const Eigen::VectorXd>& x, int padded);

// Linear least squares of a0, a_k, b_k for a given w and K; returns the sum of
// squared residuals and fills `series` (w set to `w`).
double FitHarmonicsAt(const Eigen::Ref<const Eigen::VectorXd>& x, double w, int harmonics,
                      FourierSeries& series);

// A robot motion of one or more joints as Fourier series, the JSON file format
// {"format": "teachbench-fourier", "version": 1, "sample_period_s": 0.022,
//  "samples": 171, "joints": [{"name": "elbow", "w": .., "a0": .., "a": [..], "b": [..]}]}.
constexpr int kFourierFileVersion = 1;
struct FourierJoint {
  std::string name;
  FourierSeries series;
};
struct FourierMotion {
  double sample_period_s = 0.022;  // s between samples
  int samples = 0;                 // length of the motion when sampled (0: 3 cycles of the first joint)
  std::vector<FourierJoint> joints;

  int sampleCount() const;
  // The motion sampled: sampleCount() rows, one column per joint.
  Eigen::MatrixXd sample() const;
};

std::string FourierMotionToJson(const FourierMotion& motion);
// Throws UserError "SOURCE: KEY: what" (e.g. "m.json: joints[0].w: must be > 0").
FourierMotion FourierMotionFromJson(const std::string& text, const std::string& source);
void SaveFourierMotion(const std::string& path, const FourierMotion& motion);
FourierMotion LoadFourierMotion(const std::string& path);

}  // namespace tb
