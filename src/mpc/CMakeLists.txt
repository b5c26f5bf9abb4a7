add_library(pinnpc_mpc STATIC
  settings.cpp
  convex_predictor.cpp
  srb_rk4_predictor.cpp
  online_residual.cpp
  pinn_predictor.cpp
  mpc.cpp
  condensed_qp.cpp
  qp_log.cpp
)
target_include_directories(pinnpc_mpc PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(pinnpc_mpc PUBLIC pinnpc_common pinnpc_dynamics pinnpc_qp pinnpc_pinn pinnpc_ident)
