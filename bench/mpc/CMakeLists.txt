pinnpc_add_bench(bench_mpc SOURCES bench_mpc.cpp LIBS pinnpc_mpc)
# A fixed workload of the same loop for instruction counts (callgrind); no Google Benchmark.
add_executable(mpc_steps mpc_steps.cpp)
target_link_libraries(mpc_steps PRIVATE pinnpc_mpc)
target_compile_definitions(mpc_steps PRIVATE PINNPC_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# Replays the QPs of closed-loop runs (pinnpc sim --record-qps) through both QP backends.
add_executable(replay_qps replay_qps.cpp)
target_link_libraries(replay_qps PRIVATE pinnpc_mpc)
