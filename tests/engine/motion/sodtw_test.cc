#include "engine/motion/sodtw.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "tests/common/alloc_counter.h"

namespace tb {
namespace {

constexpr double kPi = 3.14159265358979323846;

// One reference cycle of 60 samples, 4 joints (fist-bump-like ranges).
Eigen::MatrixXd ReferenceCycle(int m = 60) {
  Eigen::MatrixXd r(m, 4);
  const double amp[4] = {0.4, 0.03, 0.07, 0.42};
  for (int i = 0; i < m; ++i)
    for (int x = 0; x < 4; ++x) r(i, x) = 0.5 * x + amp[x] * std::cos(2 * kPi * i / m + 0.3 * x);
  return r;
}

// A person moving at w rad/sample from phase psi, noisy.
Eigen::MatrixXd Person(int n, double w, double psi, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> e(0.0, 0.02);
  Eigen::MatrixXd p(n, 4);
  const double amp[4] = {0.45, 0.03, 0.06, 0.4};
  for (int j = 0; j < n; ++j)
    for (int x = 0; x < 4; ++x) p(j, x) = 0.5 * x + amp[x] * std::cos(w * j + psi + 0.3 * x) + e(rng);
  return p;
}

TEST(Sodtw, FinalSegmentCostsEqualBatchDtw) {
  const Eigen::MatrixXd ref = ReferenceCycle();
  const Eigen::Vector4d kappa(0.45, 0.0, 0.05, 0.5);
  const double w = 0.09, psi = 0.4;
  const Eigen::MatrixXd person = Person(400, w, psi, 1);
  SodtwTracker t(ref, kappa, 0.0);
  t.setPersonPhase(w, psi);
  DtwWorkspace ws;
  int closed = 0;
  for (int j = 0; j < person.rows(); ++j) {
    const Eigen::VectorXd y = person.row(j).transpose();
    if (t.push(y)) {
      const SodtwSegment& s = t.lastClosed();
      EXPECT_TRUE(s.complete);
      EXPECT_EQ(s.start + s.length, j);
      double total = 0.0;
      for (int x = 0; x < 4; ++x) {
        const Eigen::VectorXd seg = person.col(x).segment(s.start, s.length);
        const Eigen::VectorXd r = ref.col(x);
        const double batch = Dtw(r.data(), 60, seg.data(), s.length, DtwOptions{}, ws);
        EXPECT_NEAR(t.lastClosedJointCost(x), batch, 1e-12) << "segment at " << s.start << " joint " << x;
        total += kappa[x] * batch;
      }
      EXPECT_NEAR(s.cost, total, 1e-12);
      ++closed;
    }
    // The running cost of the open segment is the batch DTW of it so far.
    if (j % 37 == 0) {
      const SodtwSegment o = t.open();
      const Eigen::VectorXd seg = person.col(3).segment(o.start, o.length);
      const Eigen::VectorXd r = ref.col(3);
      EXPECT_NEAR(t.openJointCost(3), Dtw(r.data(), 60, seg.data(), o.length, DtwOptions{}, ws), 1e-12);
    }
  }
  EXPECT_GE(closed, 4);
}

// Boundaries where w j + psi first reaches 2 pi k (reference phase 0), at
// least pi after the segment's start phase.
std::vector<int> ExpectedStarts(int n, double w, double psi) {
  std::vector<int> starts = {0};
  double start_phase = psi;
  for (int k = 1; k < 100; ++k) {
    const double b = 2 * kPi * k;
    if (b < start_phase + kPi) continue;
    const int j = static_cast<int>(std::ceil((b - psi) / w));
    if (j >= n) break;
    starts.push_back(j);
    start_phase = w * j + psi;
  }
  return starts;
}

TEST(Sodtw, SegmentsStartWhereThePersonsCycleStarts) {
  const Eigen::MatrixXd ref = ReferenceCycle();
  for (auto [w, psi] : {std::pair{0.1, 0.5}, std::pair{0.1, -0.3}, std::pair{0.05, 2.0}, std::pair{0.23, 0.0}}) {
    const Eigen::MatrixXd person = Person(300, w, psi, 2);
    SodtwTracker t(ref, Eigen::Vector4d(0.5, 0, 0, 0.5), 0.0);
    t.setPersonPhase(w, psi);
    std::vector<int> starts = {0};
    for (int j = 0; j < 300; ++j)
      if (t.push(Eigen::VectorXd(person.row(j).transpose()))) starts.push_back(j);
    EXPECT_EQ(starts, ExpectedStarts(300, w, psi)) << "w " << w << " psi " << psi;
  }
  // By hand for w 0.1, psi 0.5: ceil((2 pi - 0.5) / 0.1) = 58, ceil((4 pi - 0.5) / 0.1) = 121, 184, 247.
  EXPECT_EQ(ExpectedStarts(300, 0.1, 0.5), (std::vector<int>{0, 58, 121, 184, 247}));
  // Starting 0.3 rad before a boundary: no 3-sample sliver, the first segment runs to 2 pi + 0.3.
  EXPECT_EQ(ExpectedStarts(300, 0.1, -0.3)[1], 66);
}

TEST(Sodtw, PushIsAllocationFreeAndItsMemoryDoesNotGrow) {
  const Eigen::MatrixXd ref = ReferenceCycle();
  SodtwTracker t(ref, Eigen::Vector4d(0.25, 0.25, 0.25, 0.25), 0.0);
  t.setPersonPhase(0.1, 0.0);
  EXPECT_EQ(t.columnDoubles(), 2u * 61 * 4);
  const Eigen::MatrixXd person = Person(10000, 0.1, 0.0, 3);
  std::vector<double> row(4);
  int64_t allocations = 0;
  int closed = 0;
  {
    testing_util::AllocationCounter counter;
    for (int j = 0; j < 10000; ++j) {
      for (int x = 0; x < 4; ++x) row[x] = person(j, x);
      closed += t.push(row.data());
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(t.columnDoubles(), 2u * 61 * 4);
  EXPECT_GT(closed, 150);
}

TEST(Sodtw, NewReferenceAppliesFromTheNextSegment) {
  const Eigen::MatrixXd ref = ReferenceCycle(60), ref2 = ReferenceCycle(40);
  const Eigen::MatrixXd person = Person(200, 0.1, 0.5, 4);
  SodtwTracker t(ref, Eigen::Vector4d(0, 0, 0, 1), 0.0);
  t.setPersonPhase(0.1, 0.5);
  DtwWorkspace ws;
  for (int j = 0; j < 10; ++j) t.push(Eigen::VectorXd(person.row(j).transpose()));
  t.setReference(ref2, 0.0);
  EXPECT_EQ(t.referenceSamples(), 60);
  int j = 10;
  while (!t.push(Eigen::VectorXd(person.row(j).transpose()))) ++j;
  EXPECT_EQ(t.referenceSamples(), 40);
  const Eigen::VectorXd r60 = ref.col(3), seg = person.col(3).head(58);
  EXPECT_NEAR(t.lastClosedJointCost(3), Dtw(r60.data(), 60, seg.data(), 58, DtwOptions{}, ws), 1e-12);
}

TEST(RangeWeights, SeedOneTableOneFistBump) {
  // Joints with Table I's ranges (rad): alpha 0.7955, beta 0.0487, gamma 0.8525, theta 0.1312.
  const double range[4] = {0.795548411, 0.048682412, 0.852457816, 0.131227326};
  Eigen::MatrixXd m(100, 4);
  for (int i = 0; i < 100; ++i)
    for (int x = 0; x < 4; ++x) m(i, x) = 0.5 * range[x] * std::sin(2 * kPi * i / 99.0 * 2 + x) ;
  for (int x = 0; x < 4; ++x) {  // make the sampled range exact
    m(0, x) = 0.5 * range[x];
    m(1, x) = -0.5 * range[x];
  }
  const Eigen::VectorXd k = RangeWeights(m, 0.1);
  // Shares 0.435, 0.027, 0.466, 0.072: beta and theta are left out, as the paper does.
  EXPECT_EQ(k[1], 0.0);
  EXPECT_EQ(k[3], 0.0);
  EXPECT_NEAR(k[0], 0.795548411 / (0.795548411 + 0.852457816), 1e-12);
  EXPECT_NEAR(k[2], 0.852457816 / (0.795548411 + 0.852457816), 1e-12);
  // No threshold: plain shares.
  const Eigen::VectorXd all = RangeWeights(m, 0.0);
  EXPECT_NEAR(all[1], 0.048682412 / 1.827915965, 1e-12);
  EXPECT_NEAR(all.sum(), 1.0, 1e-15);
  EXPECT_NEAR(RangeWeights(Eigen::MatrixXd::Ones(5, 2))[0], 0.5, 0.0);
}

}  // namespace
}  // namespace tb
