add_library(pinnpc_sim STATIC robot_map.cpp simulator.cpp terrain.cpp video_encoder.cpp video_recorder.cpp)
target_link_libraries(pinnpc_sim PUBLIC pinnpc_common PRIVATE mujoco_lib OpenGL::EGL)
