# The payload-model decision on another robot: the revolute robot's tuning cases (scripts/cases.py TUNING
# scaled by cases.robot_cases), each model-based controller with payload_model paper and composite.
# `pinnpc reproduce --config configs/reproduce/revolute-payload-model.yaml --seeds 3 --out DIR` (docs/opi-pinnpc.md).
title: revolute, paper vs composite payload body
method: opi-pinnpc-composite
baseline: acql-composite
controllers:
  acql-paper: {name: acql, payload_model: paper}
  opi-cmpc-paper: {name: cmpc, mass_model: identified, payload_model: paper}
  opi-srb-paper: {name: opi-pinnpc, predictor: srb-rk4, payload_model: paper}
  opi-pinnpc-paper: {name: opi-pinnpc, predictor: pinn, model: models/revolute/revolute.pinn.h5, payload_model: paper}
  acql-composite: {name: acql, payload_model: composite}
  opi-cmpc-composite: {name: cmpc, mass_model: identified, payload_model: composite}
  opi-srb-composite: {name: opi-pinnpc, predictor: srb-rk4, payload_model: composite}
  opi-pinnpc-composite: {name: opi-pinnpc, predictor: pinn, model: models/revolute/revolute.pinn.h5, payload_model: composite}
scenario:
  robot: models/revolute/revolute.xml
  duration: 9.5
  seed: 1
  identification: {enabled: true, max_time: 3.0}
  estimator: kf
  noise: {joint_torque: 0.02, joint_velocity: 0.02, imu_gyro: 0.0055, imu_acc: 0.04, imu_orientation: 0.001}
cases:
  - {name: t1_m40, mass: 4.981, com_offset: [0.0158, 0.0158, 0.0], scenario: {reference: {speed: 0.15, pitch: -0.05, yaw: 2.0, ramp_time: 0.5}}}
  - {name: t2_m65, mass: 8.094, com_offset: [-0.0158, -0.0237, 0.0], scenario: {reference: {speed: 0.25, pitch: -0.05, yaw: -1.0, ramp_time: 0.5}}}
  - {name: t3_m90, mass: 11.208, com_offset: [0.0316, -0.0158, 0.0], scenario: {reference: {speed: 0.2, pitch: -0.05, yaw: 0.3, ramp_time: 0.5}}}
  - {name: t4_m130, mass: 16.189, com_offset: [-0.0237, 0.0079, 0.0], scenario: {reference: {speed: 0.1, pitch: -0.05, yaw: 2.95, ramp_time: 0.5}}}
  - {name: t5_m55_push90, mass: 6.849, com_offset: [0.0, 0.0237, 0.0], scenario: {reference: {speed: 0.28, pitch: -0.05, yaw: -2.8, ramp_time: 0.5}, events: [{time: 7.5, type: push, force: [0, 22.42, 0.0], duration: 0.2}]}}
  - {name: t6_m115_push120, mass: 14.321, com_offset: [0.0237, 0.0237, 0.0], scenario: {reference: {speed: 0.22, pitch: -0.05, yaw: 1.2, ramp_time: 0.5}, events: [{time: 8.5, type: push, force: [-17.43, -24.91, 0.0], duration: 0.2}]}}
sets:
  paper: [t1_m40, t2_m65, t3_m90, t4_m130, t5_m55_push90, t6_m115_push120]
headline: t1_m40
figures: [rmse_vs_payload]
