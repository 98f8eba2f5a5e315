// Portable random draws for the generated AMI data: std::*_distribution differ
// between standard libraries, so uniforms and normals are made here from
// std::mt19937_64's raw output (the same numbers on every platform).
#pragma once

#include <cmath>
#include <random>
#include <vector>

namespace tb {

class AmiDraws {
 public:
  explicit AmiDraws(unsigned long long seed) : rng_(seed) {}
  double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int integer(int lo, int hi) { return lo + static_cast<int>(uniform() * (hi - lo + 1) * (1.0 - 1e-12)); }
  double normal() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    double u = 0.0;
    while (u <= 0.0) u = uniform();
    const double v = uniform(), r = std::sqrt(-2.0 * std::log(u));
    spare_ = r * std::sin(2.0 * 3.14159265358979323846 * v);
    have_spare_ = true;
    return r * std::cos(2.0 * 3.14159265358979323846 * v);
  }
  // Slow wander with unit standard deviation: AR(1) with a `memory`-sample time constant.
  std::vector<double> wander(int n, double memory = 25.0) {
    const double rho = std::exp(-1.0 / memory), gain = std::sqrt(1.0 - rho * rho);
    std::vector<double> out(static_cast<size_t>(n));
    double x = normal();
    for (int i = 0; i < n; ++i) {
      out[static_cast<size_t>(i)] = x;
      x = rho * x + gain * normal();
    }
    return out;
  }

 private:
  std::mt19937_64 rng_;
  bool have_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace tb
