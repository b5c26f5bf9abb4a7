# Robot map (src/sim/robot_map.hpp, docs/robots.md), written by pinnpc.
torso: torso
payload: payload
imu: imu
floor: floor
keyframe: stand
legs:
  LF: {joints: [LF_HAA, LF_HFE, LF_KFE], foot: LF_foot}
  RF: {joints: [RF_HAA, RF_HFE, RF_KFE], foot: RF_foot}
  LH: {joints: [LH_HAA, LH_HFE, LH_KFE], foot: LH_foot}
  RH: {joints: [RH_HAA, RH_HFE, RH_KFE], foot: RH_foot}
payload_mass_max: 25
payload_box: [0.2, 0.15, 0.1]
tuned_gains:
  acql: {ki: 0.5, kp: 0.5}
  cmpc: {q_pose: 8, q_twist: 0.25, r: 0.25}
  l1-mpc: {omega_c: 2, q_pose: 0.5, q_twist: 0.5}
  opi-cmpc: {q_pose: 8, q_twist: 0.25, r: 0.25}
  opi-pinnpc: {ki: 2, q_pose: 2, q_twist: 0.5}
  opi-srb: {ki: 2, q_pose: 4, q_twist: 0.5, r: 0.5}
estimator:
  foot_stiffness: 281076.9980570341
  foot_compression_offset: 0.0004970065409072342
  rolling_compression_fraction: 0.5
  process_position: 0.002
  process_velocity: 0.01
  process_foot_stance: 0.0025
  meas_foot_position: 0.005
  meas_foot_velocity: 0.12
  meas_foot_height: 0.003
pinn: revolute.pinn.h5
