pinnpc_add_test(test_dynamics
  SOURCES test_srb_params.cpp test_srb_model.cpp test_payload_estimate.cpp test_srb_mujoco.cpp test_rk4.cpp test_no_alloc.cpp
  LIBS pinnpc_dynamics mujoco_lib pinnpc_test_support)
