#include "engine/workflows/ami/estimator.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "engine/core/error.h"

namespace tb {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::map<std::string, FactorEstimatorFactory>& Registry() {
  static std::map<std::string, FactorEstimatorFactory> registry;
  return registry;
}

}  // namespace

ShapeExtremes FindShapeExtremes(const FourierSeries& s) {
  constexpr int kPhases = 4096;
  ShapeExtremes e;
  e.g_min = kInf;
  e.g_max = -kInf;
  for (int p = 0; p < kPhases; ++p) {
    const double th = 2.0 * kPi * p / kPhases;
    // Harmonics as powers of e^{i theta} (one cos/sin per phase).
    const std::complex<double> z(std::cos(th), std::sin(th));
    std::complex<double> zk = z;
    double g = 0.0, dg = 0.0;
    for (int k = 1; k <= s.harmonics(); ++k, zk *= z) {
      const double c = zk.real(), sn = zk.imag();
      g += s.a[k - 1] * c + s.b[k - 1] * sn;
      dg += k * (-s.a[k - 1] * sn + s.b[k - 1] * c);
    }
    e.g_min = std::min(e.g_min, g);
    e.g_max = std::max(e.g_max, g);
    e.slope_max = std::max(e.slope_max, std::abs(dg));
  }
  if (s.harmonics() == 0) e.g_min = e.g_max = 0.0;
  return e;
}

void SafeRange::validate(const std::string& source) const {
  auto bad = [&](const char* key, const std::string& what) { ThrowUserError(source, key, what); };
  if (!std::isfinite(alpha_min) || !std::isfinite(alpha_max) || alpha_min < 0.0 || alpha_min > alpha_max)
    bad("alpha", "need 0 <= alpha_min <= alpha_max, finite");
  if (!std::isfinite(w_min) || !std::isfinite(w_max) || !(w_min > 0.0) || w_min > w_max || w_max >= kPi)
    bad("w", "need 0 < w_min <= w_max < pi rad/sample");
  if (std::isnan(position_lower) || std::isnan(position_upper) || position_lower >= position_upper)
    bad("position", "need lower < upper");
  if (!(velocity_limit_rad_s > 0.0)) bad("velocity", "must be > 0");
  if (!(sample_period_s > 0.0) || !std::isfinite(sample_period_s)) bad("sample_period_s", "must be > 0");
}

void SafeRange::alphaBounds(double a0, const ShapeExtremes& e, double w, double& lo, double& hi) const {
  lo = alpha_min;
  hi = alpha_max;
  if (a0 < position_lower || a0 > position_upper) {
    hi = -1.0;  // even alpha = 0 leaves the limits
    return;
  }
  if (e.g_max > 0.0 && std::isfinite(position_upper)) hi = std::min(hi, (position_upper - a0) / e.g_max);
  if (e.g_min < 0.0 && std::isfinite(position_lower)) hi = std::min(hi, (a0 - position_lower) / -e.g_min);
  if (std::isfinite(velocity_limit_rad_s) && e.slope_max > 0.0)
    hi = std::min(hi, velocity_limit_rad_s * sample_period_s / (w * e.slope_max));
}

