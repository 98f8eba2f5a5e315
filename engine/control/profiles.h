// Time-scaling profiles s(x) for x in [0, 1] (clamped): how every scripted
// move in the workbench starts and stops. All map 0 -> 0 and 1 -> 1 except
// Bump, which goes 0 -> 1 -> 0.
#pragma once

#include <algorithm>
#include <cmath>

namespace tb {

// Minimum jerk (Flash & Hogan 1985): 10x^3 - 15x^4 + 6x^5, zero velocity and
// acceleration at both ends.
inline double MinimumJerk(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10 - 15 * x + 6 * x * x);
}
// d MinimumJerk / dx (divide by the move's duration for a rate per second).
inline double MinimumJerkRate(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return 30 * x * x * (1 - x) * (1 - x);
}
// Cubic smoothstep 3x^2 - 2x^3: zero slope at both ends (blend weights).
inline double Smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}
// sin^2(pi x): 0 -> 1 -> 0 with zero slope at both ends, so a lifted move
// leaves and lands at zero vertical speed (sin(pi x) would land at pi h / T).
inline double Bump(double x) {
  const double s = std::sin(M_PI * std::clamp(x, 0.0, 1.0));
  return s * s;
}

}  // namespace tb
