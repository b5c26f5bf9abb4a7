pinnpc_add_bench(bench_qp SOURCES bench_qp.cpp LIBS pinnpc_qp)
