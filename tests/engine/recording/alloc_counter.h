// Counts heap allocations made by the calling thread between Start and Stop,
// to check that hot loops do not allocate. Replaces the global operator new of
// the test executable (alloc_counter.cc).
#pragma once

#include <cstdint>

namespace tb {

void StartCountingAllocations();
// Returns the allocations made by this thread since StartCountingAllocations.
int64_t StopCountingAllocations();

}  // namespace tb
