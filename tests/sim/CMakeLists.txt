pinnpc_add_test(test_sim SOURCES test_simulator.cpp test_measurement_terms.cpp test_terrain.cpp test_robot_map.cpp test_realism.cpp LIBS pinnpc_sim pinnpc_control pinnpc_test_support)
# The offscreen video (EGL + ffmpeg); fails, never skips, without them.
pinnpc_add_test(test_video SOURCES test_video_recorder.cpp LIBS pinnpc_sim pinnpc_control TIMEOUT 300)
