pinnpc_add_test(test_locomotion
  SOURCES
    test_gait_scheduler.cpp
    test_reference_trajectory.cpp
    test_foothold_planner.cpp
    test_swing_trajectory.cpp
    test_leg_controller.cpp
    test_state_estimator.cpp
    test_kinematic_inertial_estimator.cpp
    test_attitude_filter.cpp
    test_allocations.cpp
  LIBS pinnpc_locomotion pinnpc_test_support)
