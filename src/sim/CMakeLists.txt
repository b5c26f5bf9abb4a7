add_library(pinnpc_sim STATIC simulator.cpp)
target_link_libraries(pinnpc_sim PUBLIC pinnpc_common PRIVATE mujoco_lib)
