// The model, its Jacobians and the RK4 step run in the MPC's hot loop: they must not touch
// the heap, as counted by a test_support::AllocationCounter.
#include <gtest/gtest.h>

#include <type_traits>
#include <vector>

#include "dynamics/rk4.hpp"
#include "dynamics_test_util.hpp"
#include "support/alloc_counter.hpp"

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
  test_support::AllocationCounter probe_counter;
  std::vector<double> probe(16, 1.0);
  ASSERT_GE(probe_counter.count(), 1);
  ASSERT_EQ(probe.size(), 16u);

  test_support::AllocationCounter counter;
  State acc = State::Zero();
  for (int k = 0; k < 10; ++k) {
    acc += model.f(x, u, r, w);
    acc += model.f_jacobians(x, u, r, w, J);
    acc += rk4_step(model, x, u, r, w, 0.03);
    acc += rk4_step_jacobians(model, x, u, r, w, 0.03, J);
    acc += model.payload_params(x.segment<3>(sx::theta), 30.0, Vec3(0.1, 0.0, 0.1)).head<3>().replicate<4, 1>();
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(acc.allFinite());
}

}  // namespace
