#include "engine/motion/dtw.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define TB_DTW_X86 1
#endif

namespace tb {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Inputs of one anti-diagonal step: cells (i, d - i) for i in [lo, hi].
// `a` is dimension-major (a[k * n + i]), `b` the second sequence reversed and
// dimension-major (b[k * m + (m - 1 - j)]), so along a diagonal both are read
// forwards: b index = i + off with off = m - 1 - d. p2, p1, cur point one past
// the start of their buffers (index -1 is valid).
struct Diagonal {
  const double* a;
  const double* b;
  int n, m, dims;
  int lo, hi, off;
  const double* p2;  // diagonal d - 2
  const double* p1;  // diagonal d - 1
  double* cur;
};

template <bool kSquared>
inline double LocalCost(const Diagonal& g, int i) {
  if (g.dims == 1) {
    const double x = g.a[i] - g.b[i + g.off];
    return kSquared ? x * x : std::fabs(x);
  }
  double s = 0.0;
  for (int k = 0; k < g.dims; ++k) {
    const double x = g.a[k * g.n + i] - g.b[k * g.m + i + g.off];
    s += x * x;
  }
  return kSquared ? s : std::sqrt(s);
}

template <bool kSquared>
inline void DiagonalCell(const Diagonal& g, int i) {
  const double up = std::min(g.p2[i - 1], g.p1[i - 1]);  // (i-1, j-1), (i-1, j)
  g.cur[i] = LocalCost<kSquared>(g, i) + std::min(up, g.p1[i]);  // (i, j-1)
}

template <bool kSquared>
void DiagonalScalar(const Diagonal& g) {
  for (int i = g.lo; i <= g.hi; ++i) DiagonalCell<kSquared>(g, i);
}

#ifdef TB_DTW_X86
// The same arithmetic four cells at a time (no FMA: results are bit-identical
// to the scalar loop, so machines with and without AVX2 agree).
template <bool kSquared>
__attribute__((target("avx2"))) void DiagonalAvx2(const Diagonal& g) {
  const __m256d sign = _mm256_set1_pd(-0.0);
  int i = g.lo;
  for (; i + 3 <= g.hi; i += 4) {
    __m256d c;
    if (g.dims == 1) {
      const __m256d x = _mm256_sub_pd(_mm256_loadu_pd(g.a + i), _mm256_loadu_pd(g.b + i + g.off));
      c = kSquared ? _mm256_mul_pd(x, x) : _mm256_andnot_pd(sign, x);
    } else {
      __m256d s = _mm256_setzero_pd();
      for (int k = 0; k < g.dims; ++k) {
        const __m256d x = _mm256_sub_pd(_mm256_loadu_pd(g.a + k * g.n + i),
                                        _mm256_loadu_pd(g.b + k * g.m + i + g.off));
        s = _mm256_add_pd(s, _mm256_mul_pd(x, x));
      }
      c = kSquared ? s : _mm256_sqrt_pd(s);
    }
    // _mm256_min_pd(x, y) is (x < y ? x : y), as std::min(y, x): no NaNs here.
    const __m256d up = _mm256_min_pd(_mm256_loadu_pd(g.p1 + i - 1), _mm256_loadu_pd(g.p2 + i - 1));
    const __m256d best = _mm256_min_pd(_mm256_loadu_pd(g.p1 + i), up);
    _mm256_storeu_pd(g.cur + i, _mm256_add_pd(c, best));
  }
  for (; i <= g.hi; ++i) DiagonalCell<kSquared>(g, i);
}

bool g_vector_kernel = true;

bool HaveAvx2() {
  static const bool have = __builtin_cpu_supports("avx2");
  return have && g_vector_kernel;
}
#endif

template <bool kSquared>
void DiagonalStep(const Diagonal& g) {
#ifdef TB_DTW_X86
  if (HaveAvx2()) return DiagonalAvx2<kSquared>(g);
#endif
  DiagonalScalar<kSquared>(g);
}

int FloorHalf(int x) { return x >= 0 ? x / 2 : -((-x + 1) / 2); }
int CeilHalf(int x) { return -FloorHalf(-x); }

int EffectiveWindow(const DtwOptions& o, int n, int m) {
  if (o.window < 0) return -1;
  return std::max(o.window, std::abs(n - m));
}

void Grow(std::vector<double>& v, size_t size) {
  if (v.size() < size) v.resize(size);
}

// The summed local cost D(n-1, m-1) by the wavefront; a, b as in Diagonal.
double Sweep(const double* a, int n, const double* b_rev, int m, int dims, const DtwOptions& o,
             std::vector<double>& diagonals) {
  const size_t stride = static_cast<size_t>(n) + 2;
  Grow(diagonals, 3 * stride);
  double* buf[3] = {diagonals.data() + 1, diagonals.data() + stride + 1, diagonals.data() + 2 * stride + 1};
  std::fill(diagonals.begin(), diagonals.begin() + static_cast<long>(3 * stride), kInf);
  buf[0][-1] = 0.0;  // diagonal -2 holds the virtual origin D(-1,-1) = 0
  const int window = EffectiveWindow(o, n, m);
  int k2 = 0, k1 = 1, kc = 2;  // buffers of diagonals d-2, d-1, d
  for (int d = 0; d <= n + m - 2; ++d) {
    int lo = std::max(0, d - m + 1), hi = std::min(n - 1, d);
    if (window >= 0) {
      lo = std::max(lo, CeilHalf(d - window));
      hi = std::min(hi, FloorHalf(d + window));
    }
    Diagonal g{a, b_rev, n, m, dims, lo, hi, m - 1 - d, buf[k2], buf[k1], buf[kc]};
    if (lo <= hi) {
      if (o.cost == DtwCost::kSquared) {
        DiagonalStep<true>(g);
      } else {
        DiagonalStep<false>(g);
      }
    }
    // Guards: the next two diagonals read one cell beyond each end.
    buf[kc][lo - 1] = kInf;
    buf[kc][std::min(hi + 1, n)] = kInf;
    const int t = k2;
    k2 = k1;
    k1 = kc;
    kc = t;
  }
  return buf[k1][n - 1];
}

double Finish(double summed, DtwCost cost) { return cost == DtwCost::kSquared ? std::sqrt(summed) : summed; }

void CheckShapes(Eigen::Index n, Eigen::Index m, Eigen::Index da, Eigen::Index db) {
  if (n < 1 || m < 1) throw std::invalid_argument("Dtw: both sequences need at least one sample");
  if (da != db || da < 1) throw std::invalid_argument("Dtw: sequences differ in dimensions");
  if (n > 100'000'000 || m > 100'000'000) throw std::invalid_argument("Dtw: sequence too long");
}

}  // namespace

