pinnpc_add_test(test_sim SOURCES test_simulator.cpp LIBS pinnpc_sim pinnpc_control)
