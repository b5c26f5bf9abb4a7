pinnpc_add_bench(bench_mpc SOURCES bench_mpc.cpp LIBS pinnpc_mpc)
