#include "engine/physics/lcp.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <mutex>

#ifdef TB_HAVE_ODELCP
#include <dart/external/odelcpsolver/error.h>
#include <dart/external/odelcpsolver/lcp.h>
#endif

namespace tb {
namespace {

// Row r's bounds, friction rows from the current x of their normal row.
inline void bounds(int r, const double* lo, const double* hi, const int* findex, const double* x, double* l,
                   double* h) {
  const int fi = findex ? findex[r] : -1;
  if (fi >= 0) {
    *h = std::fabs(hi[r] * x[fi]);
    *l = -*h;
  } else {
    *l = lo[r];
    *h = hi[r];
  }
}

// sweeps between two subspace minimisations
constexpr int kSubspaceEvery = 4;

#ifdef TB_HAVE_ODELCP
// ODE's row stride: a multiple of 4 doubles (dPAD in the package's common.h)
int padded(int n) { return n > 1 ? ((n - 1) | 3) + 1 : n; }
#endif

}  // namespace

bool LcpDantzigAvailable() {
#ifdef TB_HAVE_ODELCP
  return true;
#else
  return false;
#endif
}

void LcpSolver::reserve(int rows) {
  if (rows <= capacity_) return;
  capacity_ = rows;
  free_.resize(size_t(rows));
  keep_.resize(size_t(rows));
  index_of_.resize(size_t(rows));
  aff_.resize(size_t(rows) * size_t(rows));
  rf_.resize(size_t(rows));
#ifdef TB_HAVE_ODELCP
  const size_t n = size_t(rows), stride = size_t(padded(rows));
  pa_.resize(n * stride);
  for (std::vector<double>* v : {&pb_, &px_, &pw_, &plo_, &phi_}) v->resize(n);
  pfindex_.resize(n);
  active_.resize(n);
  index_of_.resize(n);
#endif
}

double LcpSolver::residual(int m, const double* A, int lda, const double* b, const double* lo, const double* hi,
                           const int* findex, const double* x) {
  double worst = 0.0;
  for (int r = 0; r < m; ++r) {
    const double* row = A + size_t(r) * size_t(lda);
    if (!(row[r] > 0.0)) continue;  // (kept at 0)
    double w = -b[r];
    for (int s = 0; s < m; ++s) w += row[s] * x[s];
    double l, h;
    bounds(r, lo, hi, findex, x, &l, &h);
    double v;
    if (l == h)
      v = 0.0;  // (a friction row under a zero normal force: fixed at 0)
    else if (x[r] <= l)
      v = std::max(0.0, -w);
    else if (x[r] >= h)
      v = std::max(0.0, w);
    else
      v = std::fabs(w);
    if (!(v <= worst)) worst = v;  // (NaN wins)
  }
  return worst;
}

LcpResult LcpSolver::solve(int m, const double* A, int lda, const double* b, const double* lo, const double* hi,
                           const int* findex, double* x, const LcpOptions& options) {
  LcpResult out;
  if (m <= 0) return out;
  double scale = 1.0;
  for (int r = 0; r < m; ++r) scale = std::max(scale, std::fabs(b[r]));
  const double tol = options.tolerance * scale;
  // the start within its bounds (a warm start from other bounds, or NaN, is cut)
  for (int r = 0; r < m; ++r) {
    const double arr = A[size_t(r) * size_t(lda) + size_t(r)];
    double l, h;
    bounds(r, lo, hi, findex, x, &l, &h);
    x[r] = (arr > 0.0 && std::isfinite(x[r])) ? std::clamp(x[r], l, h) : 0.0;
  }
  bool pgs = options.method == LcpMethod::kGaussSeidel;
  if (!pgs && !LcpDantzigAvailable()) pgs = true;  // (World refuses the option without it)
  bool done = false;
  if (pgs) {
    for (int sweep = 0; sweep < options.max_sweeps; ++sweep) {
      double change = 0.0;  // largest A(r, r) |dx_r|: the row's residual before its update
      for (int r = 0; r < m; ++r) {
        const double* row = A + size_t(r) * size_t(lda);
        const double arr = row[r];
        if (!(arr > 0.0)) continue;
        double l, h;
        bounds(r, lo, hi, findex, x, &l, &h);
        double res = b[r];
        for (int s = 0; s < m; ++s) res -= row[s] * x[s];
        const double next = std::clamp(x[r] + res / arr, l, h);
        change = std::max(change, arr * std::fabs(next - x[r]));
        x[r] = next;
      }
      out.sweeps = sweep + 1;
      if (!std::isfinite(change)) break;  // (the caller's state check reports it)
      // every few sweeps that did not converge (and before giving up at the
      // cap), the free rows solved exactly
      const bool last = sweep + 1 == options.max_sweeps;
      if (change > tol && options.subspace && (sweep % kSubspaceEvery == kSubspaceEvery - 1 || last)) {
        // kept only when it lowers the residual (a wrong guess of the rows
        // at their bounds can make it worse: the sweeps go on from before it)
        const double before = residual(m, A, lda, b, lo, hi, findex, x);
        std::copy(x, x + m, keep_.begin());
        if (subspace(m, A, lda, b, lo, hi, findex, x)) {
          const double after = residual(m, A, lda, b, lo, hi, findex, x);
          if (after < before) {
            ++out.subspace_solves;
            change = after;  // (the residual below decides)
          } else {
            std::copy(keep_.begin(), keep_.begin() + m, x);
          }
        }
      }
      if (change > tol) continue;
      out.residual = residual(m, A, lda, b, lo, hi, findex, x);
      if (out.residual <= tol) {
        done = true;
        break;
      }
    }
    if (!done) out.residual = residual(m, A, lda, b, lo, hi, findex, x);
  }
  if (!done && (!pgs || options.dantzig_fallback) && LcpDantzigAvailable()) {
    out.fell_back = pgs;
    if (dantzig(m, A, lda, b, lo, hi, findex, x)) {
      out.residual = residual(m, A, lda, b, lo, hi, findex, x);
      done = out.residual <= tol;
    } else {
      out.residual = residual(m, A, lda, b, lo, hi, findex, x);
    }
  }
  out.converged = done;
  return out;
}

// The rows strictly between their bounds (F) solved exactly with the others
// held: a row at a fixed bound stays there, and a friction row at its bound
// while its normal row is free follows that row's force (x_t = s mu x_n,
// substituted into the system, which is then not symmetric):
// A'_FF x_F = b_F - A_FB x_B, by Gaussian elimination with partial pivoting
// on the reserved block (no allocation), then x cut to its bounds. False (x
// unchanged) when the block is singular (rows without CFM that no joint
// separates) or there is no free row.
bool LcpSolver::subspace(int m, const double* A, int lda, const double* b, const double* lo, const double* hi,
                         const int* findex, double* x) {
  reserve(m);
  // index_of_: per row, its unknown (>= 0), or -1 fixed, or -2 - t for a friction row tied to unknown t
  int nf = 0;
  for (int r = 0; r < m; ++r) {
    index_of_[size_t(r)] = -1;
    if (!(A[size_t(r) * size_t(lda) + size_t(r)] > 0.0)) continue;
    if (findex && findex[r] >= 0) continue;  // (friction rows below, once their normal rows are placed)
    if (x[r] > lo[r] && x[r] < hi[r]) {
      index_of_[size_t(r)] = nf;
      free_[size_t(nf++)] = r;
    }
  }
  for (int r = 0; r < m; ++r) {
    if (!findex || findex[r] < 0 || !(A[size_t(r) * size_t(lda) + size_t(r)] > 0.0)) continue;
    const double h = std::fabs(hi[r] * x[findex[r]]);
    if (std::fabs(x[r]) < h) {
      index_of_[size_t(r)] = nf;
      free_[size_t(nf++)] = r;
    } else if (h > 0.0 && index_of_[size_t(findex[r])] >= 0) {
      index_of_[size_t(r)] = -2 - index_of_[size_t(findex[r])];
    }
  }
  if (nf == 0) return false;
  // the tie factor of a tied friction row: x_t = tie(t) x_n
  auto tie = [&](int r) { return (x[r] < 0.0 ? -1.0 : 1.0) * std::fabs(hi[r]); };
  double* a = aff_.data();
  for (int i = 0; i < nf; ++i) {
    const int ri = free_[size_t(i)];
    const double* row = A + size_t(ri) * size_t(lda);
    double* out = a + size_t(i) * size_t(nf);
    for (int k = 0; k < nf; ++k) out[k] = 0.0;
    double rhs = b[ri];
    for (int s = 0; s < m; ++s) {
      const int u = index_of_[size_t(s)];
      if (u >= 0)
        out[u] += row[s];
      else if (u <= -2)
        out[-2 - u] += row[s] * tie(s);
      else
        rhs -= row[s] * x[s];
    }
    rf_[size_t(i)] = rhs;
  }
  // Gaussian elimination with partial pivoting (keep_ holds the row order)
  double* y = rf_.data();
  for (int c = 0; c < nf; ++c) {
    int p = c;
    for (int r = c + 1; r < nf; ++r)
      if (std::fabs(a[size_t(r) * size_t(nf) + size_t(c)]) > std::fabs(a[size_t(p) * size_t(nf) + size_t(c)])) p = r;
    const double piv = a[size_t(p) * size_t(nf) + size_t(c)];
    if (!(std::fabs(piv) > 1e-14 * std::fabs(A[size_t(free_[size_t(c)]) * size_t(lda) + size_t(free_[size_t(c)])])))
      return false;
    if (p != c) {
      for (int k = 0; k < nf; ++k) std::swap(a[size_t(p) * size_t(nf) + size_t(k)], a[size_t(c) * size_t(nf) + size_t(k)]);
      std::swap(y[p], y[c]);
    }
    for (int r = c + 1; r < nf; ++r) {
      const double f = a[size_t(r) * size_t(nf) + size_t(c)] / piv;
      if (f == 0.0) continue;
      for (int k = c; k < nf; ++k) a[size_t(r) * size_t(nf) + size_t(k)] -= f * a[size_t(c) * size_t(nf) + size_t(k)];
      y[r] -= f * y[c];
    }
  }
  for (int i = nf - 1; i >= 0; --i) {
    double v = y[i];
    for (int k = i + 1; k < nf; ++k) v -= a[size_t(i) * size_t(nf) + size_t(k)] * y[k];
    y[i] = v / a[size_t(i) * size_t(nf) + size_t(i)];
    if (!std::isfinite(y[i])) return false;
  }
  // normal rows first, then friction (free ones cut by, tied ones following, their normal's new force)
  for (int i = 0; i < nf; ++i) {
    const int r = free_[size_t(i)];
    if (findex && findex[r] >= 0) continue;
    x[r] = std::clamp(y[i], lo[r], hi[r]);
  }
  for (int r = 0; r < m; ++r) {
    if (!findex || findex[r] < 0) continue;
    const int u = index_of_[size_t(r)];
    const double h = std::fabs(hi[r] * x[findex[r]]);
    if (u >= 0) x[r] = std::clamp(y[u], -h, h);
    else if (u <= -2) x[r] = std::clamp(tie(r) * x[findex[r]], -h, h);
  }
  return true;
}

bool LcpSolver::dantzig(int m, const double* A, int lda, const double* b, const double* lo, const double* hi,
                        const int* findex, double* x) {
#ifdef TB_HAVE_ODELCP
  static std::once_flag quiet;
  std::call_once(quiet, [] {
    // (its notes, "LCP internal error, s <= 0", go to stderr; the caller counts the failure)
    dart::external::ode::dSetMessageHandler([](int, const char*, va_list) {});
    dart::external::ode::dSetDebugHandler([](int, const char*, va_list) {});
  });
  reserve(m);
  // the rows some joint moves (or with CFM): Dantzig pivots on their diagonal
  int n = 0;
  for (int r = 0; r < m; ++r) {
    index_of_[size_t(r)] = -1;
    const double arr = A[size_t(r) * size_t(lda) + size_t(r)];
    if (!(arr > 0.0)) continue;
    if (findex && findex[r] >= 0 && index_of_[size_t(findex[r])] < 0) continue;  // its normal row is out
    index_of_[size_t(r)] = n;
    active_[size_t(n++)] = r;
  }
  for (int r = 0; r < m; ++r)
    if (index_of_[size_t(r)] < 0) x[r] = 0.0;
  if (n == 0) return true;
  const int stride = padded(n);
  for (int i = 0; i < n; ++i) {
    const int r = active_[size_t(i)];
    const double* row = A + size_t(r) * size_t(lda);
    double* out = pa_.data() + size_t(i) * size_t(stride);
    for (int k = 0; k < n; ++k) out[k] = row[active_[size_t(k)]];
    for (int k = n; k < stride; ++k) out[k] = 0.0;
    pb_[size_t(i)] = b[r];
    plo_[size_t(i)] = lo[r];
    phi_[size_t(i)] = hi[r];
    pfindex_[size_t(i)] = findex && findex[r] >= 0 ? index_of_[size_t(findex[r])] : -1;
    px_[size_t(i)] = 0.0;
    pw_[size_t(i)] = 0.0;
  }
  const bool ok = dart::external::ode::dSolveLCP(n, pa_.data(), px_.data(), pb_.data(), pw_.data(), 0, plo_.data(),
                                                 phi_.data(), pfindex_.data(), false);
  for (int i = 0; i < n; ++i) x[active_[size_t(i)]] = px_[size_t(i)];
  return ok;
#else
  (void)m, (void)A, (void)lda, (void)b, (void)lo, (void)hi, (void)findex, (void)x;
  return false;
#endif
}

}  // namespace tb
