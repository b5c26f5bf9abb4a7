pinnpc_add_test(test_qp
  SOURCES test_ldl.cpp test_solver.cpp test_alloc.cpp test_qps_reader.cpp test_maros_meszaros.cpp
  LIBS pinnpc_qp
  TIMEOUT 120)
