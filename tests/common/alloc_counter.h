// Counts the heap allocations made by the calling thread while an
// AllocationCounter is alive, for the "does not allocate" tests of hot loops.
// Link tb_test_alloc: it replaces malloc, calloc, realloc, aligned_alloc,
// posix_memalign, memalign and every global operator new of the test
// executable (forwarding to glibc's allocator), so an Eigen temporary, which
// goes through std::malloc and not operator new, is counted as well. Under
// AddressSanitizer, which owns malloc, it counts through the sanitizer's
// malloc hook instead (every allocation, but no separate operator-new count).
#pragma once

#include <cstdint>

namespace tb::testing_util {

// "malloc+new" (interposed) or "asan-hook" (under AddressSanitizer).
const char* AllocationCountingMode();

class AllocationCounter {
 public:
  AllocationCounter();  // starts counting this thread's allocations (nests)
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;

  // Allocations of any kind by this thread since construction.
  int64_t count() const;
  // Only those made through a global operator new: what the per-test
  // operator-new replacements used to count. -1 when the build cannot tell
  // them apart (AddressSanitizer).
  int64_t operatorNewCount() const;

 private:
  int64_t start_ = 0;
  int64_t start_new_ = 0;
};

}  // namespace tb::testing_util