std::string ExplainAlphaBound(const FourierSeries& series, const SafeRange& r, double w, double wanted,
                              const std::string& joint) {
  const ShapeExtremes e = FindShapeExtremes(series);
  double lo = 0, hi = 0;
  r.alphaBounds(series.a0, e, w, lo, hi);
  if (!(wanted > hi + 1e-9)) return "";
  char b[320];
  const double a0 = series.a0;
  const double by_position = std::min(e.g_max > 0 && std::isfinite(r.position_upper) ? (r.position_upper - a0) / e.g_max : INFINITY,
                                      e.g_min < 0 && std::isfinite(r.position_lower) ? (a0 - r.position_lower) / -e.g_min : INFINITY);
  const double by_velocity = std::isfinite(r.velocity_limit_rad_s) && e.slope_max > 0
                                 ? r.velocity_limit_rad_s * r.sample_period_s / (w * e.slope_max) : INFINITY;
  if (hi < 0) {
    std::snprintf(b, sizeof b, "the motion's mean %.3f rad is outside %s's limits [%.3f, %.3f] rad", a0, joint.c_str(),
                  r.position_lower, r.position_upper);
  } else if (by_velocity <= by_position && by_velocity <= r.alpha_max) {
    std::snprintf(b, sizeof b,
                  "at w' %.3f rad/sample %s's %.2f rad/s velocity limit allows alpha <= %.3f (peak speed alpha w' "
                  "max|g'| / %.0f ms); %.3f cannot be played",
                  w, joint.c_str(), r.velocity_limit_rad_s, hi, r.sample_period_s * 1e3, wanted);
  } else if (by_position <= r.alpha_max) {
    std::snprintf(b, sizeof b, "%s's position limits [%.3f, %.3f] rad allow alpha <= %.3f; %.3f cannot be played",
                  joint.c_str(), r.position_lower, r.position_upper, hi, wanted);
  } else {
    std::snprintf(b, sizeof b, "the safe range allows alpha <= %.3f; %.3f cannot be played", hi, wanted);
  }
  return b;
}

double AbsImitationLoss(const FourierSeries& s, const Eigen::Ref<const Eigen::VectorXd>& person, double alpha,
                        double w) {
  double loss = 0.0;
  for (Eigen::Index i = 0; i < person.size(); ++i)
    loss += std::abs(person[i] - s.adaptedValue(static_cast<double>(i), alpha, w));
  return loss;
}

double WeightedMedianAlpha(const double* r, const double* g, int n, double lo, double hi,
                           std::vector<std::pair<double, double>>& scratch) {
  scratch.clear();
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    const double wt = std::abs(g[i]);
    if (!(wt > 0.0)) continue;  // g_i = 0: |r_i| whatever alpha is
    scratch.emplace_back(r[i] / g[i], wt);
    total += wt;
  }
  if (scratch.empty()) return std::clamp(1.0, lo, hi);
  // Quickselect for the smallest value whose cumulative weight reaches half.
  const double target = 0.5 * total;
  auto cmp = [](const std::pair<double, double>& x, const std::pair<double, double>& y) { return x.first < y.first; };
  size_t a = 0, b = scratch.size();
  double acc = 0.0;  // weight of everything sorted before a
  while (b - a > 1) {
    const size_t mid = a + (b - a) / 2;
    std::nth_element(scratch.begin() + static_cast<long>(a), scratch.begin() + static_cast<long>(mid),
                     scratch.begin() + static_cast<long>(b), cmp);
    double left = 0.0;
    for (size_t k = a; k < mid; ++k) left += scratch[k].second;
    if (acc + left >= target) {
      b = mid;
    } else if (acc + left + scratch[mid].second >= target) {
      return std::clamp(scratch[mid].first, lo, hi);
    } else {
      acc += left + scratch[mid].second;
      a = mid + 1;
    }
  }
  return std::clamp(scratch[a].first, lo, hi);
}

double FastEstimator::bestLoss(const FourierSeries& s, const Eigen::Ref<const Eigen::VectorXd>& person,
                               const SafeRange& range, const ShapeExtremes& e, double w, double& alpha) {
  ++evaluations_;
  double lo = 0.0, hi = 0.0;
  range.alphaBounds(s.a0, e, w, lo, hi);
  if (lo > hi) return kInf;
  const int n = static_cast<int>(person.size());
  SampleHarmonics(s, w, g_.head(n));
  for (int i = 0; i < n; ++i) r_[static_cast<size_t>(i)] = person[i] - s.a0;
  alpha = WeightedMedianAlpha(r_.data(), g_.data(), n, lo, hi, scratch_);
  double loss = 0.0;
  for (int i = 0; i < n; ++i) loss += std::abs(r_[static_cast<size_t>(i)] - alpha * g_[i]);
  return loss;
}

