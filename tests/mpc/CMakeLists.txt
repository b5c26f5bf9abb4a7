pinnpc_add_test(test_mpc
  SOURCES test_mpc_problem.cpp test_convex_predictor.cpp test_mpc_alloc.cpp test_nonlinear_predictors.cpp
    test_mpc_factorizations.cpp test_online_residual.cpp test_condensed_qp.cpp
  LIBS pinnpc_mpc pinnpc_test_support)
