# Robot map (src/sim/robot_map.hpp, docs/robots.md), written by pinnpc.
torso: trunk
payload: payload
imu: imu
floor: floor
keyframe: home
legs:
  LF: {joints: [FL_hip_joint, FL_thigh_joint, FL_calf_joint], foot: FL_foot}
  RF: {joints: [FR_hip_joint, FR_thigh_joint, FR_calf_joint], foot: FR_foot}
  LH: {joints: [RL_hip_joint, RL_thigh_joint, RL_calf_joint], foot: RL_foot}
  RH: {joints: [RR_hip_joint, RR_thigh_joint, RR_calf_joint], foot: RR_foot}
payload_mass_max: 26
payload_box: [0.19, 0.1, 0.1]
tuned_gains:
  acql: {kd: 1.414213562373095, ki: 8, kp: 0.7071067811865474, qp_force: 0.125, qp_moment: 1.4142135623730947}
  cmpc: {q_pose: 558.3399591246119, q_twist: 0.0625, r: 0.2102241038134287}
  l1-mpc: {a_m: 8, omega_c: 4, q_pose: 0.5, q_twist: 0.5, r: 2}
  opi-cmpc: {q_pose: 0.125, q_twist: 0.022097086912079608, r: 2}
  opi-pinnpc: {ki: 2, kp: 2, q_pose: 4, q_twist: 0.25}
  opi-srb: {kd: 2, ki: 2, kp: 2, q_pose: 0.25, q_twist: 0.25, r: 4}
estimator:
  foot_stiffness: 31016.82860633912
  foot_compression_offset: 0.02017084045879207
  rolling_compression_fraction: 0.5
  process_position: 0.002
  process_velocity: 0.005
  process_foot_stance: 0.02
  meas_foot_position: 0.005
  meas_foot_velocity: 0.12
  meas_foot_height: 0.0015
  trust_ramp_time: 0.14
  foot_creep_rate: 0
  process_attitude: 0.001
  meas_attitude: 0.001
pinn: go-class.pinn.h5
