# The go-class robot's map (sim/robot_map.hpp, docs/robots.md): Unitree's names onto pinnpc's
# conventions (legs FL, FR, RL, RR are pinnpc's LF, RF, LH, RH).
torso: trunk
keyframe: home
legs:
  LF: {joints: [FL_hip_joint, FL_thigh_joint, FL_calf_joint], foot: FL_foot}
  RF: {joints: [FR_hip_joint, FR_thigh_joint, FR_calf_joint], foot: FR_foot}
  LH: {joints: [RL_hip_joint, RL_thigh_joint, RL_calf_joint], foot: RL_foot}
  RH: {joints: [RR_hip_joint, RR_thigh_joint, RR_calf_joint], foot: RR_foot}
# A payload's default inertia: a box half the trunk's length.
payload_box: [0.19, 0.1, 0.1]
# Payloads up to twice the robot's 12.98 kg (as the revolute robot).
payload_mass_max: 26.0
# The Kalman filter's calibration on this robot (docs/estimator.md "Calibration on another robot"):
# experiments::calibrate_estimator with its default options (printed by tests/experiments/
# test_robot_survey.cpp EstimatorCalibration.GoClassCalibrationBeatsKirinsConstants); on its
# held-out run position RMSE 24.7 -> 1.8 mm, velocity 27.7 -> 7.0 mm/s, height bias 24.2 -> -0.4 mm
# against Kirin's constants. pinnpc adopt rewrites this section.
estimator:
  foot_stiffness: 30077.769515025313
  foot_compression_offset: 0.02005561377339785
  rolling_compression_fraction: 0.5
  process_position: 0.002
  process_velocity: 0.00125
  process_foot_stance: 0.00125
  meas_foot_position: 0.0025
  meas_foot_velocity: 0.12
  meas_foot_height: 0.012
