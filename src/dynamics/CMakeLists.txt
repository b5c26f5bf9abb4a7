add_library(pinnpc_dynamics STATIC
  srb_params.cpp
  srb_model.cpp
  rk4.cpp
)
target_include_directories(pinnpc_dynamics PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(pinnpc_dynamics PUBLIC pinnpc_common)
