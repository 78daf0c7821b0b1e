#pragma once
/*! \file alloc_counter.hpp
 *  A counting global operator new (alloc_counter.cpp replaces every variant): the number of heap
 *  allocations since start, and an optional tracer that records the call stacks of the
 *  allocations made while it is on, for "where does the steady state allocate".
 */

#include <cstdint>

namespace beacon_landing {
namespace bench {

/*! Heap allocations (all operator new variants) made by this process so far. */
std::uint64_t allocationCount();

/*! While on, each allocation's call stack is recorded (distinct stacks with their counts). */
void setAllocationTracing(bool on);
/*! Prints the recorded stacks to stderr, most frequent first, demangled; clears them. */
void printAllocationTraces(int frames_traced);

}  // namespace bench
}  // namespace beacon_landing