FactorEstimate FastEstimator::estimate(const FourierSeries& s, const Eigen::Ref<const Eigen::VectorXd>& person,
                                       const SafeRange& range) {
  const int n = static_cast<int>(person.size());
  if (n < 2) throw std::invalid_argument("FastEstimator: need at least 2 samples");
  range.validate("safe range");
  evaluations_ = 0;
  if (g_.size() < n) g_.resize(n);
  if (r_.size() < static_cast<size_t>(n)) r_.resize(static_cast<size_t>(n));
  scratch_.reserve(static_cast<size_t>(n));
  const ShapeExtremes e = FindShapeExtremes(s);

  // Coarse grid.
  const double span = range.w_max - range.w_min;
  const int count = std::max(2, static_cast<int>(std::ceil(span / (kPi / (4.0 * n)))) + 1);
  const double step = span / (count - 1);
  std::vector<double> loss(static_cast<size_t>(count));
  double alpha = 1.0;
  for (int k = 0; k < count; ++k) loss[static_cast<size_t>(k)] = bestLoss(s, person, range, e, range.w_min + k * step, alpha);
  std::vector<int> minima;
  for (int k = 0; k < count; ++k) {
    const double l = loss[static_cast<size_t>(k)];
    if (!std::isfinite(l)) continue;
    if ((k == 0 || l <= loss[static_cast<size_t>(k - 1)]) && (k == count - 1 || l <= loss[static_cast<size_t>(k + 1)]))
      minima.push_back(k);
  }
  if (minima.empty()) {
    ThrowUserError("safe range", "",
                   "no speed factor in the range keeps the adapted motion within the joint limits");
  }
  std::sort(minima.begin(), minima.end(), [&](int x, int y) { return loss[static_cast<size_t>(x)] < loss[static_cast<size_t>(y)]; });
  if (minima.size() > 3) minima.resize(3);

  // Golden-section refinement around each.
  double best_w = range.w_min + minima[0] * step, best_loss = loss[static_cast<size_t>(minima[0])];
  const double gr = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int k : minima) {
    double lo = std::max(range.w_min, range.w_min + (k - 1) * step);
    double hi = std::min(range.w_max, range.w_min + (k + 1) * step);
    double c = hi - gr * (hi - lo), d = lo + gr * (hi - lo);
    double fc = bestLoss(s, person, range, e, c, alpha), fd = bestLoss(s, person, range, e, d, alpha);
    while (hi - lo > 1e-11 * std::max(1.0, hi)) {
      if (fc < fd) {
        hi = d;
        d = c;
        fd = fc;
        c = hi - gr * (hi - lo);
        fc = bestLoss(s, person, range, e, c, alpha);
      } else {
        lo = c;
        c = d;
        fc = fd;
        d = lo + gr * (hi - lo);
        fd = bestLoss(s, person, range, e, d, alpha);
      }
    }
    const double w = 0.5 * (lo + hi);
    const double l = bestLoss(s, person, range, e, w, alpha);
    if (l < best_loss) {
      best_loss = l;
      best_w = w;
    }
  }
  FactorEstimate out;
  out.method = name();
  out.w = best_w;
  out.episodic_reward = -bestLoss(s, person, range, e, best_w, out.alpha);
  return out;
}

void RegisterFactorEstimator(const std::string& method, FactorEstimatorFactory factory) {
  Registry()[method] = std::move(factory);
}

std::unique_ptr<FactorEstimator> MakeFactorEstimator(const std::string& method, const EstimatorSettings& settings) {
  if (method == "fast") return std::make_unique<FastEstimator>();
  auto it = Registry().find(method);
  if (it != Registry().end()) return it->second(settings);
  if (method == "ddpg") {
    ThrowUserError("--method", "", "ddpg needs the learning module, which is not built into this teachbench yet; "
                                   "use --method fast");
  }
  ThrowUserError("--method", "", "unknown method '" + method + "' (fast, ddpg)");
}

}  // namespace tb
