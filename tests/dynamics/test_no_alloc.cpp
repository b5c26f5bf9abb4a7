// The model, its Jacobians and the RK4 step run in the MPC's hot loop: they must not touch
// the heap. Global operator new is replaced in this test binary to count allocations.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <type_traits>
#include <vector>

#include "dynamics/rk4.hpp"
#include "dynamics_test_util.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t a) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

using namespace pinnpc;
using namespace pinnpc::dynamics;

namespace {

TEST(DynamicsHotPath, NoHeapAllocationAndNoexcept) {
  test_util::Sampler s(41);
  const SrbModel model(s.params(true, true));
  const State x = s.state();
  const Input u = s.input();
  const FootVecs r = s.feet();
  const Payload w = s.payload();
  SrbJacobians J;
  static_assert(noexcept(model.f(x, u, r, w)));
  static_assert(noexcept(model.f_jacobians(x, u, r, w, J)));
  static_assert(noexcept(rk4_step(model, x, u, r, w, 0.03)));
  static_assert(noexcept(rk4_step_jacobians(model, x, u, r, w, 0.03, J)));

  // The counter itself works.
  const long before_probe = g_allocations.load();
  std::vector<double> probe(16, 1.0);
  ASSERT_GE(g_allocations.load(), before_probe + 1);
  ASSERT_EQ(probe.size(), 16u);

  const long before = g_allocations.load();
  State acc = State::Zero();
  for (int k = 0; k < 10; ++k) {
    acc += model.f(x, u, r, w);
    acc += model.f_jacobians(x, u, r, w, J);
    acc += rk4_step(model, x, u, r, w, 0.03);
    acc += rk4_step_jacobians(model, x, u, r, w, 0.03, J);
    acc += model.payload_params(x.segment<3>(sx::theta), 30.0, Vec3(0.1, 0.0, 0.1)).head<3>().replicate<4, 1>();
  }
  const long after = g_allocations.load();
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(acc.allFinite());
}

}  // namespace
