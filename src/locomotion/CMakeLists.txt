add_library(pinnpc_locomotion STATIC
  gait_scheduler.cpp
  reference_trajectory.cpp
  foothold_planner.cpp
  swing_trajectory.cpp
  leg_controller.cpp
  state_estimator.cpp
  attitude_filter.cpp
  kinematic_inertial_estimator.cpp
)
target_include_directories(pinnpc_locomotion PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(pinnpc_locomotion PUBLIC pinnpc_common)