void DtwUseVectorKernel(bool on) {
#ifdef TB_DTW_X86
  g_vector_kernel = on;
#else
  (void)on;
#endif
}

const char* DtwCostName(DtwCost cost) { return cost == DtwCost::kSquared ? "squared" : "abs"; }

bool ParseDtwCost(const std::string& text, DtwCost* cost) {
  if (text == "abs") {
    *cost = DtwCost::kAbs;
    return true;
  }
  if (text == "squared") {
    *cost = DtwCost::kSquared;
    return true;
  }
  return false;
}

void DtwWorkspace::reserve(int n, int m, int dims, bool with_path) {
  Grow(diagonals_, 3 * (static_cast<size_t>(n) + 2));
  Grow(a_, static_cast<size_t>(n) * dims);
  Grow(b_rev_, static_cast<size_t>(m) * dims);
  if (with_path) Grow(matrix_, (static_cast<size_t>(n) + 1) * (static_cast<size_t>(m) + 1));
}

double Dtw(const double* a, int n, const double* b, int m, const DtwOptions& options, DtwWorkspace& ws) {
  CheckShapes(n, m, 1, 1);
  Grow(ws.b_rev_, static_cast<size_t>(m));
  for (int j = 0; j < m; ++j) ws.b_rev_[m - 1 - j] = b[j];
  return Finish(Sweep(a, n, ws.b_rev_.data(), m, 1, options, ws.diagonals_), options.cost);
}

double Dtw(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b,
           const DtwOptions& options, DtwWorkspace& ws) {
  CheckShapes(a.rows(), b.rows(), a.cols(), b.cols());
  const int n = static_cast<int>(a.rows()), m = static_cast<int>(b.rows()), dims = static_cast<int>(a.cols());
  Grow(ws.a_, static_cast<size_t>(n) * dims);
  Grow(ws.b_rev_, static_cast<size_t>(m) * dims);
  for (int k = 0; k < dims; ++k) {
    for (int i = 0; i < n; ++i) ws.a_[static_cast<size_t>(k) * n + i] = a(i, k);
    for (int j = 0; j < m; ++j) ws.b_rev_[static_cast<size_t>(k) * m + (m - 1 - j)] = b(j, k);
  }
  return Finish(Sweep(ws.a_.data(), n, ws.b_rev_.data(), m, dims, options, ws.diagonals_), options.cost);
}

DtwResult DtwWithPath(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b,
                      const DtwOptions& options, DtwWorkspace& ws, std::vector<DtwStep>* path) {
  CheckShapes(a.rows(), b.rows(), a.cols(), b.cols());
  const int n = static_cast<int>(a.rows()), m = static_cast<int>(b.rows()), dims = static_cast<int>(a.cols());
  const size_t cols = static_cast<size_t>(m) + 1;
  Grow(ws.matrix_, (static_cast<size_t>(n) + 1) * cols);
  double* D = ws.matrix_.data();
  std::fill(D, D + (static_cast<size_t>(n) + 1) * cols, kInf);
  D[0] = 0.0;
  const int window = EffectiveWindow(options, n, m);
  const bool squared = options.cost == DtwCost::kSquared;
  for (int i = 0; i < n; ++i) {
    int j0 = 0, j1 = m - 1;
    if (window >= 0) {
      j0 = std::max(0, i - window);
      j1 = std::min(m - 1, i + window);
    }
    double* row = D + (static_cast<size_t>(i) + 1) * cols + 1;
    const double* above = row - cols;
    for (int j = j0; j <= j1; ++j) {
      double s = 0.0;
      for (int k = 0; k < dims; ++k) {
        const double x = a(i, k) - b(j, k);
        s += x * x;
      }
      const double c = squared ? s : (dims == 1 ? std::fabs(a(i, 0) - b(j, 0)) : std::sqrt(s));
      row[j] = c + std::min(std::min(above[j - 1], above[j]), row[j - 1]);
    }
  }
  DtwResult r;
  r.cost = Finish(D[static_cast<size_t>(n) * cols + m], options.cost);
  // Back from (n-1, m-1) to (0, 0).
  if (path) path->clear();
  int i = n - 1, j = m - 1;
  while (true) {
    ++r.path_length;
    if (path) path->push_back({i, j});
    if (i == 0 && j == 0) break;
    const double diag = D[static_cast<size_t>(i) * cols + j];        // (i-1, j-1)
    const double up = D[static_cast<size_t>(i) * cols + j + 1];      // (i-1, j)
    const double left = D[(static_cast<size_t>(i) + 1) * cols + j];  // (i, j-1)
    if (diag <= up && diag <= left) {
      --i;
      --j;
    } else if (up <= left) {
      --i;
    } else {
      --j;
    }
  }
  if (path) std::reverse(path->begin(), path->end());
  return r;
}

}  // namespace tb
