add_library(pinnpc_sim STATIC
  simulator.cpp model_load.cpp robot_resolution.cpp terrain_model.cpp description.cpp payload.cpp events.cpp
  sensors.cpp contacts.cpp robot_map.cpp terrain.cpp video_encoder.cpp video_recorder.cpp realism.cpp
  payload_motion.cpp)
target_link_libraries(pinnpc_sim PUBLIC pinnpc_common PRIVATE mujoco_lib OpenGL::EGL)
