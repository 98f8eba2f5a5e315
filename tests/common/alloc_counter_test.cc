// Checks that the allocation counter sees every allocation function, only on
// the armed thread, and in particular an Eigen temporary that the old
// operator-new-only counters this one replaces
// (one per test module) did not see.
#include "tests/common/alloc_counter.h"

#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <thread>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

namespace tb::testing_util {
namespace {

// Keeps the optimiser from removing a malloc/free pair.
void Escape(void* p) { asm volatile("" : : "g"(p) : "memory"); }

bool HasOperatorNewCount() { return AllocationCounter().operatorNewCount() >= 0; }

TEST(AllocationCounter, CountsEveryCAllocationFunction) {
  AllocationCounter count;
  void* a = std::malloc(24);
  Escape(a);
  void* b = std::calloc(3, 8);
  Escape(b);
  void* c = std::realloc(a, 4000);
  Escape(c);
  void* d = aligned_alloc(64, 128);
  Escape(d);
  void* e = nullptr;
  ASSERT_EQ(posix_memalign(&e, 32, 100), 0);
  Escape(e);
  void* f = memalign(128, 256);
  Escape(f);
  const int64_t n = count.count();
  for (void* p : {b, c, d, e, f}) std::free(p);
  EXPECT_EQ(n, 6) << AllocationCountingMode();
  EXPECT_EQ(reinterpret_cast<uintptr_t>(d) % 64, 0u);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(e) % 32, 0u);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(f) % 128, 0u);
  if (HasOperatorNewCount()) {
    EXPECT_EQ(count.operatorNewCount(), 0);
  }
}

struct alignas(64) Wide {
  double v[8];
};

TEST(AllocationCounter, CountsEveryOperatorNew) {
  AllocationCounter count;
  int* a = new int(1);
  Escape(a);
  int* b = new int[5];
  Escape(b);
  Wide* c = new Wide;  // aligned new
  Escape(c);
  Wide* d = new Wide[2];
  Escape(d);
  int* e = new (std::nothrow) int(2);
  Escape(e);
  const int64_t n = count.count();
  const int64_t n_new = count.operatorNewCount();
  EXPECT_EQ(reinterpret_cast<uintptr_t>(c) % 64, 0u);
  delete a;
  delete[] b;
  delete c;
  delete[] d;
  delete e;
  EXPECT_EQ(n, 5) << AllocationCountingMode();
  if (HasOperatorNewCount()) {
    EXPECT_EQ(n_new, 5);
  }
}

TEST(AllocationCounter, NestsAndStopsWhenDestroyed) {
  AllocationCounter outer;
  {
    AllocationCounter inner;
    std::vector<double> v(10);
    Escape(v.data());
    EXPECT_EQ(inner.count(), 1);
  }
  EXPECT_EQ(outer.count(), 1);
  const int64_t before = [] {
    AllocationCounter probe;
    return probe.count();
  }();
  EXPECT_EQ(before, 0);
}

TEST(AllocationCounter, OtherThreadsDoNotCount) {
  std::atomic<int> stage{0};
  std::thread worker([&] {
    while (stage.load() != 1) std::this_thread::yield();
    for (int i = 0; i < 100; ++i) {
      void* p = std::malloc(64);
      Escape(p);
      std::free(p);
    }
    stage.store(2);
  });
  int64_t n = -1;
  {
    AllocationCounter count;
    stage.store(1);
    while (stage.load() != 2) std::this_thread::yield();
    n = count.count();
  }
  worker.join();
  EXPECT_EQ(n, 0);
}

// A DMP-style step (forcing term = weights * basis activations, then a
// spring-damper update) written the way Dmp::step must not be: `f = W * psi`
// without noalias() makes Eigen evaluate the product into a dynamic-size
// temporary, allocated with std::malloc (Eigen's aligned_malloc), never with
// operator new.
struct StepLike {
  Eigen::MatrixXd weights = Eigen::MatrixXd::Constant(2, 10, 0.5);
  Eigen::VectorXd psi = Eigen::VectorXd::LinSpaced(10, 0.1, 1.0);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(2);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(2), v = Eigen::VectorXd::Zero(2);
  Eigen::VectorXd goal = Eigen::VectorXd::Ones(2);
  void step(double dt, bool with_temporary) {
    if (with_temporary) {
      f = weights * psi;  // hidden temporary
    } else {
      f.noalias() = weights * psi;
    }
    v += dt * (25.0 * (goal - y) - 10.0 * v + f);
    y += dt * v;
  }
};

TEST(AllocationCounter, SeesTheEigenTemporaryThatOperatorNewCountersMissed) {
  StepLike dmp;
  int64_t clean = -1;
  {
    AllocationCounter count;
    for (int k = 0; k < 100; ++k) dmp.step(0.001, false);
    clean = count.count();
  }
  EXPECT_EQ(clean, 0);
  AllocationCounter count;
  for (int k = 0; k < 100; ++k) dmp.step(0.001, true);
  EXPECT_EQ(count.count(), 100) << AllocationCountingMode();  // one temporary per step
  // The old counters replaced only operator new: they saw none of them.
  if (HasOperatorNewCount()) {
    EXPECT_EQ(count.operatorNewCount(), 0);
  }
  EXPECT_GT(dmp.y.sum(), 0.0);
}

}  // namespace
}  // namespace tb::testing_util
