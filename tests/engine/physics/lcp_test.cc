// LcpSolver against hand-solved problems: a block resting on four points
// (more rows than the one dof that moves them: the case projected
// Gauss-Seidel creeps on), friction at and below its bound, and the
// residual's definition; each method, and what an unconverged solve reports.
#include "engine/physics/lcp.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace tb {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A block of mass m on one vertical slider, resting on k contact points
// (normal rows only, each J = [1], so A = 1/m everywhere plus the CFM on the
// diagonal): the LCP of one step at rest, b = g (the gravity the rows cancel).
struct RestingBlock {
  int k;
  double m, cfm_over_h;
  std::vector<double> A, b, lo, hi;
  RestingBlock(int k_, double m_, double cfm_over_h_) : k(k_), m(m_), cfm_over_h(cfm_over_h_) {
    A.assign(size_t(k * k), 1.0 / m);
    for (int r = 0; r < k; ++r) A[size_t(r * k + r)] += cfm_over_h;
    b.assign(size_t(k), 9.81);
    lo.assign(size_t(k), 0.0);
    hi.assign(size_t(k), kInf);
  }
};

TEST(LcpSolver, FourPointsUnderOneDofCarryTheWeightEquallyByEitherMethod) {
  // by hand: symmetric rows, so x_r = W / k each, with A x = b: x (k/m + c) = g
  const RestingBlock p(4, 2.0, 0.01);
  const double each = 9.81 / (4 / 2.0 + 0.01);
  // Gauss-Seidel alone (it creeps: the rows' split is set by the CFM alone),
  // with subspace minimisation, and Dantzig
  for (int variant = 0; variant < 3; ++variant) {
    if (variant == 2 && !LcpDantzigAvailable()) continue;
    LcpSolver s;
    s.reserve(4);
    std::vector<double> x(4, 0.0);
    x[0] = 5.0;  // an unequal start: Gauss-Seidel must spread it
    LcpOptions o;
    o.method = variant == 2 ? LcpMethod::kDantzig : LcpMethod::kGaussSeidel;
    o.subspace = variant == 1;
    o.max_sweeps = 100000;
    const LcpResult r = s.solve(4, p.A.data(), 4, p.b.data(), p.lo.data(), p.hi.data(), nullptr, x.data(), o);
    EXPECT_TRUE(r.converged);
    EXPECT_LE(r.residual, 1e-9 * 9.81);
    for (double xi : x) EXPECT_NEAR(xi, each, 1e-6) << variant;
    if (variant == 0) {
      EXPECT_GT(r.sweeps, 100) << "the sweeps alone were expected to creep";
    }
    if (variant == 1) {
      EXPECT_LE(r.sweeps, 4);
      EXPECT_EQ(r.subspace_solves, 1);
    }
  }
}

TEST(LcpSolver, AnUnconvergedSolveSaysSoAndTheFallbackConvergesIt) {
  const RestingBlock p(4, 2.0, 0.001);
  LcpSolver s;
  s.reserve(4);
  std::vector<double> x = {8.0, 0.0, 0.0, 0.0};
  LcpOptions o;
  o.max_sweeps = 3;
  o.subspace = false;
  const LcpResult r = s.solve(4, p.A.data(), 4, p.b.data(), p.lo.data(), p.hi.data(), nullptr, x.data(), o);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.sweeps, 3);
  EXPECT_GT(r.residual, 1e-9 * 9.81);
  EXPECT_DOUBLE_EQ(r.residual, LcpSolver::residual(4, p.A.data(), 4, p.b.data(), p.lo.data(), p.hi.data(), nullptr, x.data()));
  if (!LcpDantzigAvailable()) GTEST_SKIP() << "no Dantzig solver in this build (libdart-external-odelcpsolver-dev)";
  o.dantzig_fallback = true;  // (the subspace solve off: the pivoting fallback converges it)
  const LcpResult f = s.solve(4, p.A.data(), 4, p.b.data(), p.lo.data(), p.hi.data(), nullptr, x.data(), o);
  EXPECT_TRUE(f.converged);
  EXPECT_TRUE(f.fell_back);
  // warm-started from the exact solution, one sweep confirms it
  const LcpResult w = s.solve(4, p.A.data(), 4, p.b.data(), p.lo.data(), p.hi.data(), nullptr, x.data(), o);
  EXPECT_TRUE(w.converged);
  EXPECT_FALSE(w.fell_back);
  EXPECT_EQ(w.sweeps, 1);
}

// A block of mass m on two sliders (x, z) pushed along x by F, mu 0.3:
// rows normal (z) and friction (x, findex 0). Unit diagonal masses, so
// A = diag(1/m, 1/m) and b = (g, F/m). Above mu m g it slides with friction
// -mu m g at its bound; below, friction cancels the push.
TEST(LcpSolver, FrictionSaturatesAtMuTimesTheNormalForce) {
  const double m = 2.0, mu = 0.3, g = 9.81;
  for (const double push : {10.0, 2.0}) {
    const std::vector<double> A = {1.0 / m, 0.0, 0.0, 1.0 / m};
    const std::vector<double> b = {g, -push / m}, lo = {0.0, -mu}, hi = {kInf, mu};  // (rhs = -J M^-1 f)
    const std::vector<int> findex = {-1, 0};
    for (const LcpMethod method : {LcpMethod::kGaussSeidel, LcpMethod::kDantzig}) {
      if (method == LcpMethod::kDantzig && !LcpDantzigAvailable()) continue;
      LcpSolver s;
      s.reserve(2);
      std::vector<double> x(2, 0.0);
      LcpOptions o;
      o.method = method;
      const LcpResult r = s.solve(2, A.data(), 2, b.data(), lo.data(), hi.data(), findex.data(), x.data(), o);
      EXPECT_TRUE(r.converged);
      EXPECT_NEAR(x[0], m * g, 1e-9);
      EXPECT_NEAR(x[1], -std::min(push, mu * m * g), 1e-9) << push << " " << int(method);
    }
  }
}

TEST(LcpSolver, TheResidualIsTheProjectedRowError) {
  // one row, A = 2, b = 4: x = 2 is exact; at x = 1 the row's w = -2 (interior: |w|)
  const double A = 2.0, b = 4.0, lo0 = 0.0, hiinf = kInf, hi1 = 1.0;
  double x = 1.0;
  EXPECT_DOUBLE_EQ(LcpSolver::residual(1, &A, 1, &b, &lo0, &hiinf, nullptr, &x), 2.0);
  // at its upper bound 1, w = -2 <= 0 is complementary: no error
  EXPECT_DOUBLE_EQ(LcpSolver::residual(1, &A, 1, &b, &lo0, &hi1, nullptr, &x), 0.0);
  // at its lower bound 0 with w = -4 < 0: an error of 4
  x = 0.0;
  EXPECT_DOUBLE_EQ(LcpSolver::residual(1, &A, 1, &b, &lo0, &hiinf, nullptr, &x), 4.0);
}

}  // namespace
}  // namespace tb
