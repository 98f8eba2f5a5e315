// Counts calls to the global operator new while enabled (test-only; the
// replacement lives in alloc_counter.cc).
#pragma once

namespace tb::testing_util {
void setAllocationCounting(bool on);
long allocationCount();  // since counting was last switched on
}  // namespace tb::testing_util
