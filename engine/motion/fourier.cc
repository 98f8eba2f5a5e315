#include "engine/motion/fourier.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <set>
#include <stdexcept>

#include <Eigen/QR>
#include <unsupported/Eigen/FFT>
#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/json_reader.h"

namespace tb {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMinSamples = 8;
constexpr const char* kFormat = "teachbench-fourier";

// Design matrix [1, cos(k w i), sin(k w i)] (n x (2K+1)).
Eigen::MatrixXd HarmonicDesign(Eigen::Index n, double w, int K) {
  Eigen::MatrixXd A(n, 2 * K + 1);
  for (Eigen::Index i = 0; i < n; ++i) {
    A(i, 0) = 1.0;
    for (int k = 1; k <= K; ++k) {
      const double ang = k * w * static_cast<double>(i);
      A(i, k) = std::cos(ang);
      A(i, K + k) = std::sin(ang);
    }
  }
  return A;
}

double Rss(const Eigen::Ref<const Eigen::VectorXd>& x, const FourierSeries& s) {
  double r = 0.0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double d = x[i] - s.value(static_cast<double>(i));
    r += d * d;
  }
  return r;
}

// Gauss-Newton on (a0, a_k, b_k, w) from `s`, with step halving so the
// residual never grows. Returns the final sum of squared residuals.
double RefineGaussNewton(const Eigen::Ref<const Eigen::VectorXd>& x, FourierSeries& s) {
  const Eigen::Index n = x.size();
  const int K = s.harmonics();
  double rss = Rss(x, s);
  Eigen::MatrixXd J(n, 2 * K + 2);
  Eigen::VectorXd r(n);
  for (int iter = 0; iter < 40; ++iter) {
    for (Eigen::Index i = 0; i < n; ++i) {
      const double di = static_cast<double>(i);
      double f = s.a0, dfdw = 0.0;
      J(i, 0) = 1.0;
      for (int k = 1; k <= K; ++k) {
        const double c = std::cos(k * s.w * di), sn = std::sin(k * s.w * di);
        J(i, k) = c;
        J(i, K + k) = sn;
        f += s.a[k - 1] * c + s.b[k - 1] * sn;
        dfdw += k * di * (-s.a[k - 1] * sn + s.b[k - 1] * c);
      }
      J(i, 2 * K + 1) = dfdw;
      r[i] = x[i] - f;
    }
    const Eigen::VectorXd delta = J.colPivHouseholderQr().solve(r);
    bool accepted = false;
    for (double t = 1.0; t > 1e-6; t *= 0.5) {
      FourierSeries trial = s;
      trial.a0 += t * delta[0];
      trial.a += t * delta.segment(1, K);
      trial.b += t * delta.segment(K + 1, K);
      trial.w += t * delta[2 * K + 1];
      if (!(trial.w > 0.0) || trial.w >= kPi) continue;
      const double trial_rss = Rss(x, trial);
      if (trial_rss < rss) {
        const bool tiny = std::abs(t * delta[2 * K + 1]) < 1e-15 * s.w;
        s = trial;
        rss = trial_rss;
        accepted = !tiny;
        break;
      }
    }
    if (!accepted) break;
  }
  return rss;
}

// The largest usable harmonic count at w for n samples: below 0.9 Nyquist and
// at most n/4 - 1 so the fit stays overdetermined.
int HarmonicCap(double w, Eigen::Index n, int max_harmonics) {
  int cap = static_cast<int>(std::floor(0.9 * kPi / w));
  cap = std::min<int>(cap, static_cast<int>(n / 4) - 1);
  cap = std::min(cap, max_harmonics);
  return std::max(cap, 1);
}

