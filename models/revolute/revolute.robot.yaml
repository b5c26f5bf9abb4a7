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
  acql: {kd: 2, ki: 4, kp: 2, qp_moment: 2, qp_reg: 0.25}
  cmpc: {q_pose: 34.89624744528824, q_twist: 0.25, r: 0.1051120519067143}
  l1-mpc: {a_m: 0.25, omega_c: 4, q_pose: 0.5}
  opi-cmpc: {q_pose: 2, q_twist: 0.5, r: 0.5}
  opi-pinnpc: {kd: 2, ki: 2, kp: 2, q_pose: 0.5, q_twist: 0.5, r: 2}
  opi-srb: {ki: 2, kp: 2, q_pose: 0.5, q_twist: 0.5}
estimator:
  foot_stiffness: 264999.9767893868
  foot_compression_offset: 0.00047166029476334063
  rolling_compression_fraction: 0.5
  process_position: 0.002
  process_velocity: 0.005
  process_foot_stance: 0.005
  meas_foot_position: 0.0025
  meas_foot_velocity: 0.03
  meas_foot_height: 0.0015
  trust_ramp_time: 0.04
  foot_creep_rate: 0
  process_attitude: 0.001
  meas_attitude: 0.001
pinn: revolute.pinn.h5
