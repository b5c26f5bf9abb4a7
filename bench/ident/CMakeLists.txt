pinnpc_add_bench(bench_ident SOURCES bench_ident.cpp LIBS pinnpc_control pinnpc_ident pinnpc_sim)