// Initial w (rad/sample) from the zero-padded spectrum of the mean-removed samples.
double SpectralPeak(const Eigen::Ref<const Eigen::VectorXd>& x, double mean) {
  const Eigen::Index n = x.size();
  size_t P = 1024;
  while (P < static_cast<size_t>(8 * n)) P <<= 1;
  const Eigen::VectorXd mag = PaddedDftMagnitude((x.array() - mean).matrix(), static_cast<int>(P));
  // Search from half a cycle over the record (shorter records are refused later).
  const size_t k_lo = std::max<size_t>(1, static_cast<size_t>(0.5 * static_cast<double>(P) / n));
  size_t peak = k_lo;
  for (size_t k = k_lo; k < P / 2; ++k)
    if (mag[k] > mag[peak]) peak = k;
  // A strong sub-harmonic is the fundamental (the peak was a harmonic). Only
  // where the spectrum resolves it: at least two cycles in the record and a
  // main lobe (4 pi / n) away from the peak, so leakage is not mistaken for it.
  const double bins_per_cycle = static_cast<double>(P) / static_cast<double>(n);
  for (int m : {3, 2}) {
    const long c = std::lround(static_cast<double>(peak) / m);
    if (c < 2.0 * bins_per_cycle || static_cast<double>(peak) - c < 2.0 * bins_per_cycle) continue;
    size_t best = 0;
    for (long k = c - 3; k <= c + 3; ++k) {
      if (k < static_cast<long>(k_lo) || k >= static_cast<long>(P / 2)) continue;
      if (best == 0 || mag[k] > mag[best]) best = static_cast<size_t>(k);
    }
    if (best != 0 && mag[best] >= 0.3 * mag[peak]) {
      peak = best;
      break;
    }
  }
  // Parabolic interpolation between bins.
  double offset = 0.0;
  if (peak > k_lo && peak + 1 < P / 2) {
    const double l = mag[peak - 1], c = mag[peak], r = mag[peak + 1];
    const double den = l - 2.0 * c + r;
    if (den < 0.0) offset = std::clamp(0.5 * (l - r) / den, -0.5, 0.5);
  }
  return 2.0 * kPi * (static_cast<double>(peak) + offset) / static_cast<double>(P);
}

}  // namespace

Eigen::VectorXd PaddedDftMagnitude(const Eigen::Ref<const Eigen::VectorXd>& x, int padded) {
  if (padded < 2 || padded % 2 != 0 || padded < x.size())
    throw std::invalid_argument("PaddedDftMagnitude: padded must be even and hold the samples");
  std::vector<double> in(static_cast<size_t>(padded), 0.0);
  for (Eigen::Index i = 0; i < x.size(); ++i) in[static_cast<size_t>(i)] = x[i];
  Eigen::FFT<double> fft;
  fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);  // a real input: bins 0..P/2 only
  std::vector<std::complex<double>> out;
  fft.fwd(out, in);
  Eigen::VectorXd mag(padded / 2 + 1);
  for (Eigen::Index k = 0; k < mag.size(); ++k) mag[k] = std::abs(out[static_cast<size_t>(k)]);
  return mag;
}

double FourierSeries::value(double i) const { return adaptedValue(i, 1.0, w); }

double FourierSeries::bracket(double theta) const {
  double s = 0.0;
  for (int k = 1; k <= harmonics(); ++k) s += a[k - 1] * std::cos(k * theta) + b[k - 1] * std::sin(k * theta);
  return s;
}

double FourierSeries::adaptedValue(double i, double alpha, double w_prime) const {
  return a0 + alpha * bracket(w_prime * i);
}

int FourierSeries::cycleSamples() const { return static_cast<int>(std::lround(2.0 * kPi / w)); }

double FourierSeries::fundamentalPhase() const {
  if (harmonics() < 1) return 0.0;
  return std::atan2(-b[0], a[0]);
}

void SampleHarmonics(const FourierSeries& s, double w, Eigen::Ref<Eigen::VectorXd> out) {
  const int K = s.harmonics();
  const std::complex<double> step(std::cos(w), std::sin(w));
  std::complex<double> z(1.0, 0.0);
  for (Eigen::Index i = 0; i < out.size(); ++i) {
    if ((i & 63) == 0) {
      const double ang = w * static_cast<double>(i);
      z = std::complex<double>(std::cos(ang), std::sin(ang));
    }
    std::complex<double> zk = z;
    double v = 0.0;
    for (int k = 0; k < K; ++k) {
      v += s.a[k] * zk.real() + s.b[k] * zk.imag();
      zk *= z;
    }
    out[i] = v;
    z *= step;
  }
}

Eigen::VectorXd SampleFourier(const FourierSeries& s, int n) { return SampleAdapted(s, 1.0, s.w, n); }

