pinnpc_add_test(test_qp
  SOURCES test_ldl.cpp test_solver.cpp test_alloc.cpp test_qps_reader.cpp test_maros_meszaros.cpp test_dual_active_set.cpp
  LIBS pinnpc_qp pinnpc_test_support
  TIMEOUT 120)

# The `pinnpc qp` commands (exit codes, one-line errors, outputs).
if(TARGET pinnpc_cli)
  add_test(NAME qp_cli
    COMMAND ${CMAKE_COMMAND} -DCLI=$<TARGET_FILE:pinnpc_cli> -DDATA=${CMAKE_CURRENT_SOURCE_DIR}/data
            -DSHARED=${PINNPC_SHARED_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_work
            -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.cmake)
  set_tests_properties(qp_cli PROPERTIES TIMEOUT 120)
endif()
