# The controllers, their parts and their closed loops on the simulator (tests/support's
# fixtures and the closed loop below the experiments layer). The controllers' runs of shipped
# scenarios are the scenario layer's tests (tests/experiments/test_controller_scenarios.cpp and others).
pinnpc_add_test(test_control
  SOURCES test_stand_controller.cpp test_motor_limits.cpp test_mpc_horizon.cpp test_cmpc_controller.cpp
          test_opi_stand_controller.cpp test_identify_then_trot.cpp test_acql_controller.cpp test_opi_pinnpc_controller.cpp
          test_l1_adaptation.cpp test_l1_mpc_controller.cpp
  LIBS pinnpc_control pinnpc_closed_loop pinnpc_sim pinnpc_test_support)