Eigen::VectorXd SampleAdapted(const FourierSeries& s, double alpha, double w_prime, int n) {
  Eigen::VectorXd out(std::max(n, 0));
  for (int i = 0; i < n; ++i) out[i] = s.adaptedValue(i, alpha, w_prime);
  return out;
}

double FitHarmonicsAt(const Eigen::Ref<const Eigen::VectorXd>& x, double w, int K, FourierSeries& s) {
  const Eigen::MatrixXd A = HarmonicDesign(x.size(), w, K);
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(x);
  s.w = w;
  s.a0 = c[0];
  s.a = c.segment(1, K);
  s.b = c.segment(K + 1, K);
  return (x - A * c).squaredNorm();
}

FourierFit FitFourier(const Eigen::Ref<const Eigen::VectorXd>& x, const FourierFitOptions& options,
                      const std::string& source) {
  const Eigen::Index n = x.size();
  if (n == 0) ThrowUserError(source, "", "no samples to fit");
  if (n < kMinSamples) {
    ThrowUserError(source, "", std::to_string(n) + " samples are too few to fit a periodic motion; need at least " +
                                   std::to_string(kMinSamples) + " covering one cycle");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(x[i])) ThrowUserError(source, "sample " + std::to_string(i + 1), "not a finite number");
  }
  const double mean = x.mean();
  const double range = x.maxCoeff() - x.minCoeff();
  if (!(range > 1e-9 * std::max(1.0, x.cwiseAbs().maxCoeff()))) {
    ThrowUserError(source, "", "the samples are constant (range " + std::to_string(range) +
                                   "): nothing periodic to fit");
  }
  if (options.harmonics < 0 || options.max_harmonics < 1) {
    ThrowUserError(source, "harmonics", "must be >= 1 (or 0 to choose)");
  }

  // w from the spectrum, then a golden-section search on the one-harmonic residual.
  const double w_peak = SpectralPeak(x, mean);
  size_t P = 1024;
  while (P < static_cast<size_t>(8 * n)) P <<= 1;
  const double half = 1.5 * 2.0 * kPi / static_cast<double>(P);
  double lo = std::max(1e-6, w_peak - half), hi = std::min(kPi * 0.999, w_peak + half);
  FourierSeries tmp;
  auto rss1 = [&](double w) { return FitHarmonicsAt(x, w, 1, tmp); };
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = hi - g * (hi - lo), d = lo + g * (hi - lo);
  double fc = rss1(c), fd = rss1(d);
  for (int it = 0; it < 60 && hi - lo > 1e-13 * hi; ++it) {
    if (fc < fd) {
      hi = d;
      d = c;
      fd = fc;
      c = hi - g * (hi - lo);
      fc = rss1(c);
    } else {
      lo = c;
      c = d;
      fc = fd;
      d = lo + g * (hi - lo);
      fd = rss1(d);
    }
  }
  const double w1 = 0.5 * (lo + hi);

  const int cap = HarmonicCap(w1, n, options.harmonics > 0 ? std::max(options.harmonics, options.max_harmonics)
                                                           : options.max_harmonics);
  if (options.harmonics > cap) {
    ThrowUserError(source, "harmonics", std::to_string(options.harmonics) + " harmonics are too many for " +
                                            std::to_string(n) + " samples at w = " + std::to_string(w1) +
                                            " rad/sample; at most " + std::to_string(cap));
  }
  const int k_first = options.harmonics > 0 ? options.harmonics : 1;
  const int k_last = options.harmonics > 0 ? options.harmonics : cap;
  const double floor_rss = std::pow(1e-12 * range, 2) * static_cast<double>(n);
  FourierFit best;
  double best_bic = std::numeric_limits<double>::infinity();
  double w_start = w1;
  for (int K = k_first; K <= k_last; ++K) {
    FourierSeries s;
    FitHarmonicsAt(x, w_start, K, s);
    RefineGaussNewton(x, s);
    // Coefficients by linear least squares at the refined w.
    const double rss = FitHarmonicsAt(x, s.w, K, s);
    const double bic = static_cast<double>(n) * std::log(std::max(rss, floor_rss) / static_cast<double>(n)) +
                       (2.0 * K + 2.0) * std::log(static_cast<double>(n));
    if (bic < best_bic) {
      best_bic = bic;
      best.series = s;
      best.rms_residual = std::sqrt(rss / static_cast<double>(n));
      w_start = s.w;
    }
  }
  best.cycles = static_cast<double>(n) * best.series.w / (2.0 * kPi);
  if (best.cycles < 0.98) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "%ld samples hold only %.2f cycles of the motion (fundamental %.4f rad/sample); record at "
                  "least one whole cycle",
                  static_cast<long>(n), best.cycles, best.series.w);
    ThrowUserError(source, "", buf);
  }
  return best;
}

