// Heap-allocation counting for the no-allocation tests (docs/testing.md "Allocation tests").
//
// Linking `pinnpc_test_support` interposes the C allocator of the test executable
// (alloc_counter.cpp defines malloc, calloc, realloc, free, aligned_alloc, posix_memalign,
// memalign, valloc and pvalloc, and forwards each to glibc's implementation through its
// __libc_* entry points). Every heap allocation made while at least one AllocationCounter is
// alive is counted, whichever path it takes: operator new (libstdc++'s calls malloc /
// aligned_alloc), Eigen's dynamic temporaries (Eigen::internal::aligned_malloc → std::malloc,
// never operator new), std::string/std::vector, C libraries (stdio buffers, strdup) and the
// shared libraries the executable loads (the executable's definitions win the dynamic
// symbol lookup). realloc to a larger or smaller size counts as one allocation; free is not
// counted.
//
// Why interposition and not EIGEN_RUNTIME_NO_MALLOC: that macro only sees Eigen's own
// aligned_malloc calls, and only in code compiled with it (the src/ libraries would need a
// second build); interposing malloc sees every allocation of every library with the normal
// build. glibc only (the __libc_* symbols); a test executable that links this library must not
// define its own malloc or operator new.
#pragma once

namespace pinnpc::test_support {

// RAII scope: counts the heap allocations (malloc and friends, hence also every form of
// operator new; any thread) made while it is alive. Scopes may nest; each one sees the
// allocations since its own construction.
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
