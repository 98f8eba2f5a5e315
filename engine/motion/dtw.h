// Dynamic time warping between two sampled sequences, with the local cost made
// explicit: `abs` sums the per-sample distance ||x_i - y_j|| along the best path
// (Multi-Joint AMI, n.d., eq. (1); |x - y| for one joint), `squared` is the square root of the
// sum of ||x_i - y_j||^2 along the path that minimises that sum (dtaidistance's
// convention). Optional Sakoe-Chiba window and warping path; several dimensions
// are compared by the Euclidean norm per sample.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace tb {

enum class DtwCost { kAbs, kSquared };
const char* DtwCostName(DtwCost cost);
// "abs" or "squared"; false for anything else.
bool ParseDtwCost(const std::string& text, DtwCost* cost);

struct DtwOptions {
  DtwCost cost = DtwCost::kAbs;
  // Sakoe-Chiba band: only cells with |i - j| <= window are used; < 0 means no
  // window. A window narrower than |n - m| is widened to it so the end cell can
  // be reached (dtaidistance does the same). dtaidistance's `window=w` is
  // window = w - 1 here (it allows |i - j| < w).
  int window = -1;
};

// One cell of a warping path: sample i of the first sequence against sample j
// of the second (0-based).
struct DtwStep {
  int i = 0, j = 0;
};

struct DtwResult {
  double cost = 0.0;
  int path_length = 0;  // cells on the path, (0,0) .. (n-1,m-1)
};

// Buffers reused between calls, so repeated DTWs of sequences no longer than
// the longest seen do not allocate. One per thread.
class DtwWorkspace {
 public:
  DtwWorkspace() = default;
  // Sizes the buffers for sequences up to n x m samples of `dims` dimensions,
  // with or without a path (the full (n+1) x (m+1) matrix).
  void reserve(int n, int m, int dims, bool with_path);

 private:
  friend double Dtw(const Eigen::Ref<const Eigen::MatrixXd>&, const Eigen::Ref<const Eigen::MatrixXd>&,
                    const DtwOptions&, DtwWorkspace&);
  friend double Dtw(const double*, int, const double*, int, const DtwOptions&, DtwWorkspace&);
  friend DtwResult DtwWithPath(const Eigen::Ref<const Eigen::MatrixXd>&, const Eigen::Ref<const Eigen::MatrixXd>&,
                               const DtwOptions&, DtwWorkspace&, std::vector<DtwStep>*);
  std::vector<double> diagonals_;  // three anti-diagonals (wavefront), n + 2 each
  std::vector<double> a_, b_rev_;  // samples dimension-major; b reversed
  std::vector<double> matrix_;     // (n+1) x (m+1), only with a path
};

// The DTW cost of `a` (n samples x d dimensions, one row per sample) against
// `b` (m x d). O(n + m) memory: the cost matrix is swept by anti-diagonals
// (three rolling diagonals instead of two rolling rows, because the cells of
// an anti-diagonal do not depend on each other and are computed 4 at a time
// with AVX2 where the CPU has it). Both must hold at least one sample and the
// same number of dimensions (std::invalid_argument otherwise: check user
// input before).
double Dtw(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b,
           const DtwOptions& options, DtwWorkspace& workspace);
// One dimension, plain arrays.
double Dtw(const double* a, int n, const double* b, int m, const DtwOptions& options, DtwWorkspace& workspace);

// The cost with the whole (n+1) x (m+1) matrix kept, the path length and, if
// `path` is not null, the path itself from (0,0) to (n-1,m-1). Ties on the way
// back prefer the diagonal, then a step in i, then a step in j.
DtwResult DtwWithPath(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b,
                      const DtwOptions& options, DtwWorkspace& workspace, std::vector<DtwStep>* path = nullptr);

// Turns the vector (AVX2) kernel of Dtw off or on (on by default where the CPU
// has AVX2), for tests and benchmarks that compare it with the scalar loop.
// Not thread-safe: call before starting threads.
void DtwUseVectorKernel(bool on);

}  // namespace tb
