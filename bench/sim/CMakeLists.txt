pinnpc_add_bench(bench_sim SOURCES bench_simulator.cpp LIBS pinnpc_sim pinnpc_control)
