// The allocation counter's self-test: it must see what the no-allocation tests rely on it to
// see (Eigen's dynamic temporaries, which bypass operator new; operator new; the C allocator;
// another thread's allocations) and nothing where nothing is allocated (fixed-size Eigen).
#include "support/alloc_counter.hpp"

#include <gtest/gtest.h>
#include <malloc.h>
#include <stdlib.h>

#include <Eigen/Dense>
#include <atomic>
#include <memory>
#include <thread>
#include <vector>

namespace {

using pinnpc::test_support::AllocationCounter;

// Keeps the compiler from proving a buffer unused and eliding its allocation.
void keep(const void* p) { asm volatile("" : : "g"(p) : "memory"); }

Eigen::VectorXd ramp(int n) { return Eigen::VectorXd::LinSpaced(n, 1.0, static_cast<double>(n)); }

TEST(AllocationCounter, SeesAnEigenDynamicTemporary) {
  const Eigen::VectorXd a = ramp(12), b = ramp(12);
  long n = 0;
  double sum = 0.0;
  {
    AllocationCounter counter;
    Eigen::VectorXd v = a + b;  // one aligned_malloc (→ malloc), no operator new
    keep(v.data());
    sum = v.sum();
    n = counter.count();
  }
  EXPECT_EQ(n, 1);
  EXPECT_DOUBLE_EQ(sum, 2.0 * 78.0);
}

TEST(AllocationCounter, SeesTheTemporaryOfADynamicProduct) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(20, 20) * 2.0;
  const Eigen::VectorXd x = ramp(20);
  Eigen::VectorXd y(20);
  long n_noalias = -1, n_aliased = -1;
  {
    AllocationCounter counter;
    y.noalias() = A * x;  // into preallocated storage: nothing
    keep(y.data());
    n_noalias = counter.count();
  }
  EXPECT_EQ(n_noalias, 0);
  EXPECT_DOUBLE_EQ(y(19), 40.0);
  {
    AllocationCounter counter;
    y = A * y;  // aliasing assumed: the product is evaluated into a heap temporary first
    keep(y.data());
    n_aliased = counter.count();
  }
  EXPECT_GE(n_aliased, 1);
  EXPECT_DOUBLE_EQ(y(19), 80.0);
}

TEST(AllocationCounter, FixedSizeEigenAllocatesNothing) {
  Eigen::Matrix<double, 12, 12> A = Eigen::Matrix<double, 12, 12>::Identity() * 3.0;
  Eigen::Matrix<double, 12, 1> b = Eigen::Matrix<double, 12, 1>::LinSpaced(1.0, 12.0);
  long n = -1;
  Eigen::Matrix<double, 12, 1> x;
  {
    AllocationCounter counter;
    const Eigen::Matrix<double, 12, 12> M = A * A.transpose() + A;
    x = M.ldlt().solve(b);
    keep(x.data());
    n = counter.count();
  }
  EXPECT_EQ(n, 0);
  EXPECT_NEAR(x(11), 12.0 / 12.0, 1e-12);  // M = 9 I + 3 I
}

TEST(AllocationCounter, SeesOperatorNewAndTheCAllocator) {
  // Through volatile function pointers: the compiler cannot pair and elide them.
  void* (*volatile c_malloc)(std::size_t) = &malloc;
  void* (*volatile c_calloc)(std::size_t, std::size_t) = &calloc;
  void* (*volatile c_realloc)(void*, std::size_t) = &realloc;
  void* (*volatile c_aligned_alloc)(std::size_t, std::size_t) = &aligned_alloc;
  int (*volatile c_posix_memalign)(void**, std::size_t, std::size_t) = &posix_memalign;
  void* (*volatile c_memalign)(std::size_t, std::size_t) = &memalign;
  void (*volatile c_free)(void*) = &free;
  long n = -1;
  {
    AllocationCounter counter;
    auto i = std::make_unique<int>(7);                  // 1: operator new
    std::vector<double> v(100, 1.0);                    // 2: operator new via the allocator
    struct alignas(64) Wide { double d[8]; };
    auto w = std::make_unique<Wide>();                  // 3: aligned operator new
    void* p = c_malloc(32);                             // 4
    p = c_realloc(p, 4096);                             // 5
    void* q = c_calloc(4, 8);                           // 6
    void* r = c_aligned_alloc(64, 128);                 // 7
    void* s = nullptr;
    EXPECT_EQ(c_posix_memalign(&s, 64, 128), 0);        // 8
    void* t = c_memalign(32, 64);                       // 9
    void* e = Eigen::internal::aligned_malloc(256);     // 10
    keep(i.get()); keep(v.data()); keep(w.get()); keep(p); keep(q); keep(r); keep(s); keep(t); keep(e);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(w.get()) % 64, 0u);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(r) % 64, 0u);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(s) % 64, 0u);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(t) % 32, 0u);
    Eigen::internal::aligned_free(e);
    c_free(p); c_free(q); c_free(r); c_free(s); c_free(t);
    n = counter.count();
  }
  EXPECT_EQ(n, 10);
}

TEST(AllocationCounter, ScopesNestAndSeeOtherThreads) {
  // The thread is started outside the scopes (its start-up allocates) and allocates one
  // dynamic Eigen vector while they are alive; the main thread only spins on atomics then.
  std::atomic<int> stage{0};  // 1: allocate now; 2: allocated
  std::thread th([&] {
    while (stage.load() != 1) std::this_thread::yield();
    Eigen::VectorXd v = ramp(50);
    keep(v.data());
    stage.store(2);
  });
  long outer_n = -1, inner_n = -1, idle_n = -1;
  {
    AllocationCounter outer;
    auto a = std::make_unique<double>(1.0);  // seen by the outer scope only
    keep(a.get());
    {
      AllocationCounter inner;
      stage.store(1);
      while (stage.load() != 2) std::this_thread::yield();
      inner_n = inner.count();
    }
    outer_n = outer.count();
  }
  th.join();
  {
    AllocationCounter idle;
    idle_n = idle.count();
  }
  EXPECT_EQ(inner_n, 1);
  EXPECT_EQ(outer_n, 2);
  EXPECT_EQ(idle_n, 0);
}

}  // namespace
