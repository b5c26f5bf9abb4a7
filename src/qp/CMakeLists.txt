add_library(pinnpc_qp STATIC
  settings.cpp
  ldl.cpp
  solver.cpp
  dual_active_set.cpp
  scaling.cpp
  kkt.cpp
  updates.cpp
  termination.cpp
  polish.cpp
  qps_reader.cpp
)
target_include_directories(pinnpc_qp PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(pinnpc_qp PUBLIC pinnpc_common Eigen3::Eigen)
