#include "tests/engine/recording/alloc_counter.h"

#include <cstdlib>
#include <new>

namespace {
thread_local bool g_counting = false;
thread_local int64_t g_allocations = 0;
}  // namespace

// In a file of its own so the compiler does not pair these malloc/free calls
// with inlined new/delete expressions elsewhere.
void* operator new(std::size_t n) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace tb {

void StartCountingAllocations() {
  g_allocations = 0;
  g_counting = true;
}

int64_t StopCountingAllocations() {
  g_counting = false;
  return g_allocations;
}

}  // namespace tb
