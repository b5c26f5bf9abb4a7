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
payload_mass_max: 225
tuned_gains:
  acql: {kd: 2, ki: 4, kp: 2, qp_force: 2, qp_moment: 2, qp_reg: 0.25}
  cmpc: {q_pose: 2.181015465330516, r: 0.8408964152537146}
  l1-mpc: {omega_c: 0.25, q_pose: 4, q_twist: 16, r: 0.5}
  opi-cmpc: {q_pose: 0.5, q_twist: 0.35355339059327373, r: 4}
  opi-pinnpc: {ki: 2, kp: 2, q_pose: 2, q_twist: 2, qp_force: 2, r: 0.5}
  opi-srb: {kd: 2, ki: 2, kp: 2, qp_force: 2, r: 2}
estimator:
  foot_stiffness: 224970.6436684431
  foot_compression_offset: 0.00017662902105980533
  rolling_compression_fraction: 0.5
  process_position: 0.002
  process_velocity: 0.005
  process_foot_stance: 0.02
  meas_foot_position: 0.00125
  meas_foot_velocity: 0.12
  meas_foot_height: 0.003
  trust_ramp_time: 0.03
  foot_creep_rate: 0
  process_attitude: 0.001
  meas_attitude: 0.001
pinn: kirin-light.pinn.h5
