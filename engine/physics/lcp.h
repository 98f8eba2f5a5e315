// The mixed LCP of one joint-space step's constraint rows (contacts, joint
// stops, friction motors), in ODE's form:
//   A x = b + w,  lo <= x <= hi,  x = lo => w >= 0,  x = hi => w <= 0,  else w = 0,
// with findex[r] >= 0 making row r's bounds -+|hi[r] x[findex[r]]| (friction,
// ODE's dContactApprox1). A (m x m, symmetric positive semi-definite, CFM on
// the diagonal) is J M^-1 J^T + CFM/h, so b, w and the residual are
// accelerations (m/s^2 or rad/s^2) and x is the rows' forces.
//
// Two methods (WorldOptions::contact_solver):
//  - kGaussSeidel: projected Gauss-Seidel from the caller's x (the last step's
//    multipliers of the same rows: a warm start), until every row's projected
//    residual is below tolerance * max(1, |b|_inf), at most max_sweeps sweeps,
//    with subspace minimisation (Silcowitz, Niebe & Erleben, "A nonsmooth
//    Newton method with applications to computer animation" / "Projected
//    Gauss-Seidel subspace minimization", 2009-2010): every few sweeps, the
//    rows between their bounds are solved exactly (a Cholesky factor of
//    their block of A) with the others held at their bounds. That is what
//    the sweeps alone approach only slowly when rows outnumber the dofs that
//    move them (a box face on a box: 12 rows on 2 dofs, the split among the
//    points set only by the CFM). Optionally, after the cap, the Dantzig
//    pivoting solve below.
//  - kDantzig: the pivoting solver dWorldStep itself uses (Baraff's Dantzig
//    method, ODE's lcp.cpp as packaged in Debian by DART,
//    libdart-external-odelcpsolver-dev): exact up to rounding, but it
//    allocates its work arrays on every call.
// The Gauss-Seidel path allocates nothing; the Dantzig one allocates its own
// work arrays (inside the package) on every call. Pure C++; no ODE type here.
#pragma once

#include <vector>

namespace tb {

enum class LcpMethod { kGaussSeidel, kDantzig };

struct LcpOptions {
  LcpMethod method = LcpMethod::kGaussSeidel;
  double tolerance = 1e-9;   // projected residual, relative to max(1, |b|_inf)
  int max_sweeps = 100;      // Gauss-Seidel sweeps per solve
  bool subspace = true;          // subspace minimisation between the sweeps (allocation-free)
  bool dantzig_fallback = false; // Gauss-Seidel not converged within the cap: pivot (allocates)
  bool warm_start = true;        // from the rows' last multipliers (JointSpaceDynamics); off: from 0
};

struct LcpResult {
  bool converged = true;  // the final residual is within the tolerance
  bool fell_back = false;  // Gauss-Seidel hit its cap and the Dantzig solve ran
  int sweeps = 0;          // Gauss-Seidel sweeps (0 for a Dantzig-only solve)
  int subspace_solves = 0; // subspace minimisations
  double residual = 0.0;   // the final projected residual, absolute (A x - b units)
};

// Whether this build has the Dantzig solver (the package above was found).
bool LcpDantzigAvailable();

class LcpSolver {
 public:
  // Work arrays for up to `rows` rows (never shrinks).
  void reserve(int rows);
  int capacity() const { return capacity_; }
  // Solves the m-row problem; A has row stride lda (>= m) and is left as it
  // is; x holds the start (clamped to the bounds) and returns the solution.
  // Rows with A(r, r) <= 0 (no joint moves them and no CFM) keep x = 0.
  LcpResult solve(int m, const double* A, int lda, const double* b, const double* lo, const double* hi,
                  const int* findex, double* x, const LcpOptions& options);
  // The largest projected residual of x: max over rows of |w| (interior),
  // max(0, -w) at lo, max(0, w) at hi, w = A x - b.
  static double residual(int m, const double* A, int lda, const double* b, const double* lo, const double* hi,
                         const int* findex, const double* x);

 private:
  int capacity_ = 0;
  // Dantzig's copies: A padded to ODE's row stride, the compacted rows
  std::vector<double> pa_, pb_, px_, pw_, plo_, phi_;
  std::vector<int> pfindex_, active_, index_of_;
  // subspace minimisation: the free rows, their block of A (factored in place), its right-hand side
  std::vector<int> free_;
  std::vector<double> aff_, rf_, keep_;
  bool subspace(int m, const double* A, int lda, const double* b, const double* lo, const double* hi,
                const int* findex, double* x);
  bool dantzig(int m, const double* A, int lda, const double* b, const double* lo, const double* hi,
               const int* findex, double* x);
};

}  // namespace tb
