pinnpc_add_test(test_ident
  SOURCES test_torque_estimator.cpp test_mass_estimator.cpp test_foot_forces.cpp test_payload_identifier.cpp
  LIBS pinnpc_ident pinnpc_control pinnpc_dynamics pinnpc_sim)
