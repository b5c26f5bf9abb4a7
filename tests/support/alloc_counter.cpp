// The replacement global operator new/delete of the test executables that link
// pinnpc_test_support (they must be defined out of line, once per executable), and the
// AllocationCounter they feed.
#include "support/alloc_counter.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>

// GCC flags the malloc/free pair behind a replaced global operator new/delete as mismatched;
// it is not.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {

std::atomic<int> g_active_counters{0};  // AllocationCounter scopes alive
std::atomic<long> g_allocations{0};     // allocations made while a scope was alive

void note_allocation() noexcept {
  if (g_active_counters.load(std::memory_order_relaxed) > 0) g_allocations.fetch_add(1, std::memory_order_relaxed);
}

void* try_alloc(std::size_t n) noexcept {
  note_allocation();
  return std::malloc(n == 0 ? 1 : n);
}

void* try_aligned_alloc(std::size_t n, std::align_val_t al) noexcept {
  note_allocation();
  void* p = nullptr;
  const std::size_t a = std::max(static_cast<std::size_t>(al), sizeof(void*));
  return posix_memalign(&p, a, n == 0 ? 1 : n) == 0 ? p : nullptr;
}

void* counted_alloc(std::size_t n) {
  if (void* p = try_alloc(n)) return p;
  throw std::bad_alloc();
}

void* counted_aligned_alloc(std::size_t n, std::align_val_t al) {
  if (void* p = try_aligned_alloc(n, al)) return p;
  throw std::bad_alloc();
}

}  // namespace

namespace pinnpc::test_support {

AllocationCounter::AllocationCounter() noexcept {
  start_ = g_allocations.load(std::memory_order_relaxed);
  g_active_counters.fetch_add(1, std::memory_order_relaxed);
}

AllocationCounter::~AllocationCounter() { g_active_counters.fetch_sub(1, std::memory_order_relaxed); }

long AllocationCounter::count() const noexcept { return g_allocations.load(std::memory_order_relaxed) - start_; }

}  // namespace pinnpc::test_support

void* operator new(std::size_t n) { return counted_alloc(n); }
void* operator new[](std::size_t n) { return counted_alloc(n); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_aligned_alloc(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_aligned_alloc(n, a); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return try_alloc(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return try_alloc(n); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept { return try_aligned_alloc(n, a); }
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return try_aligned_alloc(n, a);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
