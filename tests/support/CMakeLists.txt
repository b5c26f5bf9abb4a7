# Shared test helpers. pinnpc_test_support replaces the executable's global operator
# new/delete (alloc_counter.cpp) and provides pinnpc::testing::AllocationCounter.
add_library(pinnpc_test_support STATIC alloc_counter.cpp)
target_include_directories(pinnpc_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
