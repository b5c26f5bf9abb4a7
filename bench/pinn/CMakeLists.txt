pinnpc_add_bench(bench_pinn SOURCES bench_pinn.cpp LIBS pinnpc_pinn pinnpc_dynamics)
target_include_directories(bench_pinn PRIVATE ${CMAKE_SOURCE_DIR}/tests/pinn)