int FourierMotion::sampleCount() const {
  if (samples > 0) return samples;
  if (joints.empty()) return 0;
  return static_cast<int>(std::lround(3.0 * 2.0 * kPi / joints.front().series.w));
}

Eigen::MatrixXd FourierMotion::sample() const {
  const int n = sampleCount();
  Eigen::MatrixXd m(n, static_cast<Eigen::Index>(joints.size()));
  for (size_t j = 0; j < joints.size(); ++j) m.col(static_cast<Eigen::Index>(j)) = SampleFourier(joints[j].series, n);
  return m;
}

std::string FourierMotionToJson(const FourierMotion& motion) {
  using nlohmann::json;
  json j;
  j["format"] = kFormat;
  j["version"] = kFourierFileVersion;
  j["sample_period_s"] = motion.sample_period_s;
  j["samples"] = motion.samples;
  json joints = json::array();
  for (const FourierJoint& fj : motion.joints) {
    json o;
    o["name"] = fj.name;
    o["w"] = fj.series.w;
    o["a0"] = fj.series.a0;
    o["a"] = std::vector<double>(fj.series.a.data(), fj.series.a.data() + fj.series.a.size());
    o["b"] = std::vector<double>(fj.series.b.data(), fj.series.b.data() + fj.series.b.size());
    joints.push_back(o);
  }
  j["joints"] = joints;
  return j.dump(1) + "\n";
}

FourierMotion FourierMotionFromJson(const std::string& text, const std::string& source) {
  const JsonValue j = JsonDocument::Parse(text, source).root();
  CheckFormatVersion(j, kFormat, kFourierFileVersion);
  FourierMotion m;
  m.sample_period_s = j.positive("sample_period_s");
  if (m.sample_period_s > 10.0) j.fail("sample_period_s", "must be at most 10 s");
  const int64_t samples = j.integer("samples");
  if (samples < 0 || samples > 1'000'000) j.fail("samples", "must be 0 (3 cycles) .. 1000000");
  m.samples = static_cast<int>(samples);
  const JsonValue joints = j.get("joints");
  if (!joints.isArray()) joints.fail("expected an array, got " + joints.shown());
  if (joints.empty()) joints.fail("need at least one joint");
  std::set<std::string> names;
  for (size_t i = 0; i < joints.size(); ++i) {
    const JsonValue o = joints[i];
    FourierJoint fj;
    fj.name = o.string("name");
    if (fj.name.empty()) o.fail("name", "must not be empty");
    if (!names.insert(fj.name).second) o.fail("name", "duplicate joint '" + fj.name + "'");
    fj.series.w = o.positive("w");
    if (fj.series.w >= kPi) o.fail("w", "must be below pi rad/sample (the Nyquist frequency)");
    fj.series.a0 = o.number("a0");
    const std::vector<double> a = o.numbers("a");
    if (a.empty()) o.fail("a", "need at least one harmonic");
    const std::vector<double> b = o.numbers("b", a.size(), a.size());
    fj.series.a = Eigen::Map<const Eigen::VectorXd>(a.data(), static_cast<Eigen::Index>(a.size()));
    fj.series.b = Eigen::Map<const Eigen::VectorXd>(b.data(), static_cast<Eigen::Index>(b.size()));
    m.joints.push_back(std::move(fj));
  }
  if (m.samples == 0 && 3.0 * 2.0 * kPi / m.joints.front().series.w > 1e6) {
    j.fail("samples", "3 cycles at joints[0].w are over a million samples; give \"samples\"");
  }
  j.finishAll();
  return m;
}

void SaveFourierMotion(const std::string& path, const FourierMotion& motion) {
  WriteFileAtomic(path, FourierMotionToJson(motion));
}

FourierMotion LoadFourierMotion(const std::string& path) { return FourierMotionFromJson(ReadFile(path), path); }

}  // namespace tb
