// The C allocator of the test executables that link pinnpc_test_support, interposed
// (alloc_counter.hpp says why), and the AllocationCounter it feeds.
//
// Each function counts, then forwards to glibc's allocator through the __libc_* entry points
// glibc exports for this purpose (__libc_malloc, __libc_calloc, __libc_realloc, __libc_free,
// __libc_memalign, __libc_valloc, __libc_pvalloc). They never call back into the
// interposed names, so there is no recursion and no bootstrap problem (dlsym(RTLD_NEXT, …)
// would itself allocate through calloc before it has returned). The memory stays glibc's:
// what glibc or another library frees or measures (malloc_usable_size) is consistent.
// operator new/delete are not replaced: libstdc++'s call malloc / aligned_alloc / free,
// which land here.
#include "support/alloc_counter.hpp"

#include <malloc.h>
#include <stdlib.h>

#include <atomic>
#include <cerrno>
#include <cstddef>

extern "C" {
void* __libc_malloc(std::size_t n) noexcept;
void* __libc_calloc(std::size_t count, std::size_t n) noexcept;
void* __libc_realloc(void* p, std::size_t n) noexcept;
void __libc_free(void* p) noexcept;
void* __libc_memalign(std::size_t alignment, std::size_t n) noexcept;
void* __libc_valloc(std::size_t n) noexcept;
void* __libc_pvalloc(std::size_t n) noexcept;
}

namespace {

// Constant-initialized: valid before any constructor runs (the loader and the C++ runtime
// allocate before main).
constinit std::atomic<int> g_active_counters{0};  // AllocationCounter scopes alive
constinit std::atomic<long> g_allocations{0};     // allocations made while a scope was alive

inline void note_allocation() noexcept {
  if (g_active_counters.load(std::memory_order_relaxed) > 0) g_allocations.fetch_add(1, std::memory_order_relaxed);
}

inline bool power_of_two(std::size_t a) noexcept { return a != 0 && (a & (a - 1)) == 0; }

}  // namespace

namespace pinnpc::test_support {

AllocationCounter::AllocationCounter() noexcept {
  start_ = g_allocations.load(std::memory_order_relaxed);
  g_active_counters.fetch_add(1, std::memory_order_relaxed);
}

AllocationCounter::~AllocationCounter() { g_active_counters.fetch_sub(1, std::memory_order_relaxed); }

long AllocationCounter::count() const noexcept { return g_allocations.load(std::memory_order_relaxed) - start_; }

}  // namespace pinnpc::test_support

// The interposed C allocator (glibc's "Replacing malloc" set). Not counted: free, and
// realloc(p, 0) with p non-null (a free).
extern "C" {

void* malloc(std::size_t n) noexcept {
  note_allocation();
  return __libc_malloc(n);
}

void* calloc(std::size_t count, std::size_t n) noexcept {
  note_allocation();
  return __libc_calloc(count, n);
}

void* realloc(void* p, std::size_t n) noexcept {
  if (p == nullptr || n != 0) note_allocation();
  return __libc_realloc(p, n);
}

void* reallocarray(void* p, std::size_t count, std::size_t n) noexcept {
  std::size_t bytes = 0;
  if (__builtin_mul_overflow(count, n, &bytes)) {
    errno = ENOMEM;
    return nullptr;
  }
  return realloc(p, bytes);
}

void free(void* p) noexcept { __libc_free(p); }

void* memalign(std::size_t alignment, std::size_t n) noexcept {
  note_allocation();
  return __libc_memalign(alignment, n);
}

void* aligned_alloc(std::size_t alignment, std::size_t n) noexcept {
  note_allocation();
  if (!power_of_two(alignment)) {
    errno = EINVAL;
    return nullptr;
  }
  return __libc_memalign(alignment, n);
}

int posix_memalign(void** out, std::size_t alignment, std::size_t n) noexcept {
  note_allocation();
  if (!power_of_two(alignment) || alignment % sizeof(void*) != 0) return EINVAL;
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}

void* valloc(std::size_t n) noexcept {
  note_allocation();
  return __libc_valloc(n);
}

void* pvalloc(std::size_t n) noexcept {
  note_allocation();
  return __libc_pvalloc(n);
}

}  // extern "C"
