// The MPC step (data update, linearization, QP update and solve) allocates nothing after
// setup: a global operator new override counts heap allocations over a trot of solves.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "mpc/convex_predictor.hpp"
#include "mpc/mpc.hpp"
#include "mpc_test_util.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void* counted_alloc(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* counted_aligned_alloc(std::size_t n, std::align_val_t al) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  void* p = nullptr;
  const std::size_t a = std::max(static_cast<std::size_t>(al), sizeof(void*));
  if (posix_memalign(&p, a, n == 0 ? 1 : n) == 0) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return counted_alloc(n); }
void* operator new[](std::size_t n) { return counted_alloc(n); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_aligned_alloc(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_aligned_alloc(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

using namespace pinnpc;
using namespace pinnpc::mpc;
using namespace pinnpc::mpc::test_util;

TEST(MpcAllocations, SolveAllocatesNothingAfterSetup) {
  for (bool state_bounds : {false, true}) {
    MpcSettings s;
    s.state_bounds = state_bounds;
    s.x_max(sx::p + 2) = 0.5;
    Mpc mpc(s, std::make_shared<const ConvexSrbPredictor>(kirin_params()));
    State x = standing_state();
    fill_trot(mpc.data(), s.horizon, s.dt, 0.0);
    Input u = weight_split(mpc.data(), 50.0);
    int usable_count = 0;
    g_allocations = 0;
    g_counting = true;
    for (int step = 0; step < 100; ++step) {
      fill_trot(mpc.data(), s.horizon, s.dt, 0.01 * step);
      mpc.data().payload(0) = 0.1 * step;
      if (usable(mpc.solve(x, u))) {
        ++usable_count;
        u = mpc.input(0);
        x = mpc.state(1);
      }
    }
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0) << "state_bounds " << state_bounds;
    EXPECT_EQ(usable_count, 100);
  }
}
