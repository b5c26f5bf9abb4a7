// Heap-allocation counting for the no-allocation tests. Linking `pinnpc_test_support` replaces
// the global operator new/delete of the test executable (alloc_counter.cpp); every allocation
// made while at least one AllocationCounter is alive is counted. A test executable that links
// this library must not define its own replacement operator new/delete.
#pragma once

namespace pinnpc::test_support {

// RAII scope: counts the heap allocations (every form of operator new, any thread) made while
// it is alive. Scopes may nest; each one sees the allocations since its own construction.
class AllocationCounter {
 public:
  AllocationCounter() noexcept;
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;

  // Allocations since construction.
  long count() const noexcept;

 private:
  long start_;
};

}  // namespace pinnpc::test_support
