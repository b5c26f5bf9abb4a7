pinnpc_add_test(test_pinn SOURCES test_h5.cpp LIBS pinnpc_pinn)
