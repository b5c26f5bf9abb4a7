# Convergence after a payload change (docs/reproduce.md "Convergence after a
# payload change"): the payload loaded, unloaded or swapped 8 s into the run (after the OPI phase,
# the stand and >= 4.5 s of trot), every identifying controller with the continuous
# identification (docs/ident.md "Continuous identification during the trot"); l1-mpc adapts on
# its own; cmpc is told no payload. Per run metrics.json gives the convergence after the change and
# when the payload estimate settled within 5 % of the new truth (runs[].convergence_after_change_s,
# estimate_settled_after_change_s). cmpc-true is not a row: its oracle payload is the run's first
# one and does not follow events.
# `pinnpc reproduce --config configs/reproduce/payload-change.yaml [--seeds 5] --out DIR`.
title: "OPI-PINNPC when the payload changes during the trot"
method: opi-pinnpc
baseline: acql
compare: [opi-pinnpc, acql]
controllers:
  acql: acql
  cmpc: {name: cmpc, mass_model: nominal}
  opi-cmpc: {name: cmpc, mass_model: identified}
  opi-srb: {name: opi-pinnpc, predictor: srb-rk4}
  opi-pinnpc: {name: opi-pinnpc, predictor: pinn}
  l1-mpc: l1-mpc
scenario:
  robot: models/kirin/kirin.xml
  duration: 14.0          # s: OPI (<= 3 s) + 0.5 s stand + trot; the change at 8 s, 6 s after it
  seed: 1
  identification: {enabled: true, max_time: 3.0, continuous: true}
  reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}   # the paper's trot
  gait: {type: trot, period: 0.4, duty: 0.5}
  estimator: kf
  noise: {joint_torque: 0.02, joint_velocity: 0.02, imu_gyro: 0.0055, imu_acc: 0.04, imu_orientation: 0.001}
cases:                    # the payload at the start (mass, com_offset) and the event's
  - {name: load_0_50, mass: 0.0, scenario: {events: [{time: 8.0, type: payload, mass: 50.0}]}}
  - {name: load_0_100, mass: 0.0, scenario: {events: [{time: 8.0, type: payload, mass: 100.0}]}}
  - {name: load_25_75_x+0.05, mass: 25.0, scenario: {events: [{time: 8.0, type: payload, mass: 75.0, com_offset: [0.05, 0.0, 0.0]}]}}
  - {name: change_50_100, mass: 50.0, com_offset: [0.05, 0.0, 0.0], scenario: {events: [{time: 8.0, type: payload, mass: 100.0, com_offset: [-0.03, 0.02, 0.0]}]}}
  - {name: unload_100_25, mass: 100.0, scenario: {events: [{time: 8.0, type: payload, mass: 25.0}]}}
  - {name: unload_75_0_y-0.04, mass: 75.0, com_offset: [0.0, -0.04, 0.0], scenario: {events: [{time: 8.0, type: payload, mass: 0.0}]}}
sets:
  paper: [load_0_50, load_0_100, load_25_75_x+0.05, change_50_100, unload_100_25, unload_75_0_y-0.04]
headline: change_50_100
convergence: {position_m: 0.005, orientation_rad: 0.01, window_s: 0.4}
figures: [pos_error, ori_error, error_norm, rmse_vs_payload]
log_rate_hz: 50
retrain: {datagen: configs/datagen/default.yaml, train: configs/pinn/default.yaml}
