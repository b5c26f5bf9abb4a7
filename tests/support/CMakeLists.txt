# Shared test helpers. pinnpc_test_support interposes the executable's C allocator
# (malloc and friends, alloc_counter.cpp) and provides pinnpc::test_support::AllocationCounter.
add_library(pinnpc_test_support STATIC alloc_counter.cpp)
target_include_directories(pinnpc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)

# The counter's self-test (what it must see and what it must not).
pinnpc_add_test(test_alloc_counter
  SOURCES test_alloc_counter.cpp
  LIBS pinnpc_test_support Eigen3::Eigen Threads::Threads)
