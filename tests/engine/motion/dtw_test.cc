#include "engine/motion/dtw.h"

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "tests/common/alloc_counter.h"

namespace tb {
namespace {

Eigen::MatrixXd Seq(std::vector<double> v) {
  return Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

double Cost(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, DtwCost cost, int window = -1) {
  DtwWorkspace ws;
  DtwOptions o;
  o.cost = cost;
  o.window = window;
  const double fast = Dtw(a, b, o, ws);
  const double full = DtwWithPath(a, b, o, ws).cost;
  EXPECT_NEAR(fast, full, 1e-12);  // the wavefront and the full matrix agree
  return fast;
}

// Published examples.
TEST(Dtw, DtaidistanceExample) {
  // dtaidistance docs: dtw.distance(s1, s2) = sqrt(2) (squared cost).
  const Eigen::MatrixXd s1 = Seq({0, 0, 1, 2, 1, 0, 1, 0, 0}), s2 = Seq({0, 1, 2, 0, 0, 0, 0, 0, 0});
  EXPECT_NEAR(Cost(s1, s2, DtwCost::kSquared), std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(Cost(s1, s2, DtwCost::kAbs), 2.0, 1e-15);
}

TEST(Dtw, TslearnExample) {
  // tslearn docs: dtw([1, 2, 3], [1., 2., 2., 3., 4.]) = 1.0.
  EXPECT_NEAR(Cost(Seq({1, 2, 3}), Seq({1, 2, 2, 3, 4}), DtwCost::kSquared), 1.0, 1e-15);
}

TEST(Dtw, FastdtwExample) {
  // fastdtw README: fastdtw([1,2,3,4,5], [2,3,4], dist=euclidean) distance 2.0.
  EXPECT_NEAR(Cost(Seq({1, 2, 3, 4, 5}), Seq({2, 3, 4}), DtwCost::kAbs), 2.0, 1e-15);
}

// Independent reference: the minimum over every warping path, enumerated.
double BruteForce(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, DtwCost cost, int window) {
  const int n = static_cast<int>(a.rows()), m = static_cast<int>(b.rows());
  if (window >= 0) window = std::max(window, std::abs(n - m));
  double best = std::numeric_limits<double>::infinity();
  std::function<void(int, int, double)> walk = [&](int i, int j, double sum) {
    if (window >= 0 && std::abs(i - j) > window) return;
    const double d = (a.row(i) - b.row(j)).norm();
    sum += cost == DtwCost::kSquared ? d * d : d;
    if (i == n - 1 && j == m - 1) {
      best = std::min(best, sum);
      return;
    }
    if (i + 1 < n) walk(i + 1, j, sum);
    if (j + 1 < m) walk(i, j + 1, sum);
    if (i + 1 < n && j + 1 < m) walk(i + 1, j + 1, sum);
  };
  walk(0, 0, 0.0);
  return cost == DtwCost::kSquared ? std::sqrt(best) : best;
}

TEST(Dtw, MatchesEveryPathEnumeratedOnRandomShortSeries) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> len(1, 7), dims(1, 3), win(-1, 4);
  std::normal_distribution<double> v(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = len(rng), m = len(rng), d = dims(rng), w = win(rng);
    Eigen::MatrixXd a(n, d), b(m, d);
    for (int i = 0; i < a.size(); ++i) a.data()[i] = v(rng);
    for (int i = 0; i < b.size(); ++i) b.data()[i] = v(rng);
    for (DtwCost c : {DtwCost::kAbs, DtwCost::kSquared}) {
      EXPECT_NEAR(Cost(a, b, c, w), BruteForce(a, b, c, w), 1e-12)
          << "trial " << trial << " n " << n << " m " << m << " dims " << d << " window " << w;
    }
  }
}

TEST(Dtw, LongSeriesAgreeWithTheFullMatrix) {
  // Exercises the 4-wide kernel and its tails on long diagonals, with windows.
  std::mt19937 rng(11);
  std::normal_distribution<double> v(0.0, 1.0);
  Eigen::MatrixXd a(203, 1), b(171, 1), a2(120, 2), b2(97, 2);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = v(rng);
  for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = v(rng);
  for (Eigen::Index i = 0; i < a2.size(); ++i) a2.data()[i] = v(rng);
  for (Eigen::Index i = 0; i < b2.size(); ++i) b2.data()[i] = v(rng);
  for (int w : {-1, 0, 5, 40})
    for (DtwCost c : {DtwCost::kAbs, DtwCost::kSquared}) {
      Cost(a, b, c, w);
      Cost(a2, b2, c, w);
    }
}

TEST(Dtw, VectorAndScalarKernelsGiveIdenticalBits) {
  std::mt19937 rng(13);
  std::normal_distribution<double> v(0.0, 1.0);
  Eigen::MatrixXd a(171, 1), b(160, 1), a3(77, 3), b3(90, 3);
  for (Eigen::MatrixXd* s : {&a, &b, &a3, &b3})
    for (Eigen::Index i = 0; i < s->size(); ++i) s->data()[i] = v(rng);
  DtwWorkspace ws;
  for (DtwCost c : {DtwCost::kAbs, DtwCost::kSquared})
    for (int w : {-1, 7}) {
      DtwOptions o;
      o.cost = c;
      o.window = w;
      DtwUseVectorKernel(false);
      const double s1 = Dtw(a, b, o, ws), s3 = Dtw(a3, b3, o, ws);
      DtwUseVectorKernel(true);
      EXPECT_EQ(Dtw(a, b, o, ws), s1);
      EXPECT_EQ(Dtw(a3, b3, o, ws), s3);
    }
}

TEST(Dtw, WindowZeroOnEqualLengthsIsTheLockstepDistance) {
  const Eigen::MatrixXd a = Seq({0, 1, 2, 4}), b = Seq({0, 0, 1, 2});
  EXPECT_NEAR(Cost(a, b, DtwCost::kAbs, 0), 0 + 1 + 1 + 2, 1e-15);
  EXPECT_NEAR(Cost(a, b, DtwCost::kSquared, 0), std::sqrt(0 + 1 + 1 + 4), 1e-15);
  // Unwindowed the path warps (a0-b0, a0-b1, a1-b2, a2-b3, a3-b3): 0 + 0 + 0 + 0 + 2.
  EXPECT_NEAR(Cost(a, b, DtwCost::kAbs), 2.0, 1e-15);
  EXPECT_NEAR(Cost(a, b, DtwCost::kAbs, 1), 2.0, 1e-15);
  // A window narrower than the length difference is widened to it.
  EXPECT_NEAR(Cost(Seq({1, 2, 3, 4, 5}), Seq({2, 3, 4}), DtwCost::kAbs, 0), 2.0, 1e-15);
}

TEST(Dtw, PathIsMonotoneAndSumsToTheCost) {
  const Eigen::MatrixXd a = Seq({0, 0, 1, 2, 1, 0, 1, 0, 0}), b = Seq({0, 1, 2, 0, 0, 0, 0, 0, 0});
  DtwWorkspace ws;
  std::vector<DtwStep> path;
  const DtwResult r = DtwWithPath(a, b, DtwOptions{}, ws, &path);
  ASSERT_EQ(static_cast<int>(path.size()), r.path_length);
  EXPECT_EQ(path.front().i, 0);
  EXPECT_EQ(path.front().j, 0);
  EXPECT_EQ(path.back().i, 8);
  EXPECT_EQ(path.back().j, 8);
  double sum = 0.0;
  for (size_t k = 0; k < path.size(); ++k) {
    sum += std::abs(a(path[k].i, 0) - b(path[k].j, 0));
    if (k == 0) continue;
    const int di = path[k].i - path[k - 1].i, dj = path[k].j - path[k - 1].j;
    EXPECT_TRUE((di == 1 || di == 0) && (dj == 1 || dj == 0) && di + dj > 0);
  }
  EXPECT_NEAR(sum, r.cost, 1e-15);
  // Identical sequences: the diagonal, n cells, cost 0.
  const DtwResult same = DtwWithPath(a, a, DtwOptions{}, ws, nullptr);
  EXPECT_EQ(same.path_length, 9);
  EXPECT_EQ(same.cost, 0.0);
}

TEST(Dtw, PlainArrayOverloadAgrees) {
  const std::vector<double> a = {1, 2, 3, 4, 5}, b = {2, 3, 4};
  DtwWorkspace ws;
  EXPECT_NEAR(Dtw(a.data(), 5, b.data(), 3, DtwOptions{}, ws), 2.0, 1e-15);
}

TEST(Dtw, RepeatedCallsWithAWorkspaceDoNotAllocate) {
  std::mt19937 rng(5);
  std::normal_distribution<double> v(0.0, 1.0);
  Eigen::VectorXd a(171), b(150);
  for (Eigen::Index i = 0; i < a.size(); ++i) a[i] = v(rng);
  for (Eigen::Index i = 0; i < b.size(); ++i) b[i] = v(rng);
  DtwWorkspace ws;
  ws.reserve(171, 171, 1, true);
  std::vector<DtwStep> path;
  path.reserve(400);
  DtwOptions o;
  int64_t allocations = 0;
  double sum = 0.0;
  {
    testing_util::AllocationCounter counter;
    for (int k = 0; k < 5; ++k) {
      sum += Dtw(a, b, o, ws);
      sum += Dtw(a.data(), 171, b.data(), 150, o, ws);
      sum += DtwWithPath(a, b, o, ws, &path).cost;
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(sum, 0.0);
}

TEST(Dtw, CostNames) {
  DtwCost c = DtwCost::kAbs;
  EXPECT_TRUE(ParseDtwCost("squared", &c));
  EXPECT_EQ(c, DtwCost::kSquared);
  EXPECT_FALSE(ParseDtwCost("euclid", &c));
  EXPECT_STREQ(DtwCostName(DtwCost::kAbs), "abs");
}

}  // namespace
}  // namespace tb
